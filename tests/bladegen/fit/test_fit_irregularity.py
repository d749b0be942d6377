"""The fit's check for splines that are no fair blade surface (bladegen.fit.model.irregularity):
the Bernstein bound that settles most segments before the exact minimum of their speed never
changes the verdict."""

from __future__ import annotations

import numpy as np

from bladegen.fit import model
from bladegen.fit.model import irregularity
from bladegen.quartic import fit_quartic


def _exact(coefficients: np.ndarray, monkeypatch) -> str | None:
    """The verdict by the exact minimum alone (the bound can settle nothing)."""
    with monkeypatch.context() as patch:
        patch.setattr(model, "BOUND_MARGIN", np.inf)
        return irregularity(coefficients)


CUSP = np.zeros((5, 2))
CUSP[:4, 0] = [0.0, 1.0, -1.9, 3.8 / 3.0]


def test_near_cusp_found():
    """x'(u) = 1 - 3.8 u + 3.8 u^2 (y = 0): speed 0.05 at u = 0.5 against the chord 0.367, a ratio
    of 0.14, below MIN_SPEED_RATIO (0.25), though x rises all along."""
    assert irregularity(CUSP[None]) == "spline segment 1 nearly stops (a near-cusp)"


def test_bound_keeps_the_exact_verdict(monkeypatch):
    """On 2000 random 3-segment splines, fair ones and ones with a near-cusp (every other one has
    the near-cusp segment above, perturbed, in its middle), the verdict with the Bernstein bound
    is the exact one."""
    rng = np.random.default_rng(7)
    verdicts = {"fair": 0, "near-cusp": 0, "turns back": 0}
    for sample in range(2000):
        coefficients = rng.standard_normal((3, 5, 2)) * np.array([1.0, 1.0, 0.5, 0.3, 0.1])[:, None]
        coefficients[:, 1, 0] = np.abs(coefficients[:, 1, 0]) + 0.5  # x' > 0 at the start of each segment
        if sample % 2:
            coefficients[1] = CUSP + 0.03 * rng.standard_normal((5, 2))
        verdict = irregularity(coefficients)
        assert verdict == _exact(coefficients, monkeypatch)
        verdicts["fair" if verdict is None else "near-cusp" if "near-cusp" in verdict else "turns back"] += 1
    assert verdicts["fair"] > 100 and verdicts["near-cusp"] > 100, verdicts


def _straight(xs) -> np.ndarray:
    """Coefficients of the quartic spline through nodes (x, 0), straight ends (bladegen.quartic)."""
    nodes = np.column_stack([xs, np.zeros(len(xs))])
    return fit_quartic(nodes, 0.0, 0.0, 0.0).coefficients


def test_a_short_last_segment_slowing_is_caught_with_the_short_ratio():
    """Nodes x = 0, 0.5, 1, 1.2 on a line: the last segment (chord 0.2 after 0.5) leaves its node at
    about the speed of the one before and slows to 0.48 of its chord (measured on 4001 samples), above
    MIN_SPEED_RATIO (0.25) but below a short ratio of 0.5 (a big nose's, bladegen.fit.start)."""
    coefficients = _straight([0.0, 0.5, 1.0, 1.2])
    assert irregularity(coefficients) is None
    assert irregularity(coefficients, short_ratio=0.5) == "spline segment 3 nearly stops (a near-cusp)"
    assert irregularity(coefficients, short_ratio=0.45) is None


def test_the_short_ratio_holds_only_a_short_last_segment():
    """Nodes x = 0, 0.15, 0.3, 1.2: the last segment, longer than the one before it, speeds up from a slow
    node, its least speed 0.415 of its chord, and the second (0.15 before 0.9) 0.62 (4001 samples each): the
    short ratio asks neither (only a last segment shorter than the one before must slow within itself)."""
    coefficients = _straight([0.0, 0.15, 0.3, 1.2])
    assert irregularity(coefficients) is None
    assert irregularity(coefficients, short_ratio=0.7) is None
