"""From starting parameters to the least-squares fit, in stages that avoid false minima.

The splines, the leading-edge angle and thickness and the construction parabolas enter the
blade very differently: the splines are well determined by the points downstream of P1, beta_c
and delta by the nose, while the parabola coefficient e2 of each side only bends the
leading-edge curve between the nose and P1 (the thickness polynomial matches the spline to
third order at P1 whatever e2 is), so the misfit has several shallow minima along e2. Hence:
1. each spline alone (no leading edge) on the points of its surface after P1 (a point at an
   end of the curve would sit on the tip of the distance cone, where it has no derivative),
   P1 held at its place along the surface (free to move off it): with no points upstream of
   it nothing else would hold it;
2. each side's leading edge alone, on that surface's points (with a round nose, its nu refined
   with e2): e2 by a scan over E2_STEPS values
   (E2_STEP apart from the value that puts P1 on the parabola, away from it: beyond it P1 would
   lie on the wrong side); the wells are narrow and move with beta_c and delta, so each local
   minimum of the scan (up to E2_CANDIDATES, the lowest first) is refined together with beta_c,
   delta and the start of the spline (P1's offset from the surface, beta_1, C(P1), which the
   leading edge matches) by a least-squares solve; of the refinements whose misfit is as good
   as the best (sum of squares within the factor 1 + ln(N) / N, what one parameter fitting
   noise gains by the Bayesian information criterion) the one with the fewest sign changes of
   the slope of curvature is kept: where the points cannot tell the parabolas apart, the
   smoother blade; then again with beta_c and delta fixed at the means of the two sides', so
   that both sides build with them (from the e2 found, scanning again only if that builds no
   blade);
3. the leading-edge parameters together (beta_c, delta, e2 and nu of both sides) on all points;
4. everything together on all points.
Each stage is bladegen.fit.solve.solve over a subset of the parameters.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from .model import (
    SURFACES,
    BladeParameters,
    ThroatCircle,
    slope_sign_changes,
)
from .solve import CHUNK, Problem, Solution, solve

E2_STEP = 0.5  # [1/b]
E2_STEPS = 60
E2_CANDIDATES = 3
CANDIDATE_EVALUATIONS = 60  # residual evaluations refining one e2 well


def _e2_limit(params: BladeParameters, name: str) -> float:
    """e2 [1/b] of the parabola through P1 of surface `name` (slope tan(beta_c) at the origin)."""
    x1, y1 = params.spline(name).nodes[0]
    e1 = np.tan(np.radians(params.leading_edge.construction_angle))
    return float((y1 - e1 * x1) / x1**2)


def _with_e2(params: BladeParameters, side: int, value: float) -> BladeParameters:
    le = params.leading_edge
    e2 = list(le.e2)
    e2[side] = value
    return params.with_leading_edge(replace(le, e2=(e2[0], e2[1])))


def _e2_wells(points: np.ndarray, name: str, throat: ThroatCircle, params: BladeParameters) -> list[float]:
    """The e2 [1/b] of the lowest local minima (up to E2_CANDIDATES) of the misfit of surface
    `name` on the scan grid."""
    side = SURFACES.index(name)
    away = -1.0 if name == "suction" else 1.0  # the suction P1 lies above its parabola
    grid = _e2_limit(params, name) + away * E2_STEP * np.arange(1, E2_STEPS + 1)
    problem = Problem({name: points}, throat, params, np.array([2 + side]))
    misfit = np.array([np.sum(problem.residual(np.array([value])) ** 2) for value in grid])
    wells = [i for i in range(grid.size)
             if misfit[i] <= misfit[max(i - 1, 0)] and misfit[i] <= misfit[min(i + 1, grid.size - 1)]]
    return [float(grid[i]) for i in sorted(wells, key=lambda i: misfit[i])[:E2_CANDIDATES]]


def side_leading_edge(points: np.ndarray, name: str, throat: ThroatCircle, params: BladeParameters,
                      shared: bool, wells: list[float] | None = None) -> Solution:
    """Stage 2 for one surface, refining e2 together with P1's offset, angle and curvature and,
    if `shared`, beta_c and delta: from each of the scan's wells (`shared`), else from the
    current e2 and only if that builds no blade from the wells; the best refinement is kept.
    `wells`: the scan's wells of `params` if already known (`Splines`), else scanned here."""
    side = SURFACES.index(name)
    nu = [4 + side] if params.leading_edge.three_halves is not None else []
    free = np.concatenate([[0, 1] if shared else [], [2 + side], nu, params.start_jet(name)]).astype(int)

    def refine(candidates: list[float]) -> list[Solution]:
        refined = []
        for e2 in candidates:
            try:
                refined.append(solve({name: points}, throat, _with_e2(params, side, e2), free,
                                     max_evaluations=CANDIDATE_EVALUATIONS))
            except ValueError:  # this e2 builds no leading edge
                continue
        return refined

    refined = [] if shared else refine([params.leading_edge.e2[side]])
    refined = refined or refine(_e2_wells(points, name, throat, params) if wells is None else wells)
    if not refined:
        raise ValueError(f"no construction parabola of the {name} side builds a leading edge ending at its P1")
    best = min(solution.cost(name) for solution in refined)
    equal = [solution for solution in refined if solution.cost(name) <= best * (1.0 + np.log(points.shape[0]) / points.shape[0])]
    return min(equal, key=lambda solution: (slope_sign_changes(solution.surfaces[name]), solution.cost(name)))


