"""The slope-of-curvature sign-change count ignores the round-off sign of dC/ds at a curvature ramp's join
J to its trailing-edge arc, where dC/ds is zero by construction (bladegen.analysis.ROUND_OFF_ZERO), and
still counts a change into a value above that round-off."""

from __future__ import annotations

import numpy as np
from helpers import CASES

from bladegen.analysis import ROUND_OFF_ZERO, sign_changes, surface_report
from bladegen.app.case import load_case
from bladegen.app.run.pipeline import case_section


class _LastValue:
    """``surface`` with its dC/ds at the parameter ``at`` replaced by ``value`` (all else as the surface's)."""

    def __init__(self, surface, at: float, value: float):
        self.surface, self.at, self.value = surface, at, value

    def geometry(self, tau):
        geometry = dict(self.surface.geometry(tau))
        slope = np.array(geometry["dcurvature_ds"], dtype=float)
        slope[np.asarray(tau) == self.at] = self.value
        geometry["dcurvature_ds"] = slope
        return geometry

    def __getattr__(self, name):
        return getattr(self.surface, name)


def test_the_ramps_zero_slope_at_the_join_has_no_sign():
    surface = case_section(load_case(CASES / "B2_round_te")).designed_surface("pressure")
    assert surface.spline.a.shape[1] == 6  # the pressure side ends through a curvature ramp
    tau = surface.sample_parameters(1600)
    tau = tau[(tau >= surface.checked_from) & (tau <= surface.checked_to)]
    join = float(tau[-1])
    slopes = surface.geometry(tau)["dcurvature_ds"]
    scale = float(np.max(np.abs(slopes)))
    assert join == surface.checked_to and abs(slopes[-1]) < ROUND_OFF_ZERO * scale  # zero by construction
    counted = len(sign_changes(surface, "dcurvature_ds", tau))
    assert counted == len(surface_report(surface, {}).slope_of_curvature_sign_changes)
    for sign in (1.0, -1.0):  # the round-off's sign either way: the same count
        flipped = _LastValue(surface, join, sign * 0.5 * ROUND_OFF_ZERO * scale)
        assert len(sign_changes(flipped, "dcurvature_ds", tau)) == counted
    # a value above round-off, opposite to the ramp's last samples, is a change and is counted
    beyond = _LastValue(surface, join, -np.sign(slopes[-2]) * 1e-6 * scale)
    assert len(sign_changes(beyond, "dcurvature_ds", tau)) == counted + 1


def test_the_arcs_zero_slope_has_no_sign_in_the_fits_count():
    """bladegen.fit.model.slope_sign_changes (the fit's whole-surface count, test_fit_kiock's) on the designed
    round trailing edges: the arc's dC/ds is zero, its round-off (measured at most 4.9e-12 1/b^2 against a
    largest |dC/ds| of 2.6e5-1.3e6) has no sign, so the arc adds no change to the count (it had added 64-70 per
    surface); a wave of dC/ds well above round-off on the arc still would."""
    from bladegen.fit.model import slope_sign_changes

    for name in ("A2_round_te", "B2_round_te"):
        for side in ("suction", "pressure"):
            surface = case_section(load_case(CASES / name)).designed_surface(side)
            tau = surface.sample_parameters(200)[1:]
            slopes = surface.geometry(tau)["dcurvature_ds"]
            on_arc = tau > surface.parts - 1
            assert np.max(np.abs(slopes[on_arc])) < 1e-11 < ROUND_OFF_ZERO * np.max(np.abs(slopes))
            before = np.sign(slopes[~on_arc & (np.abs(slopes) > ROUND_OFF_ZERO * np.max(np.abs(slopes)))])
            assert slope_sign_changes(surface) == int(np.sum(before[1:] != before[:-1]))
            middle = float(tau[on_arc][len(tau[on_arc]) // 2])  # a dC/ds opposite to the last sign before the arc
            waved = _LastValue(surface, middle, -before[-1] * 1e-3 * np.max(np.abs(slopes)))
            waved.sample_parameters = surface.sample_parameters
            assert slope_sign_changes(waved) == slope_sign_changes(surface) + 1
