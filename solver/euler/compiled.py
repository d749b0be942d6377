"""The decorator of the Euler solver's compiled functions: numba's ``njit`` cached on disk, with
numpy's floating-point semantics (a division by zero gives inf or nan, as the array code did,
instead of raising ZeroDivisionError; no checks in the loops). No fastmath: the operations are
done in the order written, so the results are those of the same formulas in numpy."""

from __future__ import annotations

from functools import partial

from numba import njit

compiled = partial(njit, cache=True, error_model="numpy")
