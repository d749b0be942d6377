"""Independent solves on worker processes (bladegen.fit.concurrent, issue 24): the same fit bit for bit
as the serial path, outcomes in order, a killed worker's task computed here instead."""

from __future__ import annotations

import os
import signal
import threading

import numpy as np
import pytest

import bladegen.fit.concurrent as concurrent
import bladegen.fit.refine as refine
from bladegen.app.run.writers import export_points, selig_points
from bladegen.errors import CaseError
from bladegen.fit import BladePoints, fit_blade
from bladegen.fit.concurrent import WORKERS_VARIABLE, Ahead, InOrder, WorkerLostWarning, worker_count


@pytest.fixture(scope="module")
def noisy_a1(paper_blades, paper_cases):
    """A1 at 120 points per surface with Gaussian noise of 5e-5 b (seed 0): its fit (about 3 s) tries a fifth
    pressure node, inserted and relaid (two independent trials, both refused), and the data's scatter is the
    warm route's, so the fresh fit of five suction nodes is started beside the first fit and dropped."""
    loop = selig_points(paper_blades["A1"], export_points(paper_blades["A1"], 120))
    suction, pressure = loop[:120][::-1].copy(), loop[119:].copy()
    rng = np.random.default_rng(0)
    for side in (suction, pressure):
        side[1:-1] += 5e-5 * rng.standard_normal(side[1:-1].shape)
    cascade = paper_cases["A1"].blade.cascade
    return BladePoints(suction=suction, pressure=pressure, pitch=cascade.resolved_pitch,
                       inlet_angle=cascade.inlet_angle, exit_angle=cascade.exit_angle)


@pytest.fixture(scope="module")
def serial(noisy_a1):
    """The serial fit (one process)."""
    return fit_blade(noisy_a1, workers=1)


def _fitted(result) -> str:
    """The case text and the report of a fit: what `bladegen fit` writes (case.toml, fit.json)."""
    return result.case_toml("a1_fit") + repr(result.report())


def test_two_workers_give_the_serial_fit_bit_for_bit(noisy_a1, serial):
    """The case text and report (every number by repr) of the fit on two workers are the serial fit's; the
    pressure surface's refused fifth node is recorded the same way."""
    parallel = fit_blade(noisy_a1, workers=2)
    assert [a.nodes for a in serial.pressure.quality.attempts] == [4, 5]
    assert _fitted(parallel) == _fitted(serial)


def test_a_killed_worker_is_computed_here_and_the_fit_is_the_same(noisy_a1, serial, monkeypatch):
    """Each node trial kills its worker process: the fit warns, computes the trials itself, gives the serial fit."""
    trial = refine._trial

    def killed(*args):
        if concurrent._in_worker:
            os.kill(os.getpid(), signal.SIGKILL)
        return trial(*args)

    monkeypatch.setattr(refine, "_trial", killed)
    with pytest.warns(WorkerLostWarning, match=r"worker process \d+ ended \(signal 9\) without its result"):
        parallel = fit_blade(noisy_a1, workers=2)
    assert _fitted(parallel) == _fitted(serial)


def test_outcomes_come_in_order_with_the_tasks_errors():
    """Values and raised errors come back in the tasks' order, from worker processes other than this one."""
    def task(k):
        def run():
            if k == 2:
                raise ValueError("no blade from layout 2")
            return k, os.getpid()
        return run

    with InOrder([task(k) for k in range(4)], 2) as run:
        outcomes = [run.take(k) for k in range(4)]
    assert [o.get()[0] for o in outcomes if o.error is None] == [0, 1, 3]
    assert all(o.get()[1] != os.getpid() for o in outcomes if o.error is None)
    with pytest.raises(ValueError, match="no blade from layout 2"):
        outcomes[2].get()
    with InOrder([task(0)], 1) as run:
        assert run.take(0).get() == (0, os.getpid())


def test_tasks_passed_over_or_left_are_killed():
    """A task started ahead and passed over is killed when a later one is taken; one not taken, at close."""
    passed, left = Ahead(lambda: os.pause()), Ahead(lambda: os.pause())
    with InOrder([lambda: 0, passed, lambda: 2, left], 2) as run:
        assert run.take(0).get() == 0
        assert run.take(2).get() == 2
        with pytest.raises(ProcessLookupError):
            os.kill(passed.pid, 0)
        os.kill(left.pid, 0)  # still computing
    with pytest.raises(ProcessLookupError):
        os.kill(left.pid, 0)


def test_a_dead_worker_does_not_hang():
    """A worker that dies before its result: the task is computed here, with a warning naming the exit."""
    def dies_in_worker():
        if concurrent._in_worker:
            os._exit(3)
        return "here"

    with pytest.warns(WorkerLostWarning, match=r"ended \(exit status 3\)"):
        assert Ahead(dies_in_worker).outcome().get() == "here"


def test_the_worker_count(monkeypatch):
    """Forced by the environment variable; one inside a pytest-xdist worker and off the main thread;
    a bad count named with what is allowed."""
    monkeypatch.setenv(WORKERS_VARIABLE, "3")
    assert worker_count() == 3
    monkeypatch.setenv(WORKERS_VARIABLE, "0")
    with pytest.raises(ValueError, match=r"BLADEGEN_FIT_WORKERS = '0': expected a positive integer"):
        worker_count()
    monkeypatch.delenv(WORKERS_VARIABLE)
    monkeypatch.setenv("PYTEST_XDIST_WORKER", "gw0")
    assert worker_count() == 1
    monkeypatch.delenv("PYTEST_XDIST_WORKER")
    assert worker_count() == min(concurrent.MAX_WORKERS, len(os.sched_getaffinity(0)))
    counts = []
    thread = threading.Thread(target=lambda: counts.append(worker_count()))
    thread.start()
    thread.join()
    assert counts == [1]


def test_a_bad_worker_count_is_a_case_error(noisy_a1):
    with pytest.raises(CaseError, match=r"fit workers = 0: expected a positive integer"):
        fit_blade(noisy_a1, workers=0)
