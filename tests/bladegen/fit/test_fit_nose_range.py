"""A round nose is kept only with nu in the case key's range (bladegen.parse.THREE_HALVES_RANGE), so
that the case `bladegen fit` writes loads: measured on A2 with a circular nose of radius 0.008 b
(tests/helpers/real_blade.py), whose round-nose fit had nu = -1.5e7 on the pressure side and
`bladegen fit` stopped with the key's range error; it now keeps the paper's leading edge there."""

from __future__ import annotations

import pytest

from bladegen.fit.model import LeadingEdgeParameters
from bladegen.parse import THREE_HALVES_RANGE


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
