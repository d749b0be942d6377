"""Nonlinear least squares of the normal distances of the data points from the blade surfaces.

Minimised over a chosen subset p of the parameters of bladegen.fit.model:
    F(p) = 1/2 sum_i e_i(p)^2,
e_i the signed distance of data point i from its surface (bladegen.fit.projection), over the
surfaces whose points are given (both, or one while its leading edge is sought alone).

The free nodes are in curvilinear coordinates about the starting spline r0(t) (node k at t = k):
    P_k = r0(k + sigma_k) + eta_k n0(k + sigma_k),   sigma_k = eta_k = 0 at the start,
n0 the unit normal; in the vector layout sigma_k takes the place of x_k and eta_k that of y_k,
so a node can be held at its place along the curve and moved off it only. Where the points do
not fix how far a node sits along the surface (noisy data, many nodes) the misfit has a long
valley that follows the curve: curved in Cartesian node coordinates, where Levenberg-Marquardt
creeps along it, nearly straight in (sigma, eta).

The Levenberg-Marquardt solver (scipy.optimize.least_squares, method "lm", MINPACK) runs in
chunks of CHUNK evaluations, each restarted where the last ended, and stops when it converges or a
chunk lowers the misfit by less than the fraction RESTARTED_STALL (ROUND_NOSE_STALL with the
round-nose term free; _restarted). The solves that ask for it (`restart` None: the node refinement's
trials and their follows, bladegen.fit.refine, and its fresh refits' last stage, bladegen.fit.strategy)
are one run instead, stopped where CHUNK evaluations lower the misfit by less than STALL (_Runs): each
restart resets MINPACK's trust region and scaling. One run everywhere (task NA) broke the held-circle
fits of tests/bladegen/fit/test_fit_round_nose.py (A1 3.75e-4 b off, A2 no case) and the premise of
tests/bladegen/fit/test_fit_fair.py; so did one run at every stage-4 solve, and restarts everywhere with
a stall of 1e-3 (docs/fitting.md, "One run where it is safe"). Its Jacobian
    de_i/dp_j = -u_i . (r(tau_i; p + h_j E_j) - r(tau_i; p)) / h_j,   h_j = FD_STEP max(1, |p_j|),
is taken by forward differences (E_j the j-th unit vector) at the fixed foot parameters tau_i
(envelope theorem; u_i the direction of bladegen.fit.projection.Feet), rebuilding only the
surface(s) that p_j moves: the shared beta_c and delta both, e2 (and nu, bladegen.fit.model) and the spline parameters of a
surface that surface, the splines of all columns of a surface solved as one batch; a
leading-edge parameter moves only the points whose foot lies on the leading-edge curve
(tau < 1), and the spline it ends on is reused; a spline parameter moves those points through
the first segment's coefficients, on which the leading edge is built: the leading edges of all
the columns of a surface are built and evaluated as one batch
(bladegen.leading_edge.LeadingEdgeSide.build_batch). With `fairness`, the unfairness rows of
each faired surface's spline (bladegen.fit.fairness), times sqrt(lambda), follow the distances;
they move with the spline columns only.

Parameters with which no blade can be built (the leading-edge construction or the throat
placement fails, or a spline is no fair surface: bladegen.fit.model.irregularity) get the
residual FAILED_RESIDUAL at every point, so the trust region retreats from them; a parameter
whose step builds no blade either way gets a zero column (that iteration leaves it alone).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from bladegen.leading_edge import LeadingEdgeSide
from bladegen.polycurve import PiecewiseCurve, evaluate

from .fairness import FAIR_POINTS, unfairness_rows
from .model import (
    SIDE,
    SURFACES,
    BladeParameters,
    BuiltSpline,
    SplineCurve,
    SplineParameters,
    ThroatCircle,
    build_leading_edge,
    build_spline,
    build_splines,
    irregularity,
)
from .projection import Feet, ProjectionError, project

FD_STEP = 1e-7
FAILED_RESIDUAL = 1.0  # [b] per point where the parameters build no blade
MAX_EVALUATIONS = 400  # residual evaluations per solve
CHUNK = 25  # evaluations per run of a restarted solve (_restarted), between the stall tests of one run (_Runs)
STALL = 1e-3
"""A one-run solve (_one_run) ends where CHUNK evaluations lower its misfit by less than this fraction (the RMS distance by
0.05 %). Along the long flat valleys of the misfit (P1 and P2 sliding along the surfaces, nu and e2 with a
round nose) Levenberg-Marquardt creeps on at 0.01-0.05 % per CHUNK evaluations. Measured: B2 with a circular
nose of radius 0.008 b (tests/helpers/real_blade.py, 1e-5 mm), the 4-node fit of all parameters: its first 50
evaluations end at a misfit of 8.5265e-8 b^2, the next 175 (2.7 s CPU) at 8.5163e-8 (0.12 % less), the
largest deviations 9.567e-5 / 5.565e-5 b against 9.558e-5 / 5.608e-5 b (a central-difference Jacobian
creeps the same way: it is the valley, not the derivatives); the real A2 file's fresh 5 / 4-node fit of all
parameters (the refinement's warm route) 4.5426e-6 -> 4.4312e-6 b^2 in 175 evaluations, and 4.4226e-6 after
225 more (each CHUNK 0.01-0.04 %). The restarted solves' stall is RESTARTED_STALL."""
RESTARTED_STALL = 1e-4
"""The restarted solves (_restarted) without the round-nose term nu end at a run of CHUNK evaluations that
lowers the misfit by less than this fraction."""
ROUND_NOSE_STALL = 1e-3
"""RESTARTED_STALL of a blade with the round-nose term nu free (bladegen.fit.model): nu, e2 and P1's place
along the surface open a long flat valley in which Levenberg-Marquardt creeps (STALL's B2 measurement)."""
TOLERANCES = dict(ftol=1e-8, xtol=1e-12, gtol=1e-12)
RECENT = 4  # evaluations kept (MINPACK asks for the Jacobian at an earlier point than its last trial)


class _Failed(Exception):
    """The parameters build no blade."""


class _Ended(Exception):
    """A solve ended between the solver's own tests (_Runs); its text says why."""


class _Runs:
    """The residual of a solve, watched: every CHUNK evaluations the lowest sum of squares so far is
    compared with the one CHUNK evaluations before, and the solve ended (_Ended) when it fell by less
    than the fraction `stall`, or is at most `enough` [b^2]. One Levenberg-Marquardt run with these
    tests replaces runs of CHUNK evaluations restarted one after the other: each restart reset MINPACK's
    trust region and scaling and spent evaluations regaining them (measured on the real A2 file: a trial
    that converged by ftol after 112 evaluations in runs of 25 converges to the same misfit, 1.33173e-6
    b^2, in 82 in one run; the 300 evaluations of its fresh 5 / 4-node stage-4 solve reach 4.4312e-6 b^2
    in 175)."""

    def __init__(self, residual, stall: float, enough: float | None):
        self.residual, self.stall, self.enough = residual, stall, enough
        self.evaluations = 0
        self.best, self.cost, self.before = None, np.inf, np.inf  # the lowest point, its cost, that CHUNK before

    def __call__(self, x: np.ndarray) -> np.ndarray:
        e = self.residual(x)
        cost = float(e @ e)
        self.evaluations += 1
        if cost < self.cost:
            self.best, self.cost = x.copy(), cost
        if self.evaluations % CHUNK == 0:
            if self.enough is not None and self.cost <= self.enough:
                raise _Ended(f"close enough: sum of squares {self.cost:.3g} <= {self.enough:.3g}")
            if self.cost > (1.0 - self.stall) * self.before:
                raise _Ended(f"stalled: the misfit fell by less than {self.stall:g} (relative) in {CHUNK} evaluations")
            self.before = self.cost
        return e


@dataclass(frozen=True)
class Solution:
    """A converged (or stopped) least-squares solve."""

    parameters: BladeParameters
    """The fitted parameters, throat node placed."""
    surfaces: dict
    """{name: bladegen.surface.Surface} of the fitted surfaces."""
    feet: dict
    """{name: Feet} of the data points."""
    evaluations: int
    """Residual evaluations taken."""
    message: str
    """The solver's termination message."""

    def cost(self, name: str) -> float:
        """Sum of squared distances of surface `name`'s points [b^2]."""
        return float(np.sum(self.feet[name].distance ** 2))


class Problem:
    """The residual and Jacobian of one fit: data points per surface, throat circle, layout."""

    def __init__(self, points: dict[str, np.ndarray], throat: ThroatCircle, template: BladeParameters,
                 free: np.ndarray | None = None, splines_only: bool = False, fairness: dict | None = None,
                 ends: dict | None = None):
        """`points`: {surface: (N, 2)} for the surfaces fitted; `free`: indices of the parameter
        vector the fit moves (default all), less the held slots of the leading edge
        (bladegen.fit.model.LeadingEdgeParameters.held_slots); the rest keep their values in `template`;
        `splines_only`: fit the splines alone (SplineCurve, no leading edge; `free` must then
        hold no leading-edge parameter); `ends`: {surface: bladegen.fit.model.ArcEnd} of the surfaces
        that end on a rounded trailing edge's arc (their splines built one by one)."""
        self.splines_only = splines_only
        self.ends = dict(ends or {})
        self.fairness = {name: float(weight) for name, weight in (fairness or {}).items() if weight > 0.0}
        """{surface: sqrt(lambda)}: the unfairness rows (bladegen.fit.fairness) appended per surface."""
        self.names = tuple(name for name in SURFACES if name in points)
        self.points, self.throat, self.template = points, throat, template
        self.base = template.vector()
        free = np.arange(self.base.size) if free is None else np.asarray(free, dtype=int)
        self.free = free[~np.isin(free, template.leading_edge.held_slots)]  # a held nose's beta_c, delta never free
        n_le, n_s, n_p = template.sizes
        self.n_le = n_le  # the first parameters of the vector: beta_c, delta, e2 (and nu) of both sides
        moves = [SURFACES] * 2 + [("suction",), ("pressure",)] * (n_le // 2 - 1) + [("suction",)] * n_s + [("pressure",)] * n_p
        self.moves = [tuple(name for name in moves[j] if name in self.names) for j in self.free]
        free = set(self.free.tolist())
        slots = [slot for slot in template.node_slots() if {slot[0], slot[0] + 1} & free]
        self.slots = {}  # {surface: (vector indices of the nodes' first coordinates, node indices, r0)}
        for name in SURFACES:
            mine = [(j, node) for j, surface, node in slots if surface == name]
            if mine:
                with np.errstate(all="ignore"):
                    curve = PiecewiseCurve(build_spline(template.spline(name), throat).coefficients)
                index, nodes = (np.array(v) for v in zip(*mine))
                self.slots[name] = (index, nodes.astype(float), curve)
                self.base[index] = self.base[index + 1] = 0.0
        self._node_entries = {}  # {vector entry of a node coordinate: (surface, entry of its first coordinate, t)}
        for name, (index, nodes, _) in self.slots.items():
            for first, t in zip(index.tolist(), nodes.tolist()):
                self._node_entries[first] = self._node_entries[first + 1] = (name, first, t)
        self._tau = dict.fromkeys(self.names)
        self._recent: dict = {}  # {x bytes: (parameters, surfaces, feet, splines)} of the last good evaluations
        self._last_jacobian: tuple = (None, None)  # (x bytes, Jacobian): a new Levenberg-Marquardt run starts where the last ended
        self._last_spline: dict = {}  # {name: (spline parameters key, BuiltSpline)} of the last build

    def vector(self, x: np.ndarray) -> np.ndarray:
        """The full parameter vector (bladegen.fit.model layout) for free values x."""
        vector = self.base.copy()
        vector[self.free] = x
        for index, nodes, curve in self.slots.values():
            points = _off_curve(curve, nodes + vector[index], vector[index + 1])
            vector[index], vector[index + 1] = points[:, 0], points[:, 1]
        return vector

    def _stepped_vectors(self, x: np.ndarray, columns: list[int], steps: np.ndarray) -> dict[int, np.ndarray]:
        """{j: vector(x + steps[j] E_j)} for the free parameters j in `columns`: the vector at x
        once, then per column only the entry, or the one node, that p_j moves (the moved nodes
        of a surface placed off its curve r0 in one evaluation)."""
        raw = self.base.copy()
        raw[self.free] = x
        at_x = self.vector(x)
        out, moved_nodes = {}, {}  # moved_nodes: {surface: (columns, first entries, t + sigma, eta)}
        for j in columns:
            k = int(self.free[j])
            out[j] = moved = at_x.copy()
            node = self._node_entries.get(k)
            if node is None:
                moved[k] = raw[k] + steps[j]
                continue
            name, first, t = node
            group = moved_nodes.setdefault(name, ([], [], [], []))
            group[0].append(j)
            group[1].append(first)
            group[2].append(t + (raw[first] + steps[j] * (k == first)))
            group[3].append(raw[first + 1] + steps[j] * (k != first))
        for name, (js, firsts, t, eta) in moved_nodes.items():
            for j, first, point in zip(js, firsts, _off_curve(self.slots[name][2], np.array(t), np.array(eta))):
                out[j][first:first + 2] = point
        return out

    def _surface(self, name: str, leading_edge, spline: BuiltSpline, fair: bool = True):
        """The surface (or SplineCurve) on `spline`; raises _Failed when it cannot be built or,
        with `fair`, is no fair surface (the Jacobian's steps of 1e-7 do not ask)."""
        if not np.all(np.isfinite(spline.coefficients)):
            raise _Failed("the spline is not finite")
        reason = irregularity(spline.coefficients, name in self.ends, leading_edge.speed_ratio) if fair else None
        if reason:
            raise _Failed(reason)
        if self.splines_only:
            return SplineCurve(spline.curve()[1])
        try:
            with np.errstate(all="ignore"):
                return build_leading_edge(name, leading_edge, spline)
        except ValueError as exc:
            raise _Failed(str(exc)) from None

    def _splines_of(self, name: str, splines: list[SplineParameters]) -> list[BuiltSpline]:
        try:
            with np.errstate(all="ignore"):  # hopeless trial steps overflow; they fail in _surface
                return build_splines(splines, self.throat, self.ends.get(name))
        except ValueError as exc:
            raise _Failed(str(exc)) from None

    def _surfaces(self, x: np.ndarray, names) -> tuple[BladeParameters, dict]:
        """Parameters for free values x and {name: (surface, placed spline)}; raises _Failed."""
        params = self.template.with_vector(self.vector(x))
        built = {}
        for name in names:
            key = params.spline(name).key()
            if self._last_spline.get(name, (None,))[0] != key:  # moving the leading edge keeps the spline
                self._last_spline[name] = (key, self._splines_of(name, [params.spline(name)])[0])
            spline = self._last_spline[name][1]
            built[name] = (self._surface(name, params.leading_edge, spline), spline)
        return params, built

    def evaluate(self, x: np.ndarray) -> tuple[BladeParameters, dict, dict[str, Feet]]:
        """Parameters (throat node placed), surfaces and feet at x; raises _Failed."""
        key = x.tobytes()
        if key in self._recent:
            return self._recent[key][:3]
        params, built = self._surfaces(x, self.names)
        surfaces = {name: built[name][0] for name in self.names}
        placed = params
        for name in self.names:
            placed = placed.with_spline(name, built[name][1].parameters)
        try:
            feet = {name: project(surfaces[name], self.points[name], self._tau[name]) for name in self.names}
        except ProjectionError as exc:
            raise _Failed(str(exc)) from None
        self._tau = {name: feet[name].tau for name in self.names}
        if len(self._recent) >= RECENT:
            del self._recent[next(iter(self._recent))]
        self._recent[key] = (placed, surfaces, feet, {name: built[name][1] for name in self.names})
        return placed, surfaces, feet

    def _fair_names(self) -> list[str]:
        return [name for name in self.names if name in self.fairness]

    def rows(self) -> int:
        """Residual rows: the points' distances, then the unfairness rows of each faired surface."""
        fair = sum(self.template.spline(name).nodes.shape[0] - 1 for name in self._fair_names()) * FAIR_POINTS
        return sum(self.points[name].shape[0] for name in self.names) + fair

    def residual(self, x: np.ndarray) -> np.ndarray:
        try:
            _, _, feet = self.evaluate(x)
        except _Failed:
            return np.full(self.rows(), FAILED_RESIDUAL)
        splines = self._recent[x.tobytes()][3]
        return np.concatenate([feet[name].distance for name in self.names]
                              + [self.fairness[name] * self._unfairness(name, splines[name].coefficients)
                                 for name in self._fair_names()])

    def _unfairness(self, name: str, coefficients: np.ndarray) -> np.ndarray:
        """The unfairness rows of surface `name`'s splines (bladegen.fit.fairness); for a spline ending on
        a trailing-edge arc those of its last segment zero: its curvature climbs to the arc's there by
        design (G2 join), which is no wiggle to penalise."""
        rows = unfairness_rows(coefficients)
        if name in self.ends:
            rows[..., -FAIR_POINTS:] = 0.0
        return rows

    def _noses(self, name: str, variants: list, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Leading-edge points at fixed parameters `tau` (K,) of M variants (leading-edge
        parameters, first spline segment (5, 2)) of surface `name`, built as one batch
        (bladegen.leading_edge.LeadingEdgeSide.build_batch): ((M, K, 2), whether each builds)."""
        side = SURFACES.index(name)
        leading_edges = [le for le, _ in variants]
        with np.errstate(all="ignore"):
            batch, ok = LeadingEdgeSide.build_batch(
                np.array([le.construction_angle for le in leading_edges]),
                np.array([le.construction_point(side) for le in leading_edges]),
                np.array([le.root_thickness for le in leading_edges]), SIDE[name],
                np.stack([segment for _, segment in variants]), np.array([le.nu(side) for le in leading_edges]),
                np.array([le.mu(side) for le in leading_edges]), np.array([le.w0(side) for le in leading_edges]),
                np.array([le.circle_width(side) for le in leading_edges], dtype=float))
            points = batch.derivatives(tau, 0)[0]
        return points, ok & np.all(np.isfinite(points), axis=(1, 2))

    def _params(self, x: np.ndarray, j: int, step: float) -> BladeParameters:
        """The parameters at x with free parameter j moved by `step`."""
        moved = x.copy()
        moved[j] += step
        return self.template.with_vector(self.vector(moved))

    def jacobian(self, x: np.ndarray) -> np.ndarray:
        """The Jacobian at x (see the module text); a copy of the last one when x is its point."""
        key = x.tobytes()
        if self._last_jacobian[0] != key:
            self._last_jacobian = (key, self._jacobian(x))
        return self._last_jacobian[1].copy()

    def _jacobian(self, x: np.ndarray) -> np.ndarray:
        _, _, feet = self.evaluate(x)
        splines = self._recent[x.tobytes()][3]
        rows = [self.points[name].shape[0] for name in self.names]
        offset = dict(zip(self.names, np.concatenate([[0], np.cumsum(rows)[:-1]])))
        jac = np.zeros((self.rows(), x.size))
        fair_offset = sum(rows)
        steps = FD_STEP * np.maximum(1.0, np.abs(x))
        for name in self.names:
            f = feet[name]
            fair = None
            if name in self.fairness:  # the spline's unfairness rows: moved by the spline columns only
                base_rows = self._unfairness(name, splines[name].coefficients)
                fair = slice(fair_offset, fair_offset + base_rows.size)
                fair_offset += base_rows.size
            nose = np.nonzero(f.tau < 1.0)[0] if not self.splines_only else np.arange(0)
            body = np.nonzero(f.tau >= 1.0)[0] if not self.splines_only else np.arange(f.tau.size)
            body_t = f.tau[body] - (0.0 if self.splines_only else 1.0)  # spline parameter of the body feet
            columns = [j for j in range(x.size) if name in self.moves[j]]
            vectors = self._stepped_vectors(x, columns, steps)
            leading_edges = {j: self.template.leading_edge.with_vector(vectors[j][:self.n_le]) for j in columns}
            spline_columns = [j for j in columns if self.free[j] >= self.n_le]
            batch = {}  # a ramp adds a part: the feet's segments differ, each column one step back (not built forward)
            try:  # one batch for all the columns that move the spline
                if splines[name].ramp is None:
                    batch = dict(zip(spline_columns, self._splines_of(
                        name, [self.template.spline_with_vector(name, vectors[j]) for j in spline_columns])))
            except _Failed:
                pass
            if any(spline.ramp is not None for spline in batch.values()):
                batch = {}
            forward = [j for j in columns if self.free[j] < self.n_le
                       or (j in batch and np.all(np.isfinite(batch[j].coefficients)))]
            if nose.size and forward:  # the leading edges of all forward steps as one batch
                segments = [(batch[j] if j in batch else splines[name]).coefficients[0] for j in forward]
                noses, built = self._noses(name, [(leading_edges[j], segment)
                                                  for j, segment in zip(forward, segments)], f.tau[nose])
                noses = {j: noses[i] for i, j in enumerate(forward) if built[i]}
            else:
                noses = {j: None for j in forward}
            distances = slice(offset[name], offset[name] + f.tau.size)
            built = list(noses)  # the forward steps that build a blade, all columns at once
            if built:
                shifted = np.repeat(f.point[None], len(built), axis=0)
                stepped = [i for i, j in enumerate(built) if self.free[j] >= self.n_le]  # those that move the spline
                if stepped:
                    stack = np.stack([batch[built[i]].coefficients for i in stepped])
                    segment, u = PiecewiseCurve(splines[name].coefficients).locate(body_t)
                    shifted[np.ix_(stepped, body)] = evaluate(stack[:, segment], u, 0)
                if nose.size:
                    shifted[:, nose] = np.stack([noses[j] for j in built])
                jac[distances, built] = (-np.sum(f.direction * (shifted - f.point), axis=-1) / steps[built][:, None]).T
                if fair is not None and stepped:
                    columns_moved = [built[i] for i in stepped]
                    jac[fair, columns_moved] = (self.fairness[name] * (self._unfairness(name, stack) - base_rows)
                                                / steps[columns_moved][:, None]).T
            for j in (j for j in columns if j not in noses):  # one step back where the forward step builds no blade
                shifted, step, spline = f.point.copy(), -steps[j], None
                try:
                    moved = self._params(x, j, step)
                    if self.free[j] >= self.n_le:
                        spline = self._splines_of(name, [moved.spline(name)])[0]
                        if not np.all(np.isfinite(spline.coefficients)):
                            continue
                        shifted[body] = spline.curve()[1].point(body_t)
                    if nose.size:
                        le = self._surface(name, moved.leading_edge, spline or splines[name], fair=False)
                        shifted[nose] = le.point(f.tau[nose])
                except _Failed:  # on the edge of the blades that exist, both ways: p_j left alone
                    continue
                jac[distances, j] = -np.sum(f.direction * (shifted - f.point), axis=-1) / step
                if fair is not None and spline is not None:
                    jac[fair, j] = self.fairness[name] * (self._unfairness(name, spline.coefficients) - base_rows) / step
        return jac


def _off_curve(curve: PiecewiseCurve, t: np.ndarray, eta: np.ndarray) -> np.ndarray:
    """r0(t) + eta n0(t) (n0 the unit normal of r0): nodes from their curvilinear coordinates."""
    j, u = curve.locate(t)
    a = curve.a[j]
    d1 = evaluate(a, u, 1)
    normal = np.empty(d1.shape)
    normal[:, 0], normal[:, 1] = -d1[:, 1], d1[:, 0]
    normal /= np.sqrt(np.add.reduce(d1 * d1, axis=-1, keepdims=True))  # np.linalg.norm's own sums
    return evaluate(a, u, 0) + eta[:, None] * normal


def gauss_newton_costs(points: dict[str, np.ndarray], throat: ThroatCircle, params: BladeParameters,
                       free: np.ndarray | None = None, fairness: dict | None = None,
                       ends: dict | None = None) -> dict[str, float]:
    """{surface: sum of squared distances [b^2]} after one Gauss-Newton step over the parameters `free`
    (default all) from `params`: |e + J d|^2 per surface, d the least-squares step (columns scaled to unit
    norm, as the solver scales them; with `fairness` and `ends` the rows of solve's problem), the linear
    model's prediction of a solve from there. Raises ValueError if `params` builds no blade."""
    problem = Problem(points, throat, params, free, fairness=fairness, ends=ends)
    x = problem.base[problem.free]
    try:
        problem.evaluate(x)
    except _Failed as exc:
        raise ValueError(f"the parameters build no blade: {exc}") from None
    residual, jacobian = problem.residual(x), problem.jacobian(x)
    scale = np.linalg.norm(jacobian, axis=0)
    scale[scale == 0.0] = 1.0
    moved = residual + jacobian / scale @ np.linalg.lstsq(jacobian / scale, -residual, rcond=None)[0]
    offsets = np.cumsum([0] + [points[name].shape[0] for name in problem.names])
    return {name: float(np.sum(moved[offsets[i]:offsets[i + 1]] ** 2)) for i, name in enumerate(problem.names)}


def _one_run(problem: Problem, x0: np.ndarray, max_evaluations: int, stall: float,
             enough: float | None) -> tuple[np.ndarray, int, str]:
    """One Levenberg-Marquardt run from x0 watched by _Runs: (x, evaluations, message)."""
    runs = _Runs(problem.residual, stall, enough)
    try:
        result = least_squares(runs, x0, jac=problem.jacobian, method="lm", x_scale="jac",
                               max_nfev=max_evaluations, **TOLERANCES)
    except _Ended as ended:
        return runs.best, runs.evaluations, str(ended)
    if result.status == 0:
        return result.x, runs.evaluations, f"stopped after {runs.evaluations} evaluations"
    return result.x, runs.evaluations, str(result.message)  # converged by ftol, xtol or gtol


def _restarted(problem: Problem, x0: np.ndarray, max_evaluations: int, stall: float, enough: float | None,
               restart: int) -> tuple[np.ndarray, int, str]:
    """Levenberg-Marquardt runs of `restart` evaluations from x0, each from the last one's end, until one
    converges, reaches `enough` or lowers the misfit by less than the fraction `stall` (every solve's until
    2026-12-22; the default, see the module text): (x, evaluations, message)."""
    x, evaluations, cost = x0, 0, np.inf
    while evaluations < max_evaluations:
        result = least_squares(problem.residual, x, jac=problem.jacobian, method="lm", x_scale="jac",
                               max_nfev=min(restart, max_evaluations - evaluations), **TOLERANCES)
        x, evaluations = result.x, evaluations + int(result.nfev)
        if result.status != 0:  # converged by ftol, xtol or gtol
            return x, evaluations, str(result.message)
        if enough is not None and 2.0 * result.cost <= enough:
            return x, evaluations, f"close enough: sum of squares {2.0 * result.cost:.3g} <= {enough:.3g}"
        if result.cost > (1.0 - stall) * cost:
            return x, evaluations, f"stalled: the misfit fell by less than {stall:g} (relative) in {restart} evaluations"
        cost = result.cost
    return x, evaluations, f"stopped after {evaluations} evaluations"


def solve(points: dict[str, np.ndarray], throat: ThroatCircle, start: BladeParameters,
          free: np.ndarray | None = None, splines_only: bool = False,
          max_evaluations: int = MAX_EVALUATIONS, fairness: dict | None = None,
          enough: float | None = None, ends: dict | None = None, stall: float | None = None,
          restart: int | None = CHUNK) -> Solution:
    """Least-squares fit of `points` ({surface: (N, 2)}, one or both surfaces) from `start` over
    the parameters `free` (default all; see Problem); raises ValueError if `start` builds no blade.
    `enough`: a sum of squared residuals [b^2] at which the solve ends after the Levenberg-Marquardt
    run that reaches it (for a fit that only starts another, e.g. bladegen.fit.refine's); `ends`: the
    surfaces ending on a rounded trailing edge's arc (Problem); `restart`: the solver restarted every this many
    evaluations (_restarted), the solve ended at a run that lowers the misfit by less than `stall` or, if that is
    more, RESTARTED_STALL (ROUND_NOSE_STALL with nu free); None: one run (_one_run), ended where CHUNK
    evaluations lower the misfit by less than `stall` (default STALL). `stall` is for a candidate that is only
    compared with another (bladegen.fit.refine.CANDIDATE_STALL)."""
    try:
        problem = Problem(points, throat, start, free, splines_only, fairness, ends)
        x0 = problem.base[problem.free]
        problem.evaluate(x0)
    except (_Failed, ValueError) as exc:
        raise ValueError(f"the starting parameters build no blade: {exc}") from None
    if restart is None:
        x, evaluations, message = _one_run(problem, x0, max_evaluations, STALL if stall is None else stall, enough)
    else:
        own = RESTARTED_STALL if start.leading_edge.three_halves is None else ROUND_NOSE_STALL
        x, evaluations, message = _restarted(problem, x0, max_evaluations, max(own, stall or 0.0), enough, restart)
    params, surfaces, feet = problem.evaluate(x)
    return Solution(params, surfaces, feet, evaluations, message)
