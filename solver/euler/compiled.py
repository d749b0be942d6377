"""The decorator of the Euler solver's compiled functions: numba's ``njit`` cached on disk, with
numpy's floating-point semantics (a division by zero gives inf or nan, as the array code did,
instead of raising ZeroDivisionError; no checks in the loops). No fastmath: the operations are
done in the order written, so the results are those of the same formulas in numpy.

numba's cache checks only the source file of the function it compiled, yet a kernel inlines the
per-face functions of other files (and the registries' integer codes). So on import the cached
code of all of them is dropped when any of their sources changed (one digest over ``SOURCES``,
kept next to the cache): an edited flux never runs from a stale kernel.

``compiled_parallel`` kernels spread their loops over numba's threads (``prange``; the threading
layer numba picks, OpenMP here). Their thread count follows OMP_NUM_THREADS where it is set, as
MKL's does: Dask's workers set it to 1, so a worker's kernels stay on its one core; within that,
a solve sets it to the cores that are free (``cores.py``).
"""

from __future__ import annotations

import hashlib
import os
from functools import partial
from pathlib import Path


def _threads():
    """numba's thread pool no larger than OMP_NUM_THREADS where that is set (and NUMBA_NUM_THREADS
    is not): numba reads its size on import. The threading layer stays numba's default, OpenMP
    here, which is thread-safe (the workqueue layer aborts the process when two Python threads
    launch parallel kernels at once, as the threads of a Dask worker could); its threads spin at
    every barrier, so a solve takes a second one only where a core is free (``cores.py``)."""
    limit = os.environ.get("OMP_NUM_THREADS", "")
    if limit.isdigit() and int(limit) > 0:
        os.environ.setdefault("NUMBA_NUM_THREADS", limit)


_threads()
from numba import njit, prange  # noqa: E402 - after _threads, whose settings numba reads on import

HERE = Path(__file__).resolve().parent
SOURCES = ("compiled.py", "block_ilu.py", "connectivity.py", "gram_schmidt.py", "state_functions.py", "limiters.py", "limiter_functions.py", "kernels.py",
           "fluxes/__init__.py", "fluxes/face.py", "fluxes/roe.py", "fluxes/hllc.py")
CACHES = (HERE / "__pycache__", HERE / "fluxes" / "__pycache__")


def drop_stale_caches(sources, folders, pattern: str = "*.nb[ic]", stamp_name: str = "compiled-sources.sha256"):
    """Delete numba's cached files ``pattern`` in ``folders`` unless the digest of the files
    ``sources`` is the one stamped (``stamp_name`` in the first folder) when they were compiled;
    stamp the new digest. The compiled Jacobian of solver.interaction uses it for its own sources."""
    digest = hashlib.sha256(b"".join(Path(name).read_bytes() for name in sources)).hexdigest()
    stamp = Path(folders[0]) / stamp_name
    try:
        if stamp.is_file() and stamp.read_text() == digest:
            return
        for folder in folders:
            for cached in Path(folder).glob(pattern):
                cached.unlink(missing_ok=True)
        stamp.parent.mkdir(exist_ok=True)
        stamp.write_text(digest)
    except OSError:  # a read-only installation: numba caches elsewhere, nothing of ours to drop
        pass


drop_stale_caches([HERE / name for name in SOURCES], CACHES)
compiled = partial(njit, cache=True, error_model="numpy")
compiled_parallel = partial(njit, cache=True, error_model="numpy", parallel=True)
__all__ = ["compiled", "compiled_parallel", "drop_stale_caches", "prange"]
