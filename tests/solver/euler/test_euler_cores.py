"""The thread count of a solve (solver/euler/cores.py): free cores from idle time, the count they
give, the thread settings applied and restored, and the same answer on one thread or two."""

import os
import subprocess
import sys
from pathlib import Path

import numba
import pytest

from solver.euler import cores, pardiso


def test_free_cores_are_idle_seconds_over_the_window():
    """One second, 100 ticks a second: 100 idle ticks summed over the CPUs are one free core."""
    since = cores.IdleSnapshot(wall=10.0, idle_ticks=5000)
    assert cores.free_cores(since, cores.IdleSnapshot(11.0, 5100), 100.0) == pytest.approx(1.0)
    assert cores.free_cores(since, cores.IdleSnapshot(10.5, 5025), 100.0) == pytest.approx(0.5)
    assert cores.free_cores(since, cores.IdleSnapshot(10.05, 5005), 100.0) is None  # 5 ticks: too short
    assert cores.free_cores(None, since, 100.0) is None and cores.free_cores(since, None, 100.0) is None


def test_a_short_window_counts_the_run_queue():
    """Under MIN_TICKS of wall the free cores are the CPUs less the shorter run queue of the
    window's ends (this process's task included: an idle 2-core machine has one free core, where
    the last level's spinning thread is runnable at the start too); None where one is unknown."""
    since = cores.IdleSnapshot(wall=10.0, idle_ticks=5000, runnable=2)
    assert cores.free_cores(since, cores.IdleSnapshot(10.05, 5005, 1), 100.0, cpus=2) == pytest.approx(1.0)
    assert cores.thread_count(cores.free_cores(since, cores.IdleSnapshot(10.05, 5005, 1), 100.0, cpus=2), 2) == 2
    loaded = cores.IdleSnapshot(wall=10.0, idle_ticks=5000, runnable=7)
    assert cores.free_cores(loaded, cores.IdleSnapshot(10.05, 5005, 6), 100.0, cpus=2) == pytest.approx(-4.0)
    assert cores.thread_count(cores.free_cores(loaded, cores.IdleSnapshot(10.05, 5005, 6), 100.0, cpus=2), 2) == 1
    assert cores.free_cores(since, cores.IdleSnapshot(10.05, 5005), 100.0, cpus=2) is None
    assert cores.free_cores(since, cores.IdleSnapshot(11.0, 5100, 9), 100.0, cpus=2) == pytest.approx(1.0)  # idle time


@pytest.mark.parametrize("free, limit, threads", [(None, 2, 2), (0.0, 2, 1), (0.74, 2, 1), (0.76, 2, 2),
                                                  (1.0, 2, 2), (3.0, 2, 2), (1.0, 1, 1), (1.8, 4, 3)])
def test_one_thread_for_this_process_and_one_per_free_core(free, limit, threads):
    assert cores.thread_count(free, limit) == threads


def test_snapshots_read_the_machines_idle_time():
    first = cores.snapshot()
    if first is None:
        pytest.skip("/proc/stat cannot be read here (not Linux)")
    second = cores.snapshot()
    assert second.wall >= first.wall and second.idle_ticks >= first.idle_ticks
    assert second.runnable is None or second.runnable >= 1  # this test's own task is runnable
    assert 1 <= cores.threads_since(first) <= cores.thread_limit()


def test_using_sets_and_restores_the_thread_counts():
    mkl = pardiso.library()
    before = numba.get_num_threads(), mkl.MKL_Get_Max_Threads() if mkl else None
    with cores.using(1):
        assert numba.get_num_threads() == 1
        if mkl:
            assert mkl.MKL_Get_Max_Threads() == 1
    assert (numba.get_num_threads(), mkl.MKL_Get_Max_Threads() if mkl else None) == before


THREAD_LIMITS = ("OMP_NUM_THREADS", "NUMBA_NUM_THREADS", "MKL_NUM_THREADS")
"""Left out of the fresh interpreters' environment: a Dask cluster earlier in the session leaves
OMP_NUM_THREADS = 1 in this process (LocalCluster sets it in its own), which would give them one
thread."""


