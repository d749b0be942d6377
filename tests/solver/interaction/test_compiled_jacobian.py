"""The compiled complex-step Jacobian (solver.interaction.compiled_jacobian) against the numpy
evaluation it replaced (the closures of every station in 5 copies by stations.evaluate and
equations.with_rates, the rows in 8 copies by equations.station_rows), on mid-iteration states of
NACA 0012 with laminar, transition, turbulent and wake rows. Both evaluate the same formulas (the
compiled code is compiled from the same closure and interval functions), so they differ by the
rounding of numba's and numpy's elementary functions only."""

from __future__ import annotations

import numpy as np
import pytest
from test_newton_system import states

from solver.interaction.compiled_jacobian import FIELDS, OWN_COPIES, UPSTREAM_COPIES, _closure_copies
from solver.interaction.equations import station_rows, with_rates
from solver.interaction.newton import STEP
from solver.interaction.stations import LAMINAR, TURBULENT, Stations, evaluate


def numpy_copies(coupling, frozen, c3, theta, dstar, ue_c) -> Stations:
    """The 5 closure copies by numpy: copy q < 4 with variable q of (c3, theta, delta*, ue) perturbed."""
    values = np.stack([c3, theta, dstar, ue_c]).astype(complex)
    copies = values[None] + 1j * STEP * np.eye(5, 4)[:, :, None]
    return with_rates(evaluate(frozen.xi, copies[:, 1], copies[:, 2], copies[:, 3], copies[:, 0], frozen.kind,
                               coupling.gas), frozen.kind)


def numpy_jacobian(coupling, frozen, c3, theta, dstar, ue_c):
    """(R, dR/d own, dR/d upstream) by the numpy evaluation: the rows in 8 copies."""
    fields = numpy_copies(coupling, frozen, c3, theta, dstar, ue_c).__dict__
    own = Stations(**{k: v[list(OWN_COPIES)] if np.ndim(v) > 1 else v for k, v in fields.items()})
    upstream = Stations(**{k: v[list(UPSTREAM_COPIES)] if np.ndim(v) > 1 else v for k, v in fields.items()})
    r = station_rows(frozen, own, upstream)
    d = r.imag / STEP
    return r[0].real, d[:4].transpose(1, 2, 0), d[4:].transpose(1, 2, 0)


@pytest.fixture(scope="module")
def mid_iteration_states():
    return states((0, 3, 6))


def test_compiled_closures_equal_numpys(mid_iteration_states):
    """Every closure quantity of the 5 copies, its value and its complex-step derivative (the
    imaginary part over STEP), to 1e-13 of the largest of that quantity over the stations (measured:
    up to 2.5e-14)."""
    for coupling, it, xi in mid_iteration_states:
        _, ue_c, _, dstar = coupling.state(it)
        frozen = coupling.frozen(it.kind, xi)
        with np.errstate(all="ignore"):
            reference = numpy_copies(coupling, frozen, it.c3, it.theta, dstar, ue_c)
            values = _closure_copies(xi, it.c3, it.theta, dstar, ue_c, frozen.kind.astype(np.int64), STEP,
                                     coupling.gas.gamma, *coupling.gas.constants)
        for k, name in enumerate(FIELDS):
            expected = np.broadcast_to(getattr(reference, name), values.shape[:2])
            for part, scale in ((np.real, 1.0), (np.imag, STEP)):
                want, got = part(expected) / scale, part(values[..., k]) / scale
                assert np.abs(got - want).max() <= 1e-13 * (np.abs(want).max() + 1e-300), (name, part.__name__)


def test_compiled_jacobian_equals_the_numpy_evaluation(mid_iteration_states):
    """The residual and both derivative blocks of every row, to 1e-13 of the row's largest
    derivative (of the residual's largest value; measured: up to 3e-14 and 1.6e-14) on three states, the junction row
    (wake station 0, whose derivatives newton differentiates by hand) included; the states have
    laminar, transition and turbulent rows."""
    for coupling, it, xi in mid_iteration_states:
        _, ue_c, _, dstar = coupling.state(it)
        frozen = coupling.frozen(it.kind, xi)
        with np.errstate(all="ignore"):
            r, own, up = coupling.jacobian(frozen, it.c3, it.theta, dstar, ue_c)
            r_ref, own_ref, up_ref = numpy_jacobian(coupling, frozen, it.c3, it.theta, dstar, ue_c)
        scale = np.maximum(np.abs(own_ref).max(axis=2, keepdims=True), np.abs(up_ref).max(axis=2, keepdims=True)) + 1e-300
        assert np.abs((own - own_ref) / scale).max() < 1e-13
        assert np.abs((up - up_ref) / scale).max() < 1e-13
        assert np.abs(r - r_ref).max() < 1e-13 * np.abs(r_ref).max()
        previous = coupling.layout.previous
        has = previous >= 0
        transition = (it.kind[has] == TURBULENT) & (it.kind[previous[has]] == LAMINAR)
        assert transition.any() and np.any(it.kind == LAMINAR) and np.any(it.kind == TURBULENT)
