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
window is shorter than MIN_TICKS clock ticks a CPU or /proc/stat cannot be read, all of them.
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
    """Wall time [s] and the summed idle time of all CPUs [clock ticks] at one moment."""

    wall: float
    idle_ticks: int


def snapshot() -> IdleSnapshot | None:
    """Now's idle time from /proc/stat's first line (``cpu user nice system idle iowait ...``); None
    where it cannot be read (not Linux)."""
    try:
        with open("/proc/stat", encoding="ascii") as stat:
            fields = stat.readline().split()
        return IdleSnapshot(time.perf_counter(), int(fields[4]) + int(fields[5]))
    except (OSError, IndexError, ValueError):
        return None


def free_cores(since: IdleSnapshot | None, now: IdleSnapshot | None, ticks_per_s: float) -> float | None:
    """Mean number of idle cores between two snapshots, None if unknown or the window is too short."""
    if since is None or now is None:
        return None
    window = now.wall - since.wall
    if window * ticks_per_s < MIN_TICKS:
        return None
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
