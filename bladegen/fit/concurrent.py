"""Independent solves of a fit run ahead on forked worker processes, their results taken in order.

The fit's decisions stay serial: a computation started ahead (`Ahead`) is one the serial code may
ask for next, and its result is the one that code would compute itself, since the child is a fork
of this process at that moment (the same memory, the same numpy and scipy code on the same bytes);
only the pickled result comes back. One the serial code does not ask for is dropped (its process
killed). `InOrder` gives the outcomes of a list of tasks in their order with up to `workers`
of them computing at once, so a loop that stops at the first outcome that helps stops where the
serial loop stops, with the same value in hand.

Workers (`worker_count`): BLADEGEN_FIT_WORKERS if set (1: everything computed in this process, the
serial path); else 1 where worker processes would compete with others for the cores or fork an
unsafe process (a pytest-xdist worker, a daemonic process, a call off the main thread, as in a Dask
worker's task thread, or a process that is itself one of these workers); else the cores this
process may use (os.sched_getaffinity), at most MAX_WORKERS. Fork only (Linux): nothing is pickled
on the way in, so the tasks may be closures over the fit's state. With more than one worker the fit
runs with one BLAS thread per process (bladegen.fit.engine.fit_blade, threadpoolctl; the workers are
forked with it): OpenBLAS's two threads in each of two processes on two cores made the same work take
about 20 % more CPU (real A2: the serial work of a two-worker run 15.3 and 14.5 s against 12.8 and 12.9 s
serially, load 2; with one BLAS thread 13.1 and 14.6 s against 12.4 and 14.4 s, the same fit).

A worker that dies before its result (killed, out of memory) does not hang the fit: its task is
computed in this process instead, with a WorkerLostWarning naming the process and its exit.
"""

from __future__ import annotations

import os
import pickle
import signal
import threading
import multiprocessing
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Generic, TypeVar

T = TypeVar("T")

WORKERS_VARIABLE = "BLADEGEN_FIT_WORKERS"
"""Environment variable forcing the worker count (a positive integer; 1 is the serial path)."""
MAX_WORKERS = 2
"""Most worker processes a fit runs at once: its independent solves come two or three at a time."""

_in_worker = False
"""True in a worker process (a fork of a fit): its own tasks run serially, no pool inside a pool."""


class WorkerLostWarning(RuntimeWarning):
    """A worker process ended without its result; the task was computed in this process instead."""


def worker_count() -> int:
    """The number of processes a fit's independent solves may use at once (see the module text)."""
    forced = os.environ.get(WORKERS_VARIABLE)
    if forced is not None:
        try:
            count = int(forced)
        except ValueError:
            count = 0
        if count < 1:
            raise ValueError(f"{WORKERS_VARIABLE} = {forced!r}: expected a positive integer number of worker "
                             f"processes (1: the serial path)")
        return count
    if (_in_worker or "PYTEST_XDIST_WORKER" in os.environ or multiprocessing.current_process().daemon
            or threading.current_thread() is not threading.main_thread() or not hasattr(os, "fork")):
        return 1
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1
    return max(1, min(MAX_WORKERS, cores))


@dataclass(frozen=True)
class Outcome(Generic[T]):
    """A task's return value, or the exception it raised."""

    value: T | None = None
    error: BaseException | None = None

    def get(self) -> T:
        """The value; raises the task's exception if it raised one."""
        if self.error is not None:
            raise self.error
        return self.value


def _outcome(task: Callable[[], T]) -> Outcome[T]:
    try:
        return Outcome(value=task())
    except Exception as exc:  # noqa: BLE001 - a worker's boundary: raised where the result is asked for, as serially
        return Outcome(error=exc)


