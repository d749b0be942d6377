"""Turbulent and compressible flat plates against standard laws.

Turbulent flat plate at Re = 1e7 per unit length, transition forced near the leading edge
(Tu = 20 %, Mayle's onset at Re_x = 8.5e3), compared station by station with the Coles-
Fernholz skin-friction law cf = 2 [ln(Re_theta)/0.384 + 4.127]^-2 (Nagib, Chauhan & Monkewitz
2007), evaluated at the march's own Re_theta so that the virtual origin does not enter.
Tolerance 5 % for 500 <= Re_theta < 2000 (low-Reynolds-number departures of the log-law fit and
of the Swafford-profile closure are of this size) and 3 % for Re_theta >= 2000, over
2e5 <= Re_x <= 1e7. For information (not asserted): against Schlichting's cf(Re_x) =
(2 log10 Re_x - 0.65)^-2.3 the march is 12.3 % (Re_x = 2e5) to 7.6 % (1e7) low; most of it is
the difference of the two laws themselves (Schlichting's lies 8 % above Coles-Fernholz at
Re_theta = 1.5e4), the rest the low-Re_theta behaviour just behind transition.

Compressible flat plates at edge Mach 0.8 against Eckert's reference-temperature method
(T*/Te = 0.5 + 0.039 Me^2 + 0.5 Taw/Te, adiabatic wall Taw/Te = 1 + r (g-1)/2 Me^2 with the
recovery factor r = Pr^(1/2) laminar, Pr^(1/3) turbulent, Pr = 0.72; Sutherland viscosity;
White 2006, Viscous Fluid Flow sections 7-4, 7-8): laminar cf sqrt(Re_x) = 0.664 sqrt(C*),
C* = rho* mu*/(rho_e mu_e); turbulent cf(Re_x) = (rho*/rho_e) cf_inc(Re*_x),
Re* = Re rho* mu_e/(rho_e mu*), cf_inc Schlichting's law, compared as the ratio to the
incompressible march at the same Re_x. The reference-temperature method is itself accurate to
about 1-2 % (laminar) and 3 % (turbulent) in this range; those are the tolerances.
"""

from __future__ import annotations

import numpy as np
import pytest

from solver.boundary_layer import (
    BoundaryLayerSettings,
    EdgePath,
    ViscousConditions,
    march_surface,
)

XI = np.geomspace(1e-5, 1.0, 400)


def _plate(reynolds, tu, mach):
    conditions = ViscousConditions(reynolds=reynolds, turbulence_intensity=tu, exit_mach=mach, pitch=1.0,
                                   exit_angle=0.0, total_temperature=300.0)
    path = EdgePath("suction", XI, XI, 0.0 * XI, np.ones_like(XI))
    return march_surface(path, conditions, BoundaryLayerSettings(transition="mayle"))


def _reference_temperature(mach, recovery, t0=300.0):
    """(T*/Te, mu*/mu_e) of Eckert's method with Sutherland's law."""
    taw = 1.0 + recovery * 0.2 * mach * mach
    ts = 0.5 + 0.039 * mach * mach + 0.5 * taw
    te = t0 / (1.0 + 0.2 * mach * mach)
    return ts, ts ** 1.5 * (te + 110.4) / (ts * te + 110.4)


def test_turbulent_flat_plate_against_coles_fernholz():
    result = _plate(1e7, 20.0, 1e-3)
    assert result.converged and result.turbulent_separation_x is None
    rex = 1e7 * XI
    band = (rex >= 2e5) & (rex <= 1e7)
    assert all(result.state[k] == "turbulent" for k in np.flatnonzero(band))
    rt = result.re_theta[band]
    law = 2.0 * (np.log(rt) / 0.384 + 4.127) ** -2
    error = np.abs(result.cf[band] / law - 1.0)
    assert np.all(error[rt < 2000] < 0.05)
    assert np.all(error[rt >= 2000] < 0.03)
    assert rt.min() > 500


def test_laminar_flat_plate_at_mach_0_8_against_reference_temperature():
    result = _plate(1e6, 0.01, 0.8)
    ts, mus = _reference_temperature(0.8, 0.72 ** 0.5)
    expected = 0.664 * np.sqrt(mus / ts)
    k = 200
    assert set(result.state) == {"laminar"}
    assert result.cf[k] * np.sqrt(1e6 * XI[k]) == pytest.approx(expected, rel=0.015)


def test_turbulent_flat_plate_at_mach_0_8_against_reference_temperature():
    compressible, incompressible = _plate(1e7, 20.0, 0.8), _plate(1e7, 20.0, 1e-3)
    ts, mus = _reference_temperature(0.8, 0.72 ** (1.0 / 3.0))
    schlichting = lambda re: (2.0 * np.log10(re) - 0.65) ** -2.3
    for re_x in (2e5, 1e6, 1e7):
        k = np.searchsorted(1e7 * XI, re_x)
        re = 1e7 * XI[k]
        expected = schlichting(re / (ts * mus)) / ts / schlichting(re)
        assert compressible.cf[k] / incompressible.cf[k] == pytest.approx(expected, rel=0.03)


def test_layer_past_natural_transition_is_not_held_at_the_turbulent_hk_limit():
    """NACA 0012 at Re 3e6, alpha 0, Tu 0.07 %, e^N (N_crit 9) on the panel speeds: natural
    transition near mid-chord, then a long transition zone (Mayle's spot rate at this Tu), where the
    layer is nearly laminar. Its Hk may exceed the turbulent direct-mode limit 2.5 there; it was
    held at exactly 2.5 in inverse mode and reported separated with Cf > 0 (x 0.50-0.73). The limit
    of a transitional station is the intermittency-weighted one (lag_entrainment.direct_limit):
    between transition and x = 0.95 (upstream of the trailing edge's outlier speeds) no station is
    solved inverse or reported separated, and none sits at Hk = 2.5."""
    from helpers.naca import naca

    from solver.boundary_layer import SurfaceDistribution, solve_boundary_layers
    from solver.panel.solve import solve_cascade

    upper, lower = naca("0012", 121)
    panel = solve_cascade(upper, lower, 0.0, 20.0, exit_mach=0.05)
    surfaces = {name: SurfaceDistribution(name, s.s[:-1], s.x[:-1], s.y[:-1], s.mach_is[:-1])
                for name, s in (("suction", panel.suction), ("pressure", panel.pressure))}
    conditions = ViscousConditions(reynolds=3e6, turbulence_intensity=0.07, exit_mach=0.05, pitch=20.0,
                                   exit_angle=panel.exit_flow_angle_deg)
    layer = solve_boundary_layers(surfaces, conditions, BoundaryLayerSettings(transition="en", n_crit=9.0)).suction
    assert layer.converged and layer.transition_kind == "natural"
    assert 0.4 < layer.transition_x < 0.6
    zone = (layer.x > layer.transition_x) & (layer.x < 0.95)
    assert zone.sum() > 10
    assert all(layer.state[k] != "separated" for k in np.flatnonzero(zone))
    assert np.all(layer.cf[zone] > 0.0)
    assert np.all(np.abs(layer.Hk[zone] - 2.5) > 1e-6)
