"""More nodes where the fit needs them, until the tolerance is met or a node stops helping.

A node is inserted in the spline segment holding the data point of largest deviation (the first
segment when that point lies on the leading-edge curve), at the segment's middle parameter on
the current fit, or, only if that does not help, all nodes are laid anew on the current surface
at equal steps (the starting layout of bladegen.fit.start); from each, the new spline is fitted
to the current surface (TARGET_SAMPLES points per part, leading edge held, so the start is the
current blade as closely as the new spline follows it, to within FOLLOW_WITHIN times the
data's scatter), then everything to the points, until a run of the solver gains less than
CANDIDATE_STALL (not solved when that follow ends farther and a Gauss-Newton step on the points
from there predicts a misfit above the current fit's: a start that did not follow the current
blade, `hopeless`); when neither helps and the RMS deviation is still above both FRESH_ABOVE times
the data's scatter (bladegen.fit.scatter) and the tolerance, the points are also fitted afresh with
the new node counts (bladegen.fit.strategy from bladegen.fit.start: another basin of the misfit).
The closest fit is the trial. On the warm route (WARM_SCATTER: a first fit that has lost the nose, on
points whose scatter is near the tolerance) the trials skip the follow, solved to the points straight from
the new layout, and a fit that has lost the nose tries the fresh fit first.
The trial is kept when it lowers the Bayesian information criterion of its surface (and of the
two surfaces together, for a fresh fit moves both; with a round nose, only with nu in the case
key's range, bladegen.fit.model.LeadingEdgeParameters.in_case_range),
    BIC = N ln(RSS / N) + k ln N,
N the surface's points, RSS their sum of squared distances, k its parameter count (a node adds
two): the RSS must fall by more than the factor N^(-2/N) that two more parameters gain by
fitting noise alone. When it does not, the surface keeps its nodes: the floor is the points'
own scatter, a shape the parametrisation cannot follow, or a local optimum the three starts
did not leave (the refinement is greedy, one node at a time).
No node is tried on a surface whose RMS deviation is already at its floor,
    RMS N^(-1/N) <= sigma,
sigma the data's scatter (bladegen.fit.scatter): the BIC asks a node to bring the RMS below
sigma, which it does only by following the points' scatter (measured on the real A1 and B2
files, tests/helpers/real_blade.py: the node such a surface was given was rejected every time;
skipping it halves their fit times with the same fitted case).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from bladegen.parse import ROOT_THICKNESS_RANGE

from .concurrent import InOrder
from .model import SURFACES, BladeParameters, ThroatCircle
from .solve import Solution, gauss_newton_costs, solve
from .start import node_layout

MAX_NODES = 12
"""Most nodes per surface (the trailing-edge point included) the refinement goes to."""
TARGET_SAMPLES = 40
FOLLOW_WITHIN = 0.5
"""A trial's spline follows the current surface (between Levenberg-Marquardt runs of 25
evaluations) until its RMS distance to it is within this many times the data's scatter: a start
the points cannot tell from the current blade; the solve to the points then moves it further.
Following the exact samples to round-off took a third of the real A1 file's fit (one follow
solve 165 evaluations, 1.9 s); 0.25 and 0.5 gave the same fits of the real A1 and B2 files."""
CANDIDATE_STALL = 2e-3
"""A trial's solve to the points (one Levenberg-Marquardt run, as its follow's: bladegen.fit.solve.solve's
restart None) ends where bladegen.fit.solve.CHUNK evaluations lower its misfit by less than this fraction
(bladegen.fit.solve.STALL, 1e-3, in other one-run solves; RESTARTED_STALL, 1e-4, in the restarted ones). The
trials' misfits creep down a valley at 0.2-0.5 % a run to the 400-evaluation limit, and the BIC asks a
node for 5 % (N of 200-400 points); measured on the real A2 file (tests/helpers/real_blade.py), the
suction surface's trials of 7 and 9 nodes then ended after 50 evaluations instead of 400, the 9 nodes
refused as before (misfit 1.543e-6 against 1.545e-6 b^2 of 8 nodes; at 400 evaluations 1.506e-6 against
1.544e-6), the 7 nodes at 1.846e-6 b^2 (1.851e-6 after 400), the same node counts found."""
FRESH_ABOVE = 1.25
"""A fresh fit with one more node is tried only while the RMS deviation exceeds this many times
the data's scatter, and the tolerance: a fit poor everywhere, not one that misses the tolerance at
a few points, where the node inserted at the largest deviation is the remedy. Measured (main
689dd6f, tests/helpers/real_blade.py): every fresh fit that the refinement kept started from an
RMS deviation 5 to 21 times the tolerance 1e-4 b (the real A2 file's suction side, 2.1e-3 b at 4
nodes; A1 and A2 with a circular nose of radius 0.008 b, 5.4e-4 and 1.5e-3 b), every one tried
below it was refused, its trial farther off than the inserted node's (real A2, 9 suction nodes from
8.6e-5 b, 4.8 s CPU at load 10; A1 with the circle, 5 pressure nodes from 5.0e-5 b and 7 suction
nodes from 6.8e-5 b, 2.1 and 4.4 s; A2 with the circle, 6 pressure nodes from 4.1e-5 b, 3.8 s): so the
same fits without those four."""


WARM_SCATTER = 0.25
"""The warm route: where the first fit (bladegen.fit.engine, START_NODES) has lost the nose (its delta
outside the case key's range) and the data's scatter (bladegen.fit.scatter, the larger surface's) is at
least this many times the tolerance, each trial is solved to the points straight from its inserted or
relaid nodes (no follow of the current surface), and while the fit has lost the nose the fresh fit with
one more node is tried first (helper JA's lead). Kept only where it measured at least as good as the
follow route (benchmarks/bench_fit.py --real and the round-nose files, 2026-12-21, residual evaluations
load-free): the real A2 file (scatter 0.58 tolerance; nose lost, delta = 430) 4,779 -> 2,791 evaluations,
8 / 4 nodes either way, largest deviation 3.06e-4 / 1.93e-4 -> 1.60e-4 / 1.38e-4 b, the suction fair fit's
slope-of-curvature sign changes 8 -> 4, the rounding kept (bladegen.fit.engine.arc_start); 40.4 -> 20.5 s CPU,
side by side at load 1-2. Not taken where it measured worse: A2 with a circular nose of radius
0.008 b given to 1e-5 mm (nose lost, scatter ~1e-3 tolerance) 5 / 4 nodes at 3.4e-4 b against the follow
route's 6 / 5 within the tolerance; the real A1 file (nose found) 5 / 4 nodes at 2.58e-4 b against 8 / 4
at 1.58e-4 and its rounding lost; the real B2 file (nose found) the same fit at 857 against 752
evaluations. An empirical rule from these files, not a derived one."""


@dataclass(frozen=True)
class Attempt:
    """One node count tried on a surface."""

    nodes: int
    """Nodes P1..Pn (trailing edge included)."""
    max_deviation: float
    """Largest |distance| of the surface's points [b]."""
    rms_deviation: float
    """RMS distance [b]."""
    kept: bool
    """Whether this node count was kept."""


@dataclass(frozen=True)
class Refinement:
    """The outcome of the node refinement of both surfaces."""

    solution: Solution
    attempts: dict
    """{surface: tuple of Attempt}, in the order tried."""
    reasons: dict
    """{surface: why its node count stopped}."""


def deviations(solution: Solution, name: str) -> tuple[float, float]:
    """(max |e|, RMS e) of surface `name` [b]."""
    e = solution.feet[name].distance
    return float(np.max(np.abs(e))), float(np.sqrt(np.mean(e**2)))


def _attempt(solution: Solution, name: str, kept: bool) -> Attempt:
    return Attempt(solution.parameters.spline(name).nodes.shape[0], *deviations(solution, name), kept)


def insert_node(solution: Solution, name: str):
    """The parameters of `solution` with one more node on surface `name` (see the module text)."""
    spline = solution.parameters.spline(name)
    feet = solution.feet[name]
    worst = int(np.argmax(np.abs(feet.distance)))
    segment = int(np.clip(np.floor(feet.tau[worst]) - 1.0, 0, spline.nodes.shape[0] - 2))
    new = solution.surfaces[name].point(np.array([1.5 + segment]))[0]
    nodes = np.insert(spline.nodes, segment + 1, new, axis=0)
    throat_index = spline.throat_index
    if throat_index is not None and throat_index > segment:
        throat_index += 1
    return solution.parameters.with_spline(name, replace(spline, nodes=nodes, throat_index=throat_index))


def bic(solution: Solution, name: str) -> float:
    """N ln(RSS / N) + k ln N of surface `name` (k: its spline parameters)."""
    e = solution.feet[name].distance
    count = e.size
    k = solution.parameters.spline(name).size
    return float(count * np.log(max(np.sum(e**2), np.finfo(float).tiny) / count) + k * np.log(count))


def relay_nodes(solution: Solution, name: str):
    """The parameters of `solution` with one more node on surface `name`, all of them laid anew on
    the current surface as the starting layout lays them on the points (bladegen.fit.start)."""
    spline = solution.parameters.spline(name)
    current = solution.surfaces[name]
    tau = np.linspace(1.0, current.parts, TARGET_SAMPLES * (current.parts - 1) + 1)
    samples = current.point(tau)
    throat = None if spline.throat_index is None else TARGET_SAMPLES * spline.throat_index
    indices, k = node_layout(samples, spline.nodes.shape[0] + 1, throat, float(spline.nodes[0, 0]))
    nodes = samples[indices]
    nodes[-1] = spline.nodes[-1]
    return solution.parameters.with_spline(name, replace(spline, nodes=nodes, throat_index=k))


def _trial(points: dict[str, np.ndarray], throat: ThroatCircle, solution: Solution, name: str,
           start, floor: float, warm: bool) -> Solution | None:
    """The fit from `start` (one more node on `name`): its spline first fitted to the current
    surface (leading edge held, P1 held along it; ended once its RMS distance to it is within
    FOLLOW_WITHIN times the data's scatter `floor` [b]), then everything to the points; None (not
    solved) when that follow ends farther from the current surface and one Gauss-Newton step on
    the points from there predicts a misfit above the current fit's (`hopeless`). `warm`: solved
    to the points straight from `start` (no follow; see WARM_SCATTER)."""
    if warm:
        return solve(points, throat, start, stall=CANDIDATE_STALL, restart=None)
    current = solution.surfaces[name]
    target = current.point(np.linspace(0.0, current.parts, TARGET_SAMPLES * current.parts + 1))
    enough = target.shape[0] * (FOLLOW_WITHIN * floor) ** 2
    follow = solve({name: target}, throat, start, start.block(name)[1:], enough=enough, restart=None)
    if follow.cost(name) > enough and hopeless(points, throat, follow, solution, name):
        return None
    return solve(points, throat, follow.parameters, stall=CANDIDATE_STALL, restart=None)


def hopeless(points: dict[str, np.ndarray], throat: ThroatCircle, start: Solution, solution: Solution,
             name: str) -> bool:
    """Whether one Gauss-Newton step on the points from `start` (bladegen.fit.solve.gauss_newton_costs)
    leaves surface `name` farther from its points than `solution` (one node fewer) is: a start
    that did not follow the current surface, from which the solve would end in another, worse
    minimum. Measured on the real A1 file (tests/helpers/real_blade.py), the node inserted in
    the first segment at 4 suction nodes: its follow stalled at an RMS distance of 5e-3 b from the
    current surface, the step predicted 1.46e-4 b^2 and the solve ended at 1.43e-4 b^2 against the
    current 5.45e-5 (0.6 s of solve); where a follow ended far and the trial then helped, the step
    predicted 0.51 to 0.95 times the current misfit (the solves ended at 0.03 to 0.85)."""
    try:
        return gauss_newton_costs(points, throat, start.parameters)[name] > solution.cost(name)
    except ValueError:
        return False


def at_floor(solution: Solution, name: str, floor: float) -> bool:
    """Whether the RMS deviation of surface `name` times N^(-1/N) (the most the BIC lets two
    more parameters fit by chance) is at or below the data's scatter `floor` [b]."""
    count = solution.feet[name].distance.size
    return deviations(solution, name)[1] * count ** (-1.0 / count) <= floor


def _helps(trial: Solution, solution: Solution, name: str) -> bool:
    """The trial lowers the BIC of surface `name` and of the two surfaces together, and its round
    nose, if any, can be written (nu in the case key's range)."""
    return trial.parameters.leading_edge.in_case_range() and bic(trial, name) < bic(solution, name) and sum(
        bic(trial, n) for n in SURFACES) < sum(bic(solution, n) for n in SURFACES)


def fresh_worth_trying(solution: Solution, name: str, floor: float, tolerance: float) -> bool:
    """Whether the RMS deviation of surface `name` exceeds both FRESH_ABOVE times the data's scatter
    `floor` and the `tolerance` [b]: a fit poor everywhere, which a fresh fit may leave (FRESH_ABOVE)."""
    return deviations(solution, name)[1] > max(FRESH_ABOVE * floor, tolerance)


def nose_found(solution: Solution) -> bool:
    """Whether the fit `solution`'s leading edge has found the nose (leading_edge_found)."""
    return leading_edge_found(solution.parameters)


def leading_edge_found(parameters: BladeParameters) -> bool:
    """Whether the fit's leading edge is one a case can hold, its root thickness delta in the case key's
    range (bladegen.parse.ROOT_THICKNESS_RANGE): else it has not found the nose at all, a basin of the
    leading-edge stages that more nodes leave (this module's fresh fits), not a nose shape that
    the round-nose term could be for. Measured on the 4-node fits: the real A2 file delta = 430 b^(1/2),
    beta_c = 680 deg, its nose points 5.2e-3 / 1.8e-2 b RMS from the leading edge (its round-nose fit,
    6.9 s CPU at load 10, ended with nu out of its range and was refused); A2 with a circular nose of
    radius 0.008 b delta = -72 (refused the same way); B2 with that circle or a 2:1 ellipse 0.120 and
    0.125, A1 with the circle 0.147 (their noses 3e-5 to 1.2e-4 b RMS off, the round nose tried as before)."""
    return parameters.leading_edge.root_thickness in ROOT_THICKNESS_RANGE


def warm_scatter(floors: dict[str, float], tolerance: float) -> bool:
    """Whether the data's scatter `floors` (per surface [b]) is large enough for the warm route (WARM_SCATTER)."""
    return max(floors.values()) >= WARM_SCATTER * tolerance


def warm_route(solution: Solution, floors: dict[str, float], tolerance: float) -> bool:
    """Whether the refinement takes the warm route (WARM_SCATTER) from the first fit `solution`."""
    return not nose_found(solution) and warm_scatter(floors, tolerance)


@dataclass(frozen=True)
class _Trials:
    """The independent solves of one more node on a surface, in the order the serial loop takes them."""

    tasks: list
    """Callables (or bladegen.fit.concurrent.Ahead): the fresh fit if `fresh_first`, the inserted node,
    the relaid nodes, the fresh fit if `fresh_last`."""
    counts: tuple
    """(suction, pressure) nodes of the trials."""
    fresh_first: bool
    fresh_last: bool


def _trials(points: dict[str, np.ndarray], throat: ThroatCircle, solution: Solution, name: str,
            fresh: Callable[[tuple[int, int]], Solution], floor: float, tolerance: float, warm: bool,
            ahead: dict) -> _Trials:
    """The trials of `_more_nodes` from `solution`; a fresh fit already started for their counts is
    taken from `ahead` ({counts: bladegen.fit.concurrent.Ahead})."""
    fresh_first = warm and not nose_found(solution)
    counts = tuple(solution.parameters.spline(n).nodes.shape[0] + (n == name) for n in SURFACES)
    fresh_last = not fresh_first and fresh_worth_trying(solution, name, floor, tolerance)
    fresh_task = (ahead.pop(counts, None) if fresh_first or fresh_last else None) or (lambda: fresh(counts))
    tasks = [fresh_task] if fresh_first else []
    tasks += [lambda layout=layout: _trial(points, throat, solution, name, layout(solution, name), floor, warm)
              for layout in (insert_node, relay_nodes)]
    return _Trials(tasks + ([fresh_task] if fresh_last else []), counts, fresh_first, fresh_last)


def _more_nodes(trials: _Trials, take: Callable, solution: Solution, name: str,
                fresh: Callable[[tuple[int, int]], Solution]):
    """(trial with one more node on `name`, or None, and why none): the node inserted where the
    fit is worst, or, if that does not help, all nodes laid anew, each warm-started from the
    current fit; if neither helps while the surface's RMS deviation is above FRESH_ABOVE times
    the data's scatter `floor` (bladegen.fit.scatter) and above `tolerance` [b], also the fresh
    fit with that many nodes (the current fit may sit in a basin that one more node does not
    leave; at the floor there is nothing left to find). The closest of them is the trial. On the
    `warm` route the trials skip the follow, and a fit that has lost the nose tries the fresh fit
    first (WARM_SCATTER). The `trials` (`_trials`) are independent solves from the same fit, their
    outcomes got by `take(i)` (bladegen.fit.concurrent.InOrder, which may compute the next ones ahead
    on worker processes) in the serial order, so the same trial is chosen."""
    failures, skipped, kept = [], 0, []
    solved = len(trials.tasks) - trials.fresh_last
    for index in range(solved):
        try:
            trial = take(index).get()
        except ValueError as exc:  # this layout builds no blade
            failures.append(str(exc))
            continue
        if trial is None:  # hopeless: not solved
            skipped += 1
            continue
        kept.append(trial)
        if _helps(trial, solution, name):
            break
    stuck = not kept or not _helps(min(kept, key=lambda t: t.cost(name)), solution, name)
    if not trials.fresh_first and stuck and ((not kept and not skipped) or trials.fresh_last):
        try:
            kept.append(take(solved).get() if trials.fresh_last else fresh(trials.counts))
        except ValueError as exc:
            failures.append(str(exc))
    if not kept:
        count = solution.parameters.spline(name).nodes.shape[0]
        if skipped:
            return None, (f"more nodes stop helping: from where the follow solves of node {count + 1} ended, a "
                          f"Gauss-Newton step predicts a misfit above that of {count} nodes"
                          + (f" (another layout builds no blade: {'; '.join(failures)})" if failures else ""))
        return None, f"a node {count + 1} builds no blade ({'; '.join(failures)})"
    return min(kept, key=lambda t: t.cost(name)), ""


def _not_tried(solution: Solution, name: str, floor: float) -> str | None:
    """Why surface `name` gets no more nodes before any trial (the node limit, the points' scatter), or None."""
    count = solution.parameters.spline(name).nodes.shape[0]
    if count >= MAX_NODES:
        return f"node limit: {MAX_NODES} nodes, the most the refinement uses"
    if at_floor(solution, name, floor):
        return (f"more nodes stop helping: the RMS deviation {deviations(solution, name)[1]:.3g} "
                f"({count} nodes) is at the points' own scatter {floor:.3g}; a node would "
                f"have to fit below it to pass the Bayesian information criterion, so none is tried")
    return None


def refine(points: dict[str, np.ndarray], throat: ThroatCircle, solution: Solution, tolerance: float,
           fresh: Callable[[tuple[int, int]], Solution], floors: dict[str, float], workers: int = 1,
           ahead: dict | None = None) -> Refinement:
    """Add nodes surface by surface (suction, pressure, in turn) while the largest deviation of
    a surface exceeds `tolerance` and a node helps (BIC), up to MAX_NODES; `fresh(counts)` fits
    the points from scratch with (suction, pressure) node counts; `floors`: the data's scatter
    per surface [b] (bladegen.fit.scatter); `workers`: processes for independent trials
    (bladegen.fit.concurrent; 1: one after the other, here): a node's trials, and, beside them, the
    next surface's trials from the same fit, used if this node is refused; `ahead`: {counts: Ahead} of
    fresh fits `fresh(counts)` already started on a worker process, taken when that fit is asked for.
    The warm route (WARM_SCATTER) is chosen once, from `solution`."""
    warm, ahead = warm_route(solution, floors, tolerance), {} if ahead is None else ahead
    attempts = {name: [_attempt(solution, name, True)] for name in SURFACES}
    reasons, open_ = {}, []
    for name in SURFACES:
        if deviations(solution, name)[0] <= tolerance:
            reasons[name] = "tolerance met"
        else:
            open_.append(name)
    pending = None  # (surface, fit, _Trials, InOrder, first index): the next surface's trials, run ahead
    try:
        while open_:
            name = open_.pop(0)
            reason = _not_tried(solution, name, floors[name])
            if reason is not None:
                reasons[name] = reason
                continue
            if pending is not None and pending[0] == name and pending[1] is solution:
                trials, run, first = pending[2:]
            else:
                if pending is not None:
                    pending[3].close()
                trials = _trials(points, throat, solution, name, fresh, floors[name], tolerance, warm, ahead)
                run, first = InOrder(trials.tasks, workers), 0
            pending = None
            if open_ and open_[0] != name and _not_tried(solution, open_[0], floors[open_[0]]) is None:
                # tried next from this same fit if this trial is refused: its trials may start beside this one's
                other = _trials(points, throat, solution, open_[0], fresh, floors[open_[0]], tolerance, warm, ahead)
                pending = (open_[0], solution, other, run, run.extend(other.tasks))
            trial, failure = _more_nodes(trials, lambda i, run=run, first=first: run.take(first + i), solution, name,
                                         fresh)
            if pending is None:
                run.close()
            count = solution.parameters.spline(name).nodes.shape[0]
            if trial is None:
                reasons[name] = failure
                continue
            helps = _helps(trial, solution, name)
            attempts[name].append(_attempt(trial, name, helps))
            if not helps:
                before, after = deviations(solution, name)[1], deviations(trial, name)[1]
                reasons[name] = (f"more nodes stop helping: node {count + 1} took the least-squares fit's RMS deviation "
                                 f"from {before:.3g} ({count} nodes) to {after:.3g}, less gain than the Bayesian "
                                 f"information criterion asks of two more "
                                 f"parameters (the floor: the points' own scatter, a shape these splines follow no "
                                 f"closer, or a local optimum of the fit)")
                continue
            solution = trial
            if pending is not None:  # begun from the fit before this trial
                pending[3].close()
                pending = None
            if deviations(solution, name)[0] <= tolerance:
                reasons[name] = "tolerance met"
            else:
                open_.append(name)
    finally:
        if pending is not None:
            pending[3].close()
    return Refinement(solution, {name: tuple(a) for name, a in attempts.items()}, reasons)