def fit_spline(points: np.ndarray, name: str, throat: ThroatCircle, params: BladeParameters) -> BladeParameters:
    """Stage 1 for surface `name`: its spline alone on `points` after P1, P1 held at its place
    along the surface."""
    start = int(np.argmin(np.linalg.norm(points - params.spline(name).nodes[0], axis=1)))
    return solve({name: points[start + 1:]}, throat, params, params.block(name)[1:], splines_only=True).parameters


def _sides(points, throat, params: BladeParameters, shared: bool, wells: dict | None = None) -> BladeParameters:
    """Both surfaces through stage 2, combined: each side's spline and e2 (and, if `shared`,
    the mean of the two sides' beta_c and delta); `wells`: {surface: the scan's wells of `params`}."""
    sides = {name: side_leading_edge(points[name], name, throat, params, shared, (wells or {}).get(name)).parameters
             for name in SURFACES}
    s, p = sides["suction"].leading_edge, sides["pressure"].leading_edge
    nu = None if s.three_halves is None else (s.nu(0), p.nu(1))
    le = replace(params.leading_edge, e2=(s.e2[0], p.e2[1]), three_halves=nu)
    if shared:
        le = replace(le, construction_angle=0.5 * (s.construction_angle + p.construction_angle),
                     root_thickness=0.5 * (s.root_thickness + p.root_thickness))
    return BladeParameters(le, sides["suction"].suction, sides["pressure"].pressure)


@dataclass(frozen=True)
class Splines:
    """Stage 1 of a fit and the e2 scan that starts stage 2: what the fits with and without the
    round-nose term share from one start. Neither involves nu: stage 1 fits the splines alone,
    and the scan builds its leading edges with nu = 0, which leaves the paper's thickness bit for
    bit (bladegen.leading_edge), so `round_nose` reuses both."""

    parameters: BladeParameters
    """The start with the splines fitted (stage 1)."""
    wells: dict
    """{surface: e2 [1/b] of the scan's lowest local minima (`_e2_wells` of `parameters`)}."""

    def round_nose(self) -> Splines:
        """The same with nu free on both sides, from 0 (bladegen.fit.model.LeadingEdgeParameters.round_nose)."""
        return replace(self, parameters=self.parameters.with_leading_edge(self.parameters.leading_edge.round_nose()))


def fit_splines(points: dict[str, np.ndarray], throat: ThroatCircle, start: BladeParameters) -> Splines:
    """Stage 1 from `start` and the e2 scan of its leading edges."""
    splines = start
    for name in SURFACES:
        splines = fit_spline(points[name], name, throat, splines)
    return Splines(splines, {name: _e2_wells(points[name], name, throat, splines) for name in SURFACES})


def fit_leading_edges(points: dict[str, np.ndarray], throat: ThroatCircle, splines: Splines,
                      lost: Callable[[BladeParameters], bool] | None = None, refit: bool = False) -> Solution:
    """Stages 2-4 from `splines` (`fit_splines`). `lost`: a test of the parameters after stage 2; where it
    holds, the fit is returned as stage 2 left it (evaluated, not solved), without stages 3-4, for a caller
    that only compares other fits with it (bladegen.fit.engine's first fit when it has lost the nose, its
    step 3); where those parameters build no blade the stages go on. `refit`: a fresh refit of the node
    refinement (bladegen.fit.refine), whose stage 4 without nu is one Levenberg-Marquardt run
    (bladegen.fit.solve.solve's restart None): measured on the real A2 file (tests/helpers/real_blade.py), its
    5 / 4-node refit took 150 evaluations instead of 300, the fit 2,097 instead of 2,327 (with the trials' one
    run). One run in the first fits' stage 4 as well broke the held-circle A2 fit of
    tests/bladegen/fit/test_fit_round_nose.py (a case with delta -4607) and moved real A2 to 10 suction nodes."""
    shared = _sides(points, throat, splines.parameters, shared=True, wells=splines.wells)
    leading_edge = _sides(points, throat, shared, shared=False)
    if lost is not None and lost(leading_edge):
        try:
            return solve(points, throat, leading_edge, max_evaluations=0)
        except ValueError:  # the two sides' leading edges build no blade together
            pass
    together = solve(points, throat, leading_edge, np.arange(leading_edge.leading_edge.size))
    one_run = refit and leading_edge.leading_edge.three_halves is None
    return solve(points, throat, together.parameters, restart=None if one_run else CHUNK)


def fit_parameters(points: dict[str, np.ndarray], throat: ThroatCircle, start: BladeParameters) -> Solution:
    """The least-squares fit of `points` ({surface: (N, 2)}) from `start` (stages 1-4)."""
    return fit_leading_edges(points, throat, fit_splines(points, throat, start))
