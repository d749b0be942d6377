"""How many threads a solve gets: the cores that were free while its passage was built.

The LU factorisations and solves (MKL PARDISO, OpenMP) and the compiled kernels (numba,
``kernels.py``) give the same bits on any number of threads (PARDISO's conditional numerical
reproducibility, iparm[33], holds from 1 thread up to the number it was set for; the kernels
add in the serial order), so the count is free to follow the machine. A2 medium at exit Mach
0.8 on the 2-core machine at load 7, one solve each: 7.9 s wall, 3.2 s CPU on one thread, 12.8 s
and 5.4 s forced onto two: where the other core is busy, a second thread waits for it at every
barrier (numba's OpenMP threads spinning). On an idle machine the second core shortens the
factorisations and the kernels.

Free cores are read from the kernel's idle time (/proc/stat, idle + iowait of all CPUs) over a
window in which this process runs one thread (``Passage`` building the face mesh, the
discretisation and the Jacobian pattern, 0.1-0.6 s on A2 medium): free = idle seconds / window
seconds; a solve takes 1 + floor(free + 1 - FREE_CORE) threads, at most the thread limits
(OMP_NUM_THREADS, MKL_NUM_THREADS or NUMBA_NUM_THREADS as numba and MKL read them). Where the
window is shorter than MIN_TICKS clock ticks (the idle time's resolution: 10 ms a tick), the
free cores are the CPUs less the tasks runnable (/proc/loadavg's fourth field, this process's
thread among them), the fewer of the counts at the window's two ends: at its start the last
level's OpenMP threads may still spin (runnable, yet about to sleep). Where neither can be read,
all of them.

Why the run queue: the compiled set-up (``connectivity.py``) made the window short. A2's ladder
start (7,274 cells) builds in ~15 ms CPU, medium in ~40 ms; at load 9 four of six windows (three
ladders) were 90-98 ms of wall, and a count of all threads there (the rule before) put those
levels on two threads: the ladders 1.8-2.7 s CPU against 1.2-1.3 s with both levels on one.
"""

from __future__ import annotations

import os
import time
from contextlib import contextmanager
from dataclasses import dataclass

FREE_CORE = 0.75
"""Idle fraction of a core over the window that counts as a free core for one more thread."""
MIN_TICKS = 10


@dataclass(frozen=True)
class IdleSnapshot:
    """Wall time [s], the summed idle time of all CPUs [clock ticks] and the tasks runnable (None
    where /proc/loadavg cannot be read) at one moment."""

    wall: float
    idle_ticks: int
    runnable: int | None = None


def _runnable() -> int | None:
    """The tasks runnable now, this one among them (/proc/loadavg: ``1.02 0.97 0.80 2/179 1234``)."""
    try:
        with open("/proc/loadavg", encoding="ascii") as load:
            return int(load.read().split()[3].split("/")[0])
    except (OSError, IndexError, ValueError):
        return None


def snapshot() -> IdleSnapshot | None:
    """Now's idle time from /proc/stat's first line (``cpu user nice system idle iowait ...``) and
    run queue; None where /proc/stat cannot be read (not Linux)."""
    try:
        with open("/proc/stat", encoding="ascii") as stat:
            fields = stat.readline().split()
        return IdleSnapshot(time.perf_counter(), int(fields[4]) + int(fields[5]), _runnable())
    except (OSError, IndexError, ValueError):
        return None


def free_cores(since: IdleSnapshot | None, now: IdleSnapshot | None, ticks_per_s: float,
               cpus: int | None = None) -> float | None:
    """Mean number of idle cores between two snapshots; over a window shorter than MIN_TICKS, the
    ``cpus`` (default os.cpu_count()) less the shorter of the two run queues (this process's task
    is one of them, on its own core); None if unknown."""
    if since is None or now is None:
        return None
    window = now.wall - since.wall
    if window * ticks_per_s < MIN_TICKS:
        if since.runnable is None or now.runnable is None:
            return None
        return float((cpus or os.cpu_count() or 1) - min(since.runnable, now.runnable))
    return (now.idle_ticks - since.idle_ticks) / ticks_per_s / window


def thread_count(free: float | None, limit: int) -> int:
    """Threads for a solve: one for this process's own core plus one per free core, at most ``limit``."""
    if free is None:
        return limit
    return max(1, min(limit, 1 + int(free + 1.0 - FREE_CORE)))


def thread_limit() -> int:
    """The most threads numba's and MKL's settings allow (numba's pool size; MKL's maximum where
    MKL is loaded: the factors of a solve that uses it have loaded it)."""
    import numba

    from . import pardiso

    limit = numba.config.NUMBA_NUM_THREADS
    mkl = pardiso.loaded()
    return min(limit, mkl.MKL_Get_Max_Threads()) if mkl is not None else limit


def threads_since(since: IdleSnapshot | None) -> int:
    """The thread count for a solve whose single-threaded set-up began at ``since``."""
    return thread_count(free_cores(since, snapshot(), os.sysconf("SC_CLK_TCK")), thread_limit())


@contextmanager
def using(threads: int):
    """numba's and MKL's thread counts of this thread set to ``threads`` inside the block (MKL's
    where it is loaded: a solve's factors have loaded it before they factorise), at most today's
    ``thread_limit()``: a limit may have fallen since the count was chosen (Dask's LocalCluster
    sets OMP_NUM_THREADS = 1 in its own process, and numba re-reads its settings when it compiles)."""
    import numba

    from . import pardiso

    threads = max(1, min(threads, thread_limit()))
    mkl = pardiso.loaded()
    kernels_before = numba.get_num_threads()
    numba.set_num_threads(threads)
    mkl_before = mkl.MKL_Set_Num_Threads_Local(threads) if mkl is not None else None
    try:
        yield
    finally:
        numba.set_num_threads(kernels_before)
        if mkl is not None:
            mkl.MKL_Set_Num_Threads_Local(mkl_before)
