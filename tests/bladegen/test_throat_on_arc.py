"""Throat node on the offset of the blade above's trailing-edge arc (bladegen.throat.place_throat_node_on_arc):
the conditions that define the placement checked directly, on a circle (closed-form angle) and an ellipse
(Brent), cold and warm starts, a throat with no solution; and the curvature ramp's polynomial."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest
from numpy.polynomial import Polynomial

from bladegen.app.case import parse_case, read_case_file
from bladegen.blade import spline_nodes, trailing_edge_arcs
from bladegen.errors import ThroatError
from bladegen.polycurve import PiecewiseCurve, segment_lengths
from bladegen.throat import place_throat_node_on_arc
from bladegen.trailing_edge import _ramp_polynomial

CASES = Path(__file__).resolve().parents[2] / "cases"


def inputs(shape: str, **more):
    """The suction spline's placement inputs of A2 with a 2 % trailing edge of ``shape`` (as bladegen.blade
    gives them): nodes with P_n at the join, k, the ellipse, the blade above's shift, o, the end angles and
    curvatures."""
    data = copy.deepcopy(read_case_file(CASES / "A2" / "case.toml"))
    data["trailing_edge"] = {"shape": shape, "thickness": 0.02, **more}
    spec = parse_case(data, "case.toml", CASES / "A2").blade
    arc = trailing_edge_arcs(spec)["suction"]
    nodes = spline_nodes(spec.suction)
    nodes[-1] = arc.join
    s = spec.suction
    return (nodes, s.throat_index, arc.ellipse, (0.0, spec.cascade.resolved_pitch), spec.cascade.resolved_throat,
            s.start_angle, s.start_curvature, s.end_angle, arc.join_curvature)


def offset_foot(ellipse, shift, node):
    """(foot Q on the shifted ellipse nearest ``node``, the ellipse's unit outward normal there), by a dense
    sample refined with Newton's method on (node - Q) . E'(phi) = 0: independent of the placement's solve."""
    phi = np.linspace(-np.pi, np.pi, 20001)
    q, _ = ellipse.offset_frame(phi, shift)
    p = phi[np.argmin(np.linalg.norm(q - node, axis=-1))]
    for _ in range(50):
        e0, e1, e2 = ellipse.derivatives(np.array(p), 2)
        e0 = e0 + np.asarray(shift)
        g, dg = (node - e0) @ e1, -e1 @ e1 + (node - e0) @ e2
        p -= g / dg
    foot, normal = ellipse.offset_frame(np.array([p]), shift)
    return foot[0], normal[0]


@pytest.mark.parametrize(("shape", "more"), [("circle", {}), ("ellipse", {"ratio": 2.0})])
def test_placement_meets_its_conditions(shape, more):
    """Node k at o from the blade above's arc along its normal, the spline perpendicular there (1e-12), and
    A the fixed point: A1 the first segment's length, A_n the end scale whose end curvature is the arc's
    (1e-12 relative)."""
    args = inputs(shape, **more)
    nodes, k, ellipse, shift, o = args[:5]
    placed, foot = place_throat_node_on_arc(*args)
    node = placed.nodes[k]
    q, normal = offset_foot(ellipse, shift, node)
    assert np.linalg.norm(q - foot) < 1e-12
    assert np.linalg.norm(node - q) == pytest.approx(o, abs=1e-12)
    assert abs(normal[0] * (node - q)[1] - normal[1] * (node - q)[0]) < 1e-12  # along the normal
    curve = PiecewiseCurve(placed.coefficients)
    tangent = curve.derivative(np.array([float(k)]), 1)[0]
    assert abs(tangent @ normal) / np.linalg.norm(tangent) < 1e-12  # perpendicular to the throat line
    assert segment_lengths(placed.coefficients[0]) == pytest.approx(placed.a_start, rel=1e-12)
    end = curve.geometry(np.array([float(curve.segments)]))
    assert end["curvature"][0] == pytest.approx(args[-1], rel=1e-12)
    assert np.array_equal(placed.nodes[np.arange(len(nodes)) != k], nodes[np.arange(len(nodes)) != k])
    assert placed.iterations <= 8  # Newton from the cold start (the plain passes took 10-200)


def test_warm_start_lands_on_the_same_placement():
    """Started from a nearby A (1e-3 off, or 1e-7 as a fit's Jacobian step is) or from the cold start: the
    same root to round-off, in fewer Newton iterations from 1e-7."""
    args = inputs("circle")
    cold, _ = place_throat_node_on_arc(*args)
    for off in (1e-3, 1e-7):
        warm, _ = place_throat_node_on_arc(*args, start=((1.0 + off) * cold.a_start, (1.0 - off) * cold.a_end))
        assert warm.a_start == pytest.approx(cold.a_start, rel=1e-12)
        assert warm.a_end == pytest.approx(cold.a_end, rel=1e-12)
        assert np.max(np.abs(warm.nodes - cold.nodes)) < 1e-14
    assert warm.iterations < cold.iterations


def test_no_perpendicular_point_is_a_clear_error():
    args = list(inputs("circle"))
    args[4] = 5.0  # o far beyond the pitch: the offset circle holds no perpendicular point
    with pytest.raises(ThroatError, match="throat o = 5 from the trailing-edge arc"):
        place_throat_node_on_arc(*args)


def test_ramp_polynomial_is_numpy_polynomials_bit_for_bit():
    """The curvature ramp's p(xi) (bladegen.trailing_edge.curvature_ramp) in float arithmetic equals what
    numpy.polynomial builds, p'' = c + (C_j - c)(3 xi^2 - 2 xi^3) integrated twice, p(1) = p'(1) = 0."""
    rng = np.random.default_rng(7)
    for _ in range(2000):
        c, c_j = rng.normal() * 10 ** rng.uniform(-3, 3), rng.normal() * 10 ** rng.uniform(-1, 3)
        p = Polynomial([c, 0.0, 3.0 * (c_j - c), -2.0 * (c_j - c)]).integ(2)
        p = p - p(1.0) - p.deriv()(1.0) * Polynomial([-1.0, 1.0])
        assert np.array_equal(np.array(_ramp_polynomial(c, c_j)), np.pad(p.coef, (0, 6 - p.coef.size)))


CYCLING = (  # a suction placement of the real A2 file's joined fit (tests/helpers/real_blade.py), An = 0.0017 b,
    # warm-started: its passes cycle at the map's round-off until max_iterations
    [[0.09606456390743733, 0.0715728334924676], [0.13162715537317674, 0.07859923658431098],
     [0.1703534469640279, 0.08034972587332385], [0.22945352483470968, 0.06859993787512664],
     [0.3343503394422241, 0.002724771996584882], [0.5283729874940298, -0.16331751594488741],
     [0.8083211283587508, -0.550816350706027], [0.9991596425127481, -0.9310767099605383]],
    5, ((0.9947237778156925, -0.9447527146154537), (0.490060502430147, -0.8716884213742384), 0.01060336988322972),
    (0.0, 1.2219053316182555), 0.633471422242092, 14.884525199518423, -2.7661957984680017, -65.28589863766106,
    -94.30964033251344, (0.03627950924973559, 0.001703498612852886))


def test_cycling_passes_are_skipped_bit_for_bit(monkeypatch):
    """Where the passes cycle, skipping whole cycles gives the placement of running every pass, to the bit,
    with fewer maps: the cycle is real (more than max_iterations / 2 maps saved)."""
    import bladegen.throat as throat
    from bladegen.trailing_edge import TrailingEdgeEllipse

    nodes, k, (tip, axis, radius), shift, o, b1, c1, bn, cn, start = CYCLING
    ellipse = TrailingEdgeEllipse(np.array(tip), np.array(axis), radius, radius)
    maps = []
    call = throat._OffsetPlacement.__call__
    monkeypatch.setattr(throat._OffsetPlacement, "__call__", lambda self, *a: maps.append(a) or call(self, *a))
    outcomes = {}
    for skip in (False, True):
        maps.clear()
        placed, foot = place_throat_node_on_arc(np.array(nodes), k, ellipse, shift, o, b1, c1, bn, cn, start=start,
                                                skip_cycles=skip)
        outcomes[skip] = (placed, foot, len(maps))
    (every, foot_every, maps_every), (skipped, foot_skipped, maps_skipped) = outcomes[False], outcomes[True]
    assert every.iterations == skipped.iterations == 100
    assert np.array_equal(every.nodes, skipped.nodes) and np.array_equal(every.coefficients, skipped.coefficients)
    assert (every.a_start, every.a_end) == (skipped.a_start, skipped.a_end) and np.array_equal(foot_every, foot_skipped)
    assert maps_every - maps_skipped > 50