class Ahead(Generic[T]):
    """`task()` computed on a forked child process from now on; `outcome()` waits for it, `drop()` kills it."""

    def __init__(self, task: Callable[[], T]):
        self.task = task
        read, write = os.pipe()
        pid = os.fork()
        if pid == 0:  # the child: compute, send the pickled outcome, leave without running this process's exit code
            global _in_worker
            _in_worker, status = True, 1
            try:
                os.close(read)
                data = pickle.dumps(_outcome(task), protocol=pickle.HIGHEST_PROTOCOL)
                with os.fdopen(write, "wb") as pipe:
                    pipe.write(data)
                status = 0
            finally:  # an unpicklable result exits 1: computed in the parent (`outcome`)
                os._exit(status)
        os.close(write)
        self.pid, self._read, self._done, self._reaped = pid, read, None, False
        self.cpu = 0.0
        """CPU time [s] the worker process used (user and system), once its outcome is taken or it is dropped."""

    def outcome(self) -> Outcome[T]:
        """The task's outcome; computed here (with a WorkerLostWarning) if the child ended without it."""
        if self._done is None:
            pipe, self._read = os.fdopen(self._read, "rb"), None  # closed by the `with`, even if interrupted
            with pipe:
                data = pipe.read()
            status = self._reap()
            if os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0:  # the whole outcome written
                self._done = pickle.loads(data)
            else:
                end = (f"signal {os.WTERMSIG(status)}" if os.WIFSIGNALED(status)
                       else f"exit status {os.WEXITSTATUS(status)}")
                warnings.warn(f"bladegen.fit worker process {self.pid} ended ({end}) without its result; "
                              f"computed in this process instead", WorkerLostWarning, stacklevel=2)
                self._done = _outcome(self.task)
        return self._done

    def _reap(self) -> int:
        """Wait for the worker process to end; its wait status (its CPU time in `cpu`)."""
        _, status, usage = os.wait4(self.pid, 0)
        self.cpu, self._reaped = usage.ru_utime + usage.ru_stime, True
        return status

    def drop(self) -> None:
        """Kill the child if its outcome was not taken (a result the serial code does not ask for)."""
        if self._done is None:
            if not self._reaped:  # (reaped already where `outcome` was interrupted computing the task here)
                os.kill(self.pid, signal.SIGKILL)
                self._reap()
            if self._read is not None:
                os.close(self._read)
            self._done = Outcome(error=RuntimeError("dropped"))


class InOrder(Generic[T]):
    """The outcomes of tasks (callables, or computations already started ahead by this process) taken in
    their order, some passed over: `take(i)` drops the tasks before i not taken, and with `workers` > 1
    keeps up to `workers` of them computing at once on forked children, started in order from i. With
    `workers` == 1 (and in a worker process) each task is computed here when it is taken: the serial path.
    `close()` (or leaving a `with` block) drops those started and not taken."""

    def __init__(self, tasks: Sequence[Callable[[], T] | Ahead[T]], workers: int):
        self.tasks = list(tasks)
        self.workers = 1 if _in_worker else workers
        self._started: dict[int, Ahead[T]] = {}
        self._next = 0  # the first task not started

    def extend(self, tasks: Sequence[Callable[[], T] | Ahead[T]]) -> int:
        """Append `tasks`; the index of the first of them."""
        first = len(self.tasks)
        self.tasks.extend(tasks)
        return first

    def take(self, index: int) -> Outcome[T]:
        """The outcome of task `index` (those before it not taken are dropped)."""
        for passed in [k for k in self._started if k < index]:
            self._started.pop(passed).drop()
        task = self.tasks[index]
        if self.workers <= 1:
            return task.outcome() if isinstance(task, Ahead) else _outcome(task)
        self._next = max(self._next, index)
        while self._next < min(index + self.workers, len(self.tasks)):
            ahead = self.tasks[self._next]
            self._started[self._next] = ahead if isinstance(ahead, Ahead) else Ahead(ahead)
            self._next += 1
        return self._started.pop(index).outcome()

    def close(self) -> None:
        """Drop the tasks started and not taken."""
        for ahead in self._started.values():
            ahead.drop()
        self._started.clear()

    def __enter__(self) -> InOrder[T]:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
