"""A round nose is kept only with nu in the case key's range (bladegen.parse.THREE_HALVES_RANGE), so
that the case `bladegen fit` writes loads: measured on A2 with a circular nose of radius 0.008 b
(tests/helpers/real_blade.py), whose round-nose fit had nu = -1.5e7 on the pressure side and
`bladegen fit` stopped with the key's range error; it now keeps the paper's leading edge there."""

from __future__ import annotations

import pytest

from bladegen.fit.model import LeadingEdgeParameters
from bladegen.parse import SHOULDER_THICKNESS_RANGE, THREE_HALVES_RANGE


@pytest.mark.parametrize(("nu", "writable"), [
    (None, True),  # the paper's thickness: nothing to write
    ((0.0, 0.0), True),
    ((THREE_HALVES_RANGE.lo, THREE_HALVES_RANGE.hi), True),  # the closed ends
    ((5.66, -1.5e7), False),
    ((THREE_HALVES_RANGE.hi * (1.0 + 1e-12), 0.0), False),
    ((float("nan"), 0.0), False),
])
def test_round_nose_in_case_range(nu, writable):
    assert LeadingEdgeParameters(41.7, 0.143, (-4.0, 22.0), nu).in_case_range() is writable


@pytest.mark.parametrize(("mu", "w0", "writable"), [
    ((-0.09, 0.05), (1e-6, 0.002), True),  # A1's fit with the circle: the suction w0 at its lower bound
    ((SHOULDER_THICKNESS_RANGE.lo, 0.0), (0.002, 0.002), False),  # delta + mu = 0.143 - 0.5 < 0
    ((0.6, 0.0), (0.002, 0.002), False),
    ((0.0, 0.0), (0.5, 0.002), True),  # ln w0 read within its limits: w0 = 0.1 b, the key's closed end
])
def test_shoulder_in_case_range(mu, w0, writable):
    """With a shoulder, mu, delta + mu and w0 in the keys' ranges, nu the circular nose's."""
    import math
    le = LeadingEdgeParameters(41.7, 0.143, (-4.0, 22.0), None, (*mu, *(math.log(w) for w in w0)))
    assert le.in_case_range() is writable
    e1 = math.tan(math.radians(41.7))
    assert le.nu(0) == le.nu(1) == pytest.approx(-(1.0 + e1 * e1) / (2.0 * 0.143), rel=1e-15)
    assert le.size == 8 and le.with_vector(le.vector()) == le
