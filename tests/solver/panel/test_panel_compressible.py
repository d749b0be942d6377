"""Karman-Tsien estimate and inlet Mach number by continuity (solver/panel/compressible.py)."""

import numpy as np
import pytest

from solver.gas import total_to_static_pressure_ratio, total_to_static_temperature_ratio
from solver.panel import PanelInputError, solve_cascade
from solver.panel.compressible import (
    corrected_pressure,
    inlet_mach_from_exit,
    karman_tsien,
    mass_flow_function,
    surface_mach,
)
from solver.panel.exact import CascadeMap


def test_karman_tsien_limits():
    cp = np.linspace(-2.0, 1.0, 7)
    np.testing.assert_allclose(karman_tsien(cp, 1e-8), cp, rtol=1e-15)        # M -> 0
    m = 0.7
    small = 1e-7
    # small disturbances: Prandtl-Glauert cp / beta, relative difference O(cp)
    assert karman_tsien(small, m) == pytest.approx(small / np.sqrt(1 - m**2), rel=1e-6)


def test_mass_flow_function_matches_gas_relations():
    mach, g = np.linspace(0.05, 1.5, 12), 1.3
    rho_ratio = total_to_static_pressure_ratio(mach, g) ** (-1 / g)
    speed_of_sound_ratio = total_to_static_temperature_ratio(mach, g) ** -0.5
    np.testing.assert_allclose(mass_flow_function(mach, g), rho_ratio * mach * speed_of_sound_ratio,
                               rtol=1e-13)


def test_inlet_mach_by_continuity():
    m2, a1, a2 = 0.7, 20.0, -60.0
    m1 = inlet_mach_from_exit(m2, a1, a2)
    assert 0.0 < m1 < m2
    assert mass_flow_function(m1) * np.cos(np.radians(a1)) == pytest.approx(
        mass_flow_function(m2) * np.cos(np.radians(a2)), rel=1e-12)
    assert inlet_mach_from_exit(m2, 10.0, 10.0) == pytest.approx(m2, rel=1e-12)
    with pytest.raises(PanelInputError, match="exit_mach=0.95.*choked"):
        inlet_mach_from_exit(0.95, 75.0, -10.0)


def test_surface_mach_reference_and_incompressible_limit():
    mach, valid = surface_mach(np.array([1.0]), 0.6)
    assert mach[0] == pytest.approx(0.6, rel=1e-12) and valid[0]          # V = V2 -> M2
    ratio = np.linspace(0.0, 1.5, 16)
    mach, valid = surface_mach(ratio, 1e-4)
    np.testing.assert_allclose(mach / 1e-4, ratio, atol=1e-6)
    assert valid.all()
    mach, valid = surface_mach(ratio, 0.6)
    # monotonic in V; near stagnation Karman-Tsien overshoots p0: M clipped to 0 and flagged
    assert np.all(np.diff(mach) >= 0) and np.all(np.diff(mach[mach > 0]) > 0)
    assert np.array_equal(valid, mach <= 0.9)            # clipped only where M2 V/V2 <= 0.06
    mach, valid = surface_mach(ratio, 0.8)
    clipped = mach == 0.0
    assert np.array_equal(ratio[clipped], [0.0, 0.1, 0.2])   # KT overshoots p0 up to V/V2 ~ 0.25
    assert np.array_equal(valid[clipped], [True, True, False])   # flagged where 0.8 V/V2 > 0.1
    mach, valid = surface_mach(np.array([5.0]), 0.8)                       # beyond vacuum
    assert np.isnan(mach[0]) and not valid[0]


def test_solve_with_exit_mach_warns_where_out_of_range():
    f = CascadeMap().flow(100, 20.0)
    low = solve_cascade(f.suction, f.pressure, 20.0, f.pitch, exit_mach=0.3)
    assert low.warnings == []
    assert low.inlet_mach == pytest.approx(
        inlet_mach_from_exit(0.3, 20.0, low.exit_flow_angle_deg), rel=1e-12)
    np.testing.assert_allclose(low.suction.mach_is, surface_mach(low.suction.v_over_v2, 0.3)[0])
    high = solve_cascade(f.suction, f.pressure, 20.0, f.pitch, exit_mach=0.6)
    assert len(high.warnings) == 1 and high.warnings[0].startswith("suction surface")
    flagged = high.suction.mach_is > 0.9
    first = high.suction.x[np.flatnonzero(flagged)[0]]
    assert f"x = {first:.3f}.." in high.warnings[0]


@pytest.mark.parametrize("exit_mach", [0.01, 0.3, 0.6, 0.8, 0.95])
def test_corrected_pressure_is_defined_exactly_where_surface_mach_is_finite(exit_mach):
    """The coupled solver's range check (corrected_pressure's mask) against surface_mach's finite
    Mach numbers, over speed ratios from 0 to far beyond the correction's limit, and inf and NaN."""
    ratio = np.concatenate([np.linspace(0.0, 50.0, 20001), np.geomspace(1e-12, 1e12, 2001), [np.inf, -np.inf, np.nan]])
    with np.errstate(all="ignore"):
        mach, _ = surface_mach(ratio, exit_mach)
        _, defined = corrected_pressure(ratio, exit_mach)
    assert np.array_equal(defined, np.isfinite(mach))
    assert not defined.all()                 # the range covers the undefined side too
