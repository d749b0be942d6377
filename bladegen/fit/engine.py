"""`fit_blade`: the quartic-spline blade (paper eqs. 9-12, 20-21) nearest to given points.

1. The throat circle: centre c = P_TE,p + (0, S), P_TE,p the last fitted pressure point; radius
   the given throat o or, by default, the data's (bladegen.fit.throat).
2. Starting parameters read off the points (bladegen.fit.start) with `nodes` nodes per surface,
   START_NODES (the paper's four) when left out, the suction throat node at the throat point.
3. The least-squares fit of the normal distances (bladegen.fit.strategy, .solve), the throat
   node placed on the circle by the throat solver in every evaluation, so the fitted cascade has
   the throat o. Where the refinement of step 5 would take its warm route (the data's scatter,
   bladegen.fit.refine.warm_scatter) and the fit has lost the nose after its stage 2 (refine.nose_found),
   that fit is kept as it is, stages 3-4 not run: the warm route then fits afresh with one more node
   first and only compares with it (refine.WARM_SCATTER). Measured on the 38 staged fits of
   tests/bladegen/fit (the bench_fit --real files among them): a nose lost after stage 2 was lost after stage 4 too
   (the real A2 file delta -25.9 -> 430, A2 with a circular nose of radius 0.008 b -108 -> -72), and no
   nose found after stage 2 was lost later; the real A2 file so saves 296 of its 2,623 residual
   evaluations with the same fit after it, bit for bit.
4. A round nose: when a surface misses the tolerance and its points on the leading-edge curve
   deviate by more than NOSE_ABOVE times both the data's scatter (bladegen.fit.scatter) and
   the surface's other points (RMS distances), and the fit's leading edge is one a case can hold
   (its delta in the case key's range: else it has not found the nose at all, refine.nose_found), step 3
   again with the leading-edge thickness term nu w^(3/2) free on both sides
   (bladegen.leading_edge; from the same start, the fitted splines and e2 scan of its first stages shared:
   bladegen.fit.strategy.Splines), kept when it lowers the Bayesian information criterion of the two
   surfaces (nu one more parameter each; bladegen.fit.refine.bic) and its nu lies in the case key's
   range (bladegen.parse.THREE_HALVES_RANGE: A2 with a circular nose of radius 0.008 b fitted
   nu = -1.5e7, a case that does not load); the fresh fits of step 5
   then free nu too. (A warm start from the paper's fit ends in a worse minimum: B2 with a
   circular nose of radius 0.008 b, 1.01e-4 b at most against 9.6e-5 b from the fresh start.)
5. With `nodes` left out, more nodes per surface until the largest deviation is within the
   tolerance or a node stops helping (bladegen.fit.refine), a fresh refit tried only while the
   fit's RMS deviation is well above the data's scatter (bladegen.fit.scatter) and the tolerance.
5a. A shoulder (a nose joined to the surfaces with a jump of curvature, bladegen.leading_edge):
   when a surface still misses the tolerance with its nose standing out as in step 4, the fit
   of step 5 solved again with the shoulder mu w^(5/2) / (w0 + w)^2 free on both sides and nu the
   circular nose's (bladegen.fit.model.LeadingEdgeParameters.circular_nu), from each of
   SHOULDER_STARTS; the lowest misfit kept if it lowers the BIC (mu and w0 two more parameters per
   surface, less nu's if that was fitted), its keys lie in the case's ranges and it brings both
   surfaces within the tolerance. (Without that last condition the real A2 file, the paper's nose
   rounded to 0.01 mm, took a shoulder of width 1e-6 b on both sides that lowered the BIC by fitting
   the rounding's scatter at the front, still 1.96e-4 b off, and its trailing-edge rounding was then
   refused: measured after the merge of branch nose-jump.)
   Where the points show a nose circle (bladegen.fit.nose: the longest run round the front that is
   a circle within their scatter), the nose is then held to it: from the free shoulder fit, solved
   again with the construction line through the circle's centre and delta giving its radius
   (bladegen.fit.model.LeadingEdgeParameters.with_held_nose; beta_c and delta no longer free), each
   side's shoulder started from the free fit's or from HELD_SHOULDER_MU at half the x of the side's
   first point off the circle; the lowest misfit of these kept on the same conditions, the free fit
   only where none meets them; none where the free shoulder fit does not lower the misfit (the real
   A2 file at 8 / 4 nodes, 2.95e-4 / 1.9e-4 b at most: the free fits 4.4e-4 / 1.3e-3 b, the four held
   ones 5.6e-3 / 1.35e-3 b and more, 1.3 s CPU at load 13; on A1 and A2 with a circular nose of radius
   0.008 b the free fit lowered the misfit 5 and 6 times). Why: a side with no point on the circle but the leading edge itself
   (A1's suction side leaves the circle 0.0003 b behind the front) does not fix the nose, and the free
   fit turned the construction line 3-4 deg off the circle's centre and made up for it with a shoulder
   of w0 at its lower bound 1e-6 b: the nose curvature 28 % below the circle's on A1 and a suction
   curvature spike to -1017 1/b within 1e-4 b of the front; held, the suction curvature falls
   monotonically from the circle's (measured: validation/fit_nose_curvature.py, docs/fitting.md, "Fitting an
   existing blade"). A side with points on the circle gets the circle's run up to where they leave it
   (bladegen.fit.nose.NoseCircle.run_widths, held): A1's and A2's pressure sides, whose curvature
   otherwise overshot the circle's by 22-24 % before the join.
6. The fair fit: distances plus lambda int (dC/ds)^2 ds per surface, lambda as large as the
   points' scatter allows (bladegen.fit.fair).
7. A rounded trailing edge kept (kept_rounding, joined_fit): the fair fit solved again from
   itself with both splines ending G2 on the fitted circle as the written case builds them
   (bladegen.fit.model.ArcEnd: the join for the end angle, the curvature ramp where needed, the
   throat node at o from the blade above's arc; a surface that cannot end on it as it is started with its
   end angle turned, arc_start), so the deviations reported are the written blade's;
   where that solve leaves a surface too far off or less fair, solved again surface by surface, the
   leading edge held; a solve that one Gauss-Newton step predicts too far off is not run, and a
   rounding whose points are no circle within their scatter is left out at once.
The result (bladegen.fit.result.FitResult) holds the parameters, the quality per surface and
the parametric case text. Deterministic: no random starts, fixed grids and orders.
Independent solves run at once on worker processes (bladegen.fit.concurrent, `workers`): a node's
trials (bladegen.fit.refine), and, where step 5 may take its warm route (the data's scatter), the
fresh fit with one more suction node that route tries first, computed beside the first fit of step 3
and dropped when the route is not taken. The decisions are the serial ones, on the same results
bit for bit (the workers are forks of this process).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from threadpoolctl import threadpool_limits

from bladegen.analysis import surface_report
from bladegen.errors import CaseError
from bladegen.blade import spline_to_arc
from bladegen.quartic import SplineError
from bladegen.spec import throat_node
from bladegen.trailing_edge import TrailingEdgeEllipse, arcs

from .concurrent import Ahead, worker_count
from .fair import fair_fit
from .fairness import paper_sign_changes, unfairness
from .inputs import BladePoints
from .interpolation import PointCurve
from .model import SURFACES, WIDTH_LIMITS, ArcEnd, ThroatCircle
from .nose import NoseCircle, nose_circle
from .refine import (MAX_NODES, Attempt, Refinement, at_floor, bic, deviations, leading_edge_found, nose_found,
                     refine, warm_route, warm_scatter)
from .result import FitResult, FittedSurface, SurfaceQuality
from .scatter import scatter
from .start import start_parameters
from .solve import Solution, gauss_newton_costs, solve
from .strategy import fit_leading_edges, fit_splines
from .trailing_edge import RoundingFit, fit_rounding
from .throat import measure_throat
from .tolerance import DEFAULT_TOLERANCE, TOLERANCE_RANGE

START_NODES = 4
MIN_NODES = 3  # P1, the throat node and the trailing edge
POINTS_PER_PARAMETER = 2  # a surface needs this many points per spline parameter
NOSE_ABOVE = 2.0
"""A round nose is tried where the leading-edge points' RMS distance exceeds this many times the
rest's and the scatter's. Measured on the 4-node fits: B2 with a circular or a 2:1 elliptic nose
3.8-5.7; the real A1 file (the paper's nose, rounded to 0.01 mm) 1.4 on the pressure side, where
a round nose chosen at 4 nodes led the refinement to a worse fit (5 suction nodes, RMS 9.1e-5
against 8 nodes, 6.2e-5)."""


SHOULDER_STARTS = ((0.0002, 0.004), (0.001, 0.003))
"""Starting widths w0 [b] (suction, pressure) of the shoulder's fits (mu = 0). Measured on A1 with a
circular nose of radius 0.008 b (tests/bladegen/fit/test_fit_round_nose.py), from its 6 / 4-node
fit: both end in the same minimum (misfit 2.887e-7 b^2, the suction w0 at its lower bound); of
other starts (0.0005, 0.0005), (0.002, 0.002), (0.0005, 0.008) b some stay at the start, P1 of the
pressure side then on its construction parabola (the edge of the blades that build)."""
HELD_SHOULDER_MU = 0.05
"""[b^(1/2)] the starting mu of a held-nose shoulder that begins where the points leave the circle
(a surface flatter than the nose lies outside the circle: mu > 0). Measured on A1 with a circular
nose of radius 0.008 b, the suction side: from mu = 0.05 the solve ends at mu = 0.16, w0 = 0.0036 b,
9.1e-5 b at most, the curvature falling monotonically from the circle's; from 0.02 at w0 = 0.1 b, 2.2e-4 b off."""


def _node_counts(nodes, points: dict[str, np.ndarray]) -> tuple[int, int]:
    counts = (nodes, nodes) if not isinstance(nodes, (tuple, list)) else tuple(nodes)
    if len(counts) != 2 or not all(isinstance(n, (int, np.integer)) and not isinstance(n, bool)
                                   and MIN_NODES <= n <= MAX_NODES for n in counts):
        raise CaseError(f"fit --nodes = {nodes}: expected a whole number of nodes per surface in "
                        f"{MIN_NODES}..{MAX_NODES} (P1 .. trailing edge), or one per surface (suction, pressure)")
    for name, n in zip(SURFACES, counts):
        need = POINTS_PER_PARAMETER * (2 * n + 3)
        if points[name].shape[0] < need:
            raise CaseError(f"fit input {name} points: {points[name].shape[0]} points to fit; {n} nodes need at "
                            f"least {need} ({POINTS_PER_PARAMETER} per spline parameter)")
    return int(counts[0]), int(counts[1])


def _quality(solution, name: str, points: BladePoints, tolerance: float, attempts, reason: str,
             fairing, plain) -> SurfaceQuality:
    feet = solution.feet[name]
    largest, rms = deviations(solution, name)
    worst = int(np.argmax(np.abs(feet.distance)))
    fitted = points.fitted(name)
    s = float(solution.surfaces[name].arc_length(np.array([feet.tau[worst]]))[0])
    met = largest <= tolerance
    if not met and reason == "tolerance met":
        reason = "met before the other surface's refinement moved the shared leading edge"
    return SurfaceQuality(points=fitted.shape[0], excluded=getattr(points, name).shape[0] - fitted.shape[0],
                          max_deviation=largest, rms_deviation=rms,
                          max_at=(float(fitted[worst, 0]), float(fitted[worst, 1]), s), tolerance_met=met,
                          reason="tolerance met" if met else reason, attempts=tuple(attempts), fairing=fairing,
                          slope_sign_changes={
                              "points": PointCurve(fitted).slope_sign_changes(float(solution.surfaces[name].nodes[0, 0])),
                              "plain_fit": paper_sign_changes(plain.surfaces[name]),
                              "fit": paper_sign_changes(solution.surfaces[name])})


def _nose_misfit(solution: Solution, name: str, floor: float) -> bool:
    """Whether the points of surface `name` whose feet lie on the leading-edge curve deviate by
    more than NOSE_ABOVE times both the data's scatter `floor` and the surface's other points
    (RMS distances): a nose the leading edge does not follow, not a fit that is poor everywhere
    (too few nodes) or points at their scatter."""
    feet = solution.feet[name]
    on_nose = feet.tau < 1.0
    if not np.any(on_nose) or np.all(on_nose):
        return False
    nose, body = (float(np.sqrt(np.mean(feet.distance[part] ** 2))) for part in (on_nose, ~on_nose))
    return nose > NOSE_ABOVE * max(floor, body)


def _round_nose_helps(plain: Solution, rounded: Solution, data: dict[str, np.ndarray]) -> bool:
    """The round-nose fit lowers sum over the surfaces of BIC (bladegen.fit.refine.bic) with
    nu counted as one more parameter per surface (ln N each)."""
    return sum(bic(plain, name) - bic(rounded, name) - np.log(data[name].shape[0]) for name in SURFACES) > 0.0


def _shouldered(data: dict[str, np.ndarray], throat: ThroatCircle, solution: Solution, tolerance: float,
                floors: dict) -> Solution | None:
    """Step 5a (module text): the shoulder fit that replaces `solution`, or None."""
    if not any(deviations(solution, name)[0] > tolerance and _nose_misfit(solution, name, floors[name])
               for name in SURFACES):
        return None
    trials = _solved(data, throat, [solution.parameters.with_leading_edge(solution.parameters.leading_edge.with_shoulder(widths))
                                    for widths in SHOULDER_STARTS])
    if not trials:
        return None
    best = min(trials, key=_misfit)
    if _misfit(best) >= _misfit(solution):  # a shoulder that does not lower the misfit is no nose shape
        return None
    circle = nose_circle(data["suction"], data["pressure"], max(floors.values()))
    if circle is not None:  # the nose held to the points' circle, where a shoulder then meets the tolerance
        held = [trial for trial in _solved(data, throat, _held_starts(best.parameters, circle, data))
                if _shoulder_keeps(solution, trial, data, tolerance)]
        if held:
            return min(held, key=_misfit)
    return best if _shoulder_keeps(solution, best, data, tolerance) else None


def _misfit(solution: Solution) -> float:
    return sum(solution.cost(name) for name in SURFACES)


def _solved(data: dict[str, np.ndarray], throat: ThroatCircle, starts: list) -> list[Solution]:
    """The solves from `starts` that build a blade whose leading-edge keys lie in the case's ranges
    (a held nose's beta_c and delta left out of each: bladegen.fit.model.LeadingEdgeParameters.held_slots)."""
    trials = []
    for start in starts:
        try:
            trial = solve(data, throat, start)
        except ValueError:
            continue
        if trial.parameters.leading_edge.in_case_range():
            trials.append(trial)
    return trials


def _held_starts(shouldered, circle: NoseCircle, data: dict[str, np.ndarray]) -> list:
    """The starts of the held-nose shoulder fits (module text, step 5a) from the free shoulder fit's
    parameters `shouldered`: per side its own shoulder or HELD_SHOULDER_MU from the width where the
    points leave the circle (half the x of the side's first point off it, at least WIDTH_LIMITS' lower
    bound; measured: half its construction-line parameter instead, 2.2e-4 b rather than 3.2e-4 on A1's
    suction side, kept A1's minimum but lost A2's, whose held fits then all missed the tolerance)."""
    le = shouldered.leading_edge
    own = [(le.shoulder[k], le.shoulder[2 + k]) for k in (0, 1)]
    leaving = [(HELD_SHOULDER_MU, math.log(max(0.5 * float(data[name][min(count + 1, data[name].shape[0] - 1), 0]),
                                               WIDTH_LIMITS[0])))
               for name, count in zip(SURFACES, circle.on_circle)]
    keep_x = tuple(float(shouldered.spline(name).nodes[0, 0]) for name in SURFACES)
    starts = []
    for suction, pressure in ((own[0], own[1]), (leaving[0], leaving[1]), (leaving[0], own[1]), (own[0], leaving[1])):
        shoulder = (suction[0], pressure[0], suction[1], pressure[1])
        starts.append(shouldered.with_leading_edge(le.with_held_nose(circle.circle.radius, circle.direction, shoulder,
                                                                     keep_x, circle.run_widths)))
    return starts


def _shoulder_keeps(solution: Solution, shouldered: Solution, data: dict[str, np.ndarray], tolerance: float) -> bool:
    """The shoulder fit does what it is for: it lowers the BIC (its extra free parameters counted per
    surface) and brings both surfaces within the tolerance."""
    extra = (shouldered.parameters.leading_edge.free_size - solution.parameters.leading_edge.free_size) / 2
    gain = sum(bic(solution, name) - bic(shouldered, name) - extra * np.log(data[name].shape[0]) for name in SURFACES)
    return gain > 0.0 and all(deviations(shouldered, name)[0] <= tolerance for name in SURFACES)


def fit_blade(points: BladePoints, tolerance: float = DEFAULT_TOLERANCE, nodes=None, workers: int | None = None
              ) -> FitResult:
    """Fit the blade `points` (see the module text).

    tolerance: largest normal distance [b] in TOLERANCE_RANGE; nodes: nodes per surface
    (P1 .. trailing edge, MIN_NODES..MAX_NODES; an int or a (suction, pressure) pair), None to
    add nodes until the tolerance is met or they stop helping; workers: processes for independent
    solves (1: all in this process), None for bladegen.fit.concurrent.worker_count. The same fit for
    any `workers`. Raises CaseError for bad inputs.
    """
    if workers is None:
        try:
            workers = worker_count()
        except ValueError as exc:  # a bad BLADEGEN_FIT_WORKERS
            raise CaseError(str(exc)) from None
    if not (isinstance(workers, int) and workers >= 1):
        raise CaseError(f"fit workers = {workers!r}: expected a positive integer number of processes (1: serial)")
    ahead = {}  # {counts: Ahead}: fresh fits (nu as at the start, no lost test) started beside the first fit
    try:
        if workers == 1:
            return _fit(points, tolerance, nodes, workers, ahead)
        with threadpool_limits(1):  # one BLAS thread per process (see bladegen.fit.concurrent.worker_count)
            return _fit(points, tolerance, nodes, workers, ahead)
    finally:
        _drop(ahead)


def _drop(ahead: dict) -> None:
    """Kill the computations started ahead in `ahead` ({counts: bladegen.fit.concurrent.Ahead}) and empty it."""
    for started in ahead.values():
        started.drop()
    ahead.clear()


def _fit(points: BladePoints, tolerance, nodes, workers: int, ahead: dict) -> FitResult:
    """fit_blade's fit; `ahead` holds the fresh fits started ahead on worker processes (dropped by the caller)."""
    if not (isinstance(tolerance, (int, float)) and TOLERANCE_RANGE[0] <= tolerance <= TOLERANCE_RANGE[1]):
        raise CaseError(f"fit --tolerance = {tolerance}: expected a number of axial chords in "
                        f"[{TOLERANCE_RANGE[0]:g}, {TOLERANCE_RANGE[1]:g}]")
    data = {name: points.fitted(name) for name in SURFACES}
    counts = _node_counts(START_NODES if nodes is None else nodes, data)
    centre = data["pressure"][-1] + np.array([0.0, points.pitch])
    measured = measure_throat(data["suction"], centre)
    throat = ThroatCircle(centre, measured.radius if points.throat is None else float(points.throat))

    round_nose = False
    staged = {}  # {counts: Splines}: the paper's fit and the round-nose fit from one start share stage 1

    def fresh(counts: tuple[int, int], rounded: bool | None = None, lost=None, refit: bool = True):
        """The staged fit from the starting parameters with `counts` (suction, pressure) nodes,
        with nu free (`rounded`; default: as chosen); `lost`, `refit` (the refinement's fresh refits and
        the one started ahead for it; not the first fits): bladegen.fit.strategy.fit_leading_edges'."""
        if counts not in staged:
            start = start_parameters(data["suction"], data["pressure"], counts, measured.index, points.inlet_angle)
            staged[counts] = fit_splines(data, throat, start)
        splines = staged[counts]
        return fit_leading_edges(data, throat, splines.round_nose() if (round_nose if rounded is None else rounded)
                                 else splines, lost=lost, refit=refit)

    floors = {name: scatter(data[name]) for name in SURFACES}
    if workers > 1 and nodes is None and warm_scatter(floors, float(tolerance)):
        following = (counts[0] + 1, counts[1])  # the warm route's first trial, the suction surface's (refine)
        ahead[following] = Ahead(lambda: fresh(following, rounded=False))

    def lost(fit) -> bool:
        """The first fit has lost the nose after its stage 2; where not, the fresh fit started ahead is
        dropped: the warm route is not taken (a nose found after stage 2 was not lost later, step 3;
        were it lost, refine would compute that fit itself, the same fit)."""
        if leading_edge_found(fit):
            _drop(ahead)
            return False
        return True

    try:  # a first fit bound for the warm route is not solved on once it has lost the nose (step 3)
        solution = fresh(counts, lost=lost if nodes is None and warm_scatter(floors, float(tolerance)) else None,
                         refit=False)
    except ValueError as exc:
        raise CaseError(f"fit: no quartic-spline blade could be started from these points ({exc})") from None
    if nose_found(solution) and any(deviations(solution, name)[0] > tolerance
                                     and _nose_misfit(solution, name, floors[name]) for name in SURFACES):
        try:
            rounded = fresh(counts, rounded=True, refit=False)
        except ValueError:  # no round-nose blade starts from these points: the paper's stays
            rounded = None
        if rounded is not None and rounded.parameters.leading_edge.in_case_range() and _round_nose_helps(
                solution, rounded, data):
            solution, round_nose = rounded, True
    if ahead and not (not round_nose and warm_route(solution, floors, float(tolerance)) and counts[0] < MAX_NODES
                      and deviations(solution, "suction")[0] > tolerance
                      and not at_floor(solution, "suction", floors["suction"])):
        _drop(ahead)  # refine does not begin with that fresh fit
    if nodes is None:
        refinement = refine(data, throat, solution, float(tolerance), fresh, floors, workers, ahead)
    else:
        refinement = Refinement(solution, {name: (Attempt(counts[i], *deviations(solution, name), True),)
                                           for i, name in enumerate(SURFACES)},
                                {name: f"{counts[i]} nodes as asked (--nodes); another count may meet it (more nodes are not "
                                       f"always closer: a fit of many nodes can end in a local optimum); leave "
                                       f"--nodes out and the fit chooses the count"
                                 for i, name in enumerate(SURFACES)})
    shouldered = _shouldered(data, throat, refinement.solution, float(tolerance), floors)
    if shouldered is not None:
        refinement = Refinement(shouldered, refinement.attempts, refinement.reasons)
    solution, fairing = fair_fit(data, throat, refinement.solution, float(tolerance))
    rounding, rounding_throat = kept_rounding(points, data)
    rounding_note = None
    if rounding is not None:
        solution, rounding_note = joined_fit(data, throat, solution, fairing, rounding, rounding_throat, points.pitch,
                                             max(floors.values()))
        if rounding_note is not None:
            rounding, rounding_throat = None, None
        else:
            fairing = {name: joined_fairing(fairing[name], solution, name, data[name].shape[0]) for name in SURFACES}
    params = solution.parameters
    surfaces = {}
    for name in SURFACES:
        spline = params.spline(name)
        surfaces[name] = FittedSurface(
            name=name, nodes=spline.nodes.copy(), start_angle=spline.start_angle,
            start_curvature=spline.start_curvature, end_angle=spline.end_angle,
            throat_node=throat_node(spline.throat_index),
            construction_point=params.leading_edge.construction_point(SURFACES.index(name)),
            three_halves_thickness=(None if params.leading_edge.three_halves is None and params.leading_edge.shoulder is None
                                    else params.leading_edge.nu(SURFACES.index(name))),
            shoulder=(None if params.leading_edge.shoulder is None
                      else (params.leading_edge.mu(SURFACES.index(name)), params.leading_edge.w0(SURFACES.index(name)))),
            circle_width=params.leading_edge.circle_width(SURFACES.index(name)),
            quality=_quality(solution, name, points, float(tolerance), refinement.attempts[name],
                             refinement.reasons[name], fairing[name], refinement.solution))
    trailing_edge = points.pressure[-1]
    return FitResult(
        suction=surfaces["suction"], pressure=surfaces["pressure"],
        construction_angle=params.leading_edge.construction_angle, root_thickness=params.leading_edge.root_thickness,
        inlet_angle=float(points.inlet_angle), exit_angle=float(points.exit_angle), pitch=float(points.pitch),
        throat=throat.radius, throat_centre=(float(centre[0]), float(centre[1])),
        stagger=math.degrees(math.atan2(trailing_edge[1], trailing_edge[0])), tolerance=float(tolerance),
        surfaces=dict(solution.surfaces), points=data, feet=dict(solution.feet),
        excluded={name: getattr(points, name)[data[name].shape[0]:] for name in SURFACES},
        rounding=rounding, rounding_throat=rounding_throat, rounding_note=rounding_note,
        held_nose=params.leading_edge.held_nose)


def kept_rounding(points: BladePoints, data: dict) -> tuple[RoundingFit | None, float | None]:
    """The circle of a rounded trailing edge (bladegen.fit.trailing_edge.fit_rounding) and the data's
    throat from the blade above's circle, |c + (0, S) - suction| - r; (None, None) without a rounding."""
    if points.trailing_edge_start is None or np.linalg.norm(points.suction[-1] - points.pressure[-1]) > 1e-12:
        return None, None
    regions = [getattr(points, name)[data[name].shape[0]:] for name in SURFACES]  # after the last fitted point
    rounding = fit_rounding(*regions)
    measured = measure_throat(data["suction"], rounding.centre + np.array([0.0, points.pitch]))
    return rounding, measured.radius - rounding.radius


JOINED_RETRIES = 2
"""Times the joined fit is solved again with the fairing weight of a surface over its RMS bound quartered
(as bladegen.fit.fair retries); measured on the real B2 file: 6.964e-5 b against the bound 6.954e-5 b
with the fair fit's weight."""


JOINED_RMS_RATIO = 1.25
"""The joined fit replaces the wedge-ended fair fit only with each surface's RMS distance within this
many times the latter's. Measured: the real B2 file 1.09 (suction) and 1.00, the real A2 file 1.11 and
1.09 (1.20 and 1.11 while round-off failed some throat placements, bladegen.throat.ROUND_OFF; refused for
its fairness, _unfairer: 8 suction sign changes against 5), the real
A1 file 1.042 and 1.008 (surfaces solved one by one: joined_fit); B2 with a circular nose of radius 0.008 b
and 1e-5 mm decimals 140 (4 suction nodes: the last segment, from the throat node at x = 0.67 to the join,
cannot bend to the arc)."""


JOINED_PREDICTED_RATIO = 3.0
"""A joined solve (joint, or surface by surface) is not run where one Gauss-Newton step from its start
(bladegen.fit.solve.gauss_newton_costs, the linear model of that solve) predicts a surface's RMS distance
above this many times the wedge-ended fair fit's: the solves ended near or above their prediction.
Measured (predicted / solved): the real B2 file joint 1.59 / 1.09 (suction) and 1.03 / 1.00, the real A1
file joint 1.008 / 2.36 and 1.002 / 6.6 (its steps fail: _solved_per_surface), per surface 1.012 / 1.042 and
1.047 / 1.008; B2 with a circular nose of radius 0.008 b (1e-5 mm) joint 6.7 / 12.3 (suction), per surface
19.2 (the fit 24.7 s CPU with both solves run, 6.8 s without, side by side at load 13)."""


def joined_fit(data: dict, throat: ThroatCircle, fair: Solution, fairing: dict, rounding: RoundingFit,
               rounding_throat: float, pitch: float, scatter: float) -> tuple[Solution, str | None]:
    """(the fit with both splines ending on the fitted circle, None), or (``fair``, why not).

    The rounding is refused at once where its points are no circle within the points' ``scatter`` [b]
    (RoundingFit.not_a_circle) or a surface cannot end G2 on it (rounding_refusal). Else the fair fit's
    parameters and weights (bladegen.fit.fair) are solved again with every evaluation building the
    surfaces as the written case does (bladegen.fit.model.ArcEnd): jointly, and where that is not kept
    surface by surface (_solved_per_surface); _joined_attempt says when one is kept. The rounding is
    refused when neither is."""
    params = fair.parameters
    note = rounding.not_a_circle(scatter) or rounding_refusal(rounding, {name: params.spline(name) for name in SURFACES})
    if note is not None:
        return fair, note
    angles = params.suction.end_angle, params.pressure.end_angle
    ellipse = TrailingEdgeEllipse.build(rounding.tip(*angles), rounding.thickness, 1.0, *angles, "fit")
    why = []  # why the joint and the per-surface solve are not kept
    for per_surface in (False, True):
        ends = {name: ArcEnd(ellipse, name, float(rounding_throat), float(pitch)) for name in SURFACES}
        try:
            start = arc_start(params, ends)
            joined, why_not = _joined_attempt(data, throat, fair, fairing, ends, per_surface, start)
        except ValueError as error:
            return fair, (f"the fit's surfaces cannot be started ending G2 on the fitted circle ({error}); the "
                          f"rounding is left out and the surfaces end where it begins")
        if joined is not None:
            try:
                laid = _laid_as_written(data, throat, joined, rounding, rounding_throat, pitch)
            except ValueError as error:  # the written case would not build
                why_not = f"the fit ending on the fitted circle cannot be laid as the case builds it ({error})"
            else:
                why_not = _unfairer(laid, fair)
                if why_not is None:
                    return laid, None
        why.append(why_not)
    return fair, (f"solved jointly: {why[0]}; surface by surface: {why[1]}; the rounding is left out and the "
                  f"surfaces end where it begins")


def _joined_attempt(data: dict, throat: ThroatCircle, fair: Solution, fairing: dict, ends: dict,
                    per_surface: bool, params) -> tuple[Solution | None, str | None]:
    """(the joined solve, None) or (None, why not): ``fair``'s parameters solved with the surfaces ending on
    the arcs ``ends`` (bladegen.fit.model.ArcEnd: the joins moving with the end angles, the throat node at o
    from the blade above's arc), jointly or ``per_surface``; a surface whose RMS distance then exceeds the
    fairing's bound solved again with its weight quartered, up to JOINED_RETRIES times. Not run where one
    Gauss-Newton step from the start predicts a surface's RMS distance above JOINED_PREDICTED_RATIO times
    the fair fit's; not kept where a surface's RMS distance ends above JOINED_RMS_RATIO times it (joined_fit
    then checks its fairness, _unfairer). ``params``: the start (arc_start of ``fair``'s); ValueError where it
    builds no blade."""
    weights = {name: fairing[name].weight for name in SURFACES}
    cold = {name: dataclasses.replace(end, last={}) for name, end in ends.items()}  # the solve's warm starts untouched
    predicted = _predicted_rms(data, throat, params, {n: math.sqrt(w) for n, w in weights.items()}, cold, per_surface)
    hopeless = [name for name in SURFACES if predicted[name] > JOINED_PREDICTED_RATIO * fairing[name].rms_after]
    if hopeless:
        name = hopeless[0]
        return None, (f"ending the {name} spline on the fitted circle, one Gauss-Newton step predicts its RMS "
                      f"distance {predicted[name]:.2g} b against {fairing[name].rms_after:.2g} b wedge-ended (more "
                      f"than {JOINED_PREDICTED_RATIO:g} times: too few nodes to bend the last segment to the arc)")
    for _ in range(JOINED_RETRIES + 1):
        fairness = {n: math.sqrt(w) for n, w in weights.items()}
        joined = (_solved_per_surface(data, throat, params, fairness, ends) if per_surface
                  else solve(data, throat, params, fairness=fairness, ends=ends, max_evaluations=JOINED_EVALUATIONS))
        rms = {name: math.sqrt(joined.cost(name) / data[name].shape[0]) for name in SURFACES}
        worse = [name for name in SURFACES if rms[name] > JOINED_RMS_RATIO * fairing[name].rms_after]
        if worse:  # refused: a lower weight does not bring the RMS back within the ratio
            name = worse[0]
            return None, (f"ending the {name} spline on the fitted circle takes its RMS distance to {rms[name]:.2g} b "
                          f"against {fairing[name].rms_after:.2g} b wedge-ended (more than {JOINED_RMS_RATIO:g} "
                          f"times: too few nodes to bend the last segment to the arc)")
        broken = [name for name in SURFACES if weights[name] > 0.0
                  and joined.cost(name) > data[name].shape[0] * fairing[name].rms_bound ** 2]
        if not broken:
            break
        for name in broken:
            weights[name] *= 0.25
    return joined, None


JOINED_EVALUATIONS = 100
"""Residual evaluations of the joint joined solve (bladegen.fit.solve.MAX_EVALUATIONS, 400, for the others): a
descent from the fair fit on the penalised misfit, so any of its points that passes joined_fit's checks (the RMS
bound and ratio, the fairness) is a joined fit; the same cut as the fair fit's (bladegen.fit.fair.FAIR_EVALUATIONS).
Measured (bench_fit --real, idle, 2026-12-21 19:05-19:08 UTC): real A2 2,791 -> 2,623 residual evaluations, CPU
18.6-20.2 -> 15.7 s (fit_blade alone, alternating with the uncut code: 23.2 / 23.3 -> 18.3 / 19.7 s); suction max deviation 1.60e-4 -> 1.46e-4 b, RMS 6.20e-5 -> 6.28e-5 (bound 6.66e-5); pressure
1.38e-4 -> 1.69e-4 b, RMS 5.86e-5 -> 6.00e-5 (bound 6.54e-5); the sign changes (4 / 0) and the rounding kept. Real
B2's joint solve ends within the cut (the same 752 evaluations and fit); real A1's is refused before it."""


END_TURNS = (-0.5, 0.5, -1.0, 1.0, -2.0, 2.0, -4.0, 4.0)
"""[deg] Turns of a surface's end angle tried, in this order, where its wedge-ended fair fit cannot end on the
fitted circle (arc_start). A throat node placed on the arc needs the matched end scale (bladegen.throat
.place_throat_node_on_arc), which exists only where the spline's end, with the scale zero, already bends the
arc's way: measured on the real A2 file fitted without the refinement's follow solves (8 / 4 nodes), the
suction spline's (t_n x s_n) / C_n was -1.5e-4 b^2 (no scale) at its end angle, and turned by -1 deg it builds
(-0.25 .. +4 deg do not); the joined solve then frees the end angle again."""


def arc_start(params, ends: dict):
    """``params`` with each surface's end angle turned by the first of END_TURNS that lets it end on its arc
    (``ends``: ArcEnd per surface), where it does not as it is; ValueError where no turn does."""
    for name in SURFACES:
        spline = params.spline(name)
        end = dataclasses.replace(ends[name], last={})
        try:
            end.build(spline)
            continue
        except ValueError as error:
            failure = error
        for turn in END_TURNS:
            turned = dataclasses.replace(spline, end_angle=spline.end_angle + turn)
            try:
                end.build(turned)
            except ValueError:
                continue
            params = params.with_spline(name, turned)
            break
        else:
            raise ValueError(f"{failure}; turning the {name} end angle by up to {max(END_TURNS):g} deg does not help")
    return params


def _predicted_rms(data: dict, throat: ThroatCircle, params, fairness: dict, ends: dict,
                   per_surface: bool) -> dict[str, float]:
    """{surface: RMS distance [b]} that one Gauss-Newton step from ``params`` predicts for the joined solve,
    joint or (``per_surface``) as _solved_per_surface solves it; ValueError where the start builds no blade."""
    if not per_surface:
        costs = gauss_newton_costs(data, throat, params, fairness=fairness, ends=ends)
    else:
        costs = {name: gauss_newton_costs({name: data[name]}, throat, params, free=params.block(name)[2:],
                                          fairness={name: fairness[name]}, ends={name: ends[name]})[name]
                 for name in SURFACES}
    return {name: math.sqrt(costs[name] / data[name].shape[0]) for name in SURFACES}


def _unfairer(joined: Solution, fair: Solution) -> str | None:
    """Why the joined surfaces are less fair than the wedge-ended fair fit's, or None: a surface less fair
    by both measures, the paper's and the fit's own. The paper's: its slope of curvature (bladegen.analysis,
    from P1 to the join) changes sign more often upstream of its last segment than the fair fit's does over
    the whole surface, or more than once more in all. The fit's own: its unfairness U = int (dC/ds)^2 ds
    (bladegen.fit.fairness.unfairness, the measure the fair fit minimises) over the quartic segments but
    the last above the wedge-ended fit's over the same segments (_upstream_unfairness). The last segment climbs to the arc's
    curvature -+1/r (by the matched end scale, or through a curvature ramp whose start B turns a concave
    surface to the convex arc), and a surface whose curvature was easing towards its wedge turns its slope
    of curvature there once: the real B2 file's pressure side at B (x = 0.986), the real A1 file's suction
    side at x = 0.968 in its last segment (0.847..0.999; 5 against 4 changes). Both measures because they
    disagree: the real A2 file's joined suction side changes sign 8 times (7 upstream) against the wedge
    fit's 5, a wave of dC/ds at x = 0.167-0.173, yet its U is the lower, and its Euler surface Mach number
    the smoother (5.6 / 16.7 times the file's, against 3.8 / 13.5 with the rounding left out, and the exit
    angle 0.02 deg from the file's against 0.61 deg)."""
    for name in SURFACES:
        wedge = paper_sign_changes(fair.surfaces[name])
        changes = surface_report(joined.surfaces[name], {}).slope_of_curvature_sign_changes
        last = float(joined.parameters.spline(name).nodes[-2, 0])
        upstream = sum(change.x < last for change in changes)
        smoothness = {fit: _upstream_unfairness(solution, name) for fit, solution in (("joined", joined), ("wedge", fair))}
        if (upstream > wedge or len(changes) > wedge + 1) and smoothness["joined"] > smoothness["wedge"]:
            return (f"ending the {name} spline on the fitted circle makes its slope of curvature change sign "
                    f"{len(changes)} times from P1 to the join, {upstream} of them upstream of its last segment "
                    f"(x < {last:.3f}), against the wedge-ended fit's {wedge}, and its unfairness int (dC/ds)^2 ds "
                    f"{smoothness['joined']:.4g} against {smoothness['wedge']:.4g}")
    return None


def _upstream_unfairness(solution: Solution, name: str) -> float:
    """U = int (dC/ds)^2 ds of ``solution``'s ``name`` surface over its quartic segments but the last
    (bladegen.fit.fairness.unfairness; the last segment of a joined fit climbs to the arc's curvature)."""
    quartics = solution.parameters.spline(name).nodes.shape[0] - 1
    return unfairness(solution.surfaces[name].spline.a[:quartics - 1, :5])


def _solved_per_surface(data: dict, throat: ThroatCircle, params, fairness: dict, ends: dict) -> Solution:
    """The joined solve (bladegen.fit.solve with ``ends``) of each surface alone, suction then pressure,
    over its spline parameters but P1, the leading edge (and with it both P1) held; then both surfaces
    evaluated at the result. With the leading edge held the two surfaces share no parameter (the arc
    the throat node is placed from is laid once, from the fair fit), so this is the joint problem over
    those parameters, with the surfaces' trial steps no longer failing each other: in one solve a step
    that builds no blade on one surface fails both (bladegen.fit.solve.FAILED_RESIDUAL), and the trust
    region shrinks for both. Measured on the real A1 file, from the fair fit (8 / 4 nodes): its pressure
    P1 lies on its construction parabola (leading-edge thickness zero, 2.5e-8 b), so every step that moves
    it or the leading edge the way the linear model asks fails (already at 1e-4 of the Gauss-Newton
    step); the suction's matched end scale An falls from 6.9e-3 b to 2.6e-3 b within 3 % of that step
    (its end angle turned by 3.7 deg: it would need a curvature ramp, which a throat node on the arc
    does not have) and is gone by 5 %. The joint solve so stopped (xtol) at 2.36 / 6.6 times the
    wedge-ended fit's RMS distances; this one ends at 1.042 / 1.008 (75 and 7 evaluations; the one
    Gauss-Newton step from the start predicts 1.008 / 1.002)."""
    for name in SURFACES:
        free = params.block(name)[2:]  # P1 (the first free node, bladegen.fit.model) held
        params = solve({name: data[name]}, throat, params, free=free, fairness={name: fairness[name]},
                       ends={name: ends[name]}).parameters
    return solve(data, throat, params, fairness=fairness, ends=ends, max_evaluations=0)


def _laid_as_written(data: dict, throat: ThroatCircle, joined: Solution, rounding: RoundingFit,
                     rounding_throat: float, pitch: float) -> Solution:
    """``joined`` with its arcs laid from its own end angles' bisector, as the written case lays them: the
    same circle and joins (ArcEnd), only the arcs' parameter differs, and with it the round-off of dC/ds
    on them that the sign-change count would otherwise see (measured on the real B2 file: one change at
    the pressure join, where dC/ds is zero on both sides). The throat node placed from the chords (ArcEnd
    warm=False), as bladegen.blade places it in the written case."""
    params = joined.parameters
    angles = params.suction.end_angle, params.pressure.end_angle
    ellipse = TrailingEdgeEllipse.build(rounding.tip(*angles), rounding.thickness, 1.0, *angles, "fit")
    ends = {name: ArcEnd(ellipse, name, float(rounding_throat), float(pitch), warm=False) for name in SURFACES}
    laid = solve(data, throat, params, ends=ends, max_evaluations=0)
    return dataclasses.replace(joined, parameters=laid.parameters, surfaces=laid.surfaces, feet=laid.feet)


def joined_fairing(fairing, joined: Solution, name: str, count: int):
    """``fairing`` (bladegen.fit.fair.Fairing) with the joined fit's RMS distance and unfairness U after it,
    U over the quartic segments but the last, which climbs to the arc's curvature by design (as the
    solve leaves it out, bladegen.fit.solve.Problem._unfairness)."""
    return dataclasses.replace(fairing, rms_after=float(np.sqrt(joined.cost(name) / count)),
                               unfairness_after=_upstream_unfairness(joined, name))


def rounding_refusal(rounding: RoundingFit, surfaces: dict) -> str | None:
    """Why the fitted circle cannot be the case's [trailing_edge] (a surface that cannot end G2 on it, by
    the matched end scale or a curvature ramp: bladegen.blade.spline_to_arc), or None when both can."""
    angles = surfaces["suction"].end_angle, surfaces["pressure"].end_angle
    try:
        ellipse = TrailingEdgeEllipse.build(rounding.tip(*angles), rounding.thickness, 1.0, *angles, "fit")
    except CaseError as error:
        return str(error)
    for name, arc in arcs(ellipse, *angles).items():
        surface = surfaces[name]
        nodes = surface.nodes.copy()
        nodes[-1] = arc.join
        why = None if nodes[-1, 0] > nodes[-2, 0] else f"the join x = {nodes[-1, 0]:.6g} is not downstream of the last node"
        if why is None:
            try:
                spline_to_arc(surface, nodes, arc)
            except SplineError as error:
                why = str(error)
        if why is not None:
            return (f"the {name} spline cannot end G2 on the fitted circle of curvature {arc.join_curvature:.4g} 1/b "
                    f"({why}); the rounding is left out and the surfaces end where it begins")
    return None