def _in_a_fresh_interpreter(code: str) -> subprocess.CompletedProcess:
    """``code`` run by a new Python of this environment without the thread limits (THREAD_LIMITS)."""
    if (os.cpu_count() or 1) < 2:
        pytest.skip("a 1-core machine: one thread only")
    repo = Path(__file__).resolve().parents[3]
    env = {**{k: v for k, v in os.environ.items() if k not in THREAD_LIMITS},
           "PYTHONPATH": os.pathsep.join([str(repo), str(repo / "tests")])}
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=600)


def test_one_thread_or_two_give_the_same_bits():
    """The kernels add in the serial order and PARDISO's reproducibility (iparm[33], set to the
    solve's thread count at the analysis) gives the same bits for any count: a solve on one thread
    and on two returns the same flow to the bit, PARDISO on one thread and on two."""
    code = """
import numpy as np
from helpers.synthetic_passages import plate_cascade
from solver.euler import EulerFlowConditions, EulerSettings, cores
from solver.euler.solve import Passage, solve_passage

assert cores.thread_limit() >= 2, cores.thread_limit()
mesh = plate_cascade(n_up=8, n_blade=16, n_down=8, ny=8, cell="triangle", camber_deg=-30.0)
conditions, settings = EulerFlowConditions(inlet_angle_deg=0.0, exit_mach_is=0.6), EulerSettings(progress=False)
results, counts = [], []
for threads in (1, 2):
    passage = Passage(mesh, conditions, settings)
    passage.threads = threads
    results.append(solve_passage(mesh, conditions, settings, passage=passage))
    lu = getattr(passage.stepper.factors, "factors", None)  # "auto": PARDISO where MKL loads
    counts.append(int(lu.iparm[33]) if hasattr(lu, "iparm") else threads)
one, two = results
assert one.converged and (one.threads, two.threads) == (1, 2)
assert counts == [1, 2], counts  # PARDISO on the solve's threads, not the machine's
assert one.iterations == two.iterations and one.factorisations == two.factorisations
for name in ("rho", "u", "v", "p"):
    assert np.array_equal(getattr(one, name), getattr(two, name)), name
assert np.array_equal(one.residual_history, two.residual_history)
print("same bits", one.iterations)
"""
    run = _in_a_fresh_interpreter(code)
    assert run.returncode == 0 and "same bits" in run.stdout, run.stdout + run.stderr


def test_two_python_threads_may_solve_at_once():
    """The parallel kernels' threading layer is thread-safe (numba's workqueue layer would abort
    the process: 'Concurrent access has been detected'): two solves in two Python threads of one
    process, as in a Dask worker with two threads, finish with the answer of one solve alone.
    In a fresh interpreter, so that an abort fails this test and not the session."""
    code = """
import threading
import numpy as np
from helpers.synthetic_passages import plate_cascade
from solver.euler import EulerFlowConditions, EulerSettings, solve_passage
from solver.euler.solve import Passage

mesh = plate_cascade(n_up=12, n_blade=21, n_down=12, ny=21, cell="triangle", camber_deg=-30.0)
conditions, settings = EulerFlowConditions(inlet_angle_deg=0.0, exit_mach_is=0.6), EulerSettings(progress=False)
alone = solve_passage(mesh, conditions, settings)
results = [None, None]
def solve(k):
    passage = Passage(mesh, conditions, settings)
    passage.threads = 2
    results[k] = solve_passage(mesh, conditions, settings, passage=passage)
threads = [threading.Thread(target=solve, args=(k,)) for k in range(2)]
[t.start() for t in threads]
[t.join() for t in threads]
assert all(np.array_equal(r.p, alone.p) for r in results)
print("both", alone.iterations)
"""
    run = _in_a_fresh_interpreter(code)
    assert run.returncode == 0 and "both" in run.stdout, run.stdout + run.stderr
