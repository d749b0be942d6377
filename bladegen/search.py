"""The search routine (the paper's eq. 22), vectorised over all candidate parameter sets.

For every combination of the case's candidate values the surface spline is built (on the
suction side with its throat node placed on the throat circle), the paper's checks are applied
and the survivors are ranked by
    Delta-Cx = sum_j integral_{P_j}^{P_j+1} H_j |dC/dx|^xi_j dx
over the spline segments j (|.|: total variation of curvature for xi = 1, H = 1), evaluated by
Gauss-Legendre quadrature in the spline parameter, dx = |x'(u)| du.
Checks on the spline P1..Pn: suction side convex (C < 0) with slope of curvature changing sign at
most once; pressure side with curvature and slope of curvature each changing sign at most once
and the flow width to the (fixed) suction surface of the blade below decreasing monotonically.
Deterministic: the sets are enumerated in the grid's order; ties keep that order.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from tqdm import tqdm

from .blade import SplineBlade, spline_nodes, throat_centre
from .checks import count_sign_changes, nearest_distance
from .errors import CaseError
from .polycurve import curvature_terms, evaluate, gauss_legendre
from .quartic import fit_quartic
from .spec import SearchSpec, SplineBladeSpec
from .throat import place_throat_node

CHECK_SAMPLES_PER_SEGMENT = 60
QUADRATURE_POINTS = 24
CHUNK = 4096


@dataclass(frozen=True)
class Candidates:
    """A batch of parameter sets for one surface."""

    names: tuple[str, ...]
    values: np.ndarray  # (B, len(names)), grid order
    nodes: np.ndarray  # (B, n, 2)
    start_angle: np.ndarray  # (B,)
    start_curvature: np.ndarray
    end_angle: np.ndarray


def candidate_grid(blade: SplineBladeSpec, surface: str, spec: SearchSpec) -> Candidates:
    """All combinations of the candidate values applied to the blade's surface inputs."""
    base = blade.surface(surface)
    names = tuple(spec.ranges)
    values = np.array(list(itertools.product(*(spec.ranges[n] for n in names))), dtype=float)
    count = values.shape[0]
    nodes = np.repeat(spline_nodes(base)[None], count, axis=0)
    scalars = {
        key: np.full(count, float(getattr(base, key))) for key in ("start_angle", "start_curvature", "end_angle")
    }
    for column, name in enumerate(names):
        if name in scalars:
            scalars[name] = values[:, column]
        else:
            nodes[:, int(name[1:]) - 1, "xy".index(name[0])] = values[:, column]
    return Candidates(names, values, nodes, scalars["start_angle"], scalars["start_curvature"], scalars["end_angle"])


def _samples(coefficients: np.ndarray, u: np.ndarray):
    """C, dC/du, speed and x' at parameters u on every segment: arrays (B, m, len(u))."""
    a = coefficients[..., None, :, :]
    d1, d2, d3 = (evaluate(a, u, k) for k in (1, 2, 3))
    curvature, dc_du, speed = curvature_terms(d1, d2, d3)
    return curvature, dc_du, speed, d1[..., 0]


def smoothness_objective(coefficients: np.ndarray, exponents, weights) -> np.ndarray:
    """Delta-Cx of eq. 22 for coefficients (B, m, 5, 2)."""
    u, w = gauss_legendre(QUADRATURE_POINTS)
    _, dc_du, _, dx_du = _samples(coefficients, u)
    xi = np.asarray(exponents, dtype=float)[:, None]
    h = np.asarray(weights, dtype=float)[:, None]
    abs_dx = np.abs(dx_du)
    with np.errstate(divide="ignore", invalid="ignore"):
        integrand = np.where(abs_dx > 0, np.abs(dc_du / dx_du) ** xi * abs_dx, 0.0)
    return np.sum(h * integrand * w, axis=(-2, -1))


def _check_samples(coefficients: np.ndarray):
    u = np.linspace(0.0, 1.0, CHECK_SAMPLES_PER_SEGMENT + 1)[:-1]
    curvature, dc_du, speed, _ = _samples(coefficients, u)
    flat = lambda q: q.reshape(q.shape[0], -1)
    return flat(curvature), flat(dc_du / speed)


def suction_checks(coefficients: np.ndarray) -> dict[str, np.ndarray]:
    curvature, slope = _check_samples(coefficients)
    return {
        "convex": np.max(curvature, axis=-1) < 0,
        "slope_of_curvature_at_most_one_sign_change": count_sign_changes(slope) <= 1,
    }


def pressure_checks(coefficients: np.ndarray, suction_polyline: np.ndarray, pitch: float) -> dict[str, np.ndarray]:
    curvature, slope = _check_samples(coefficients)
    u = np.linspace(0.0, 1.0, CHECK_SAMPLES_PER_SEGMENT + 1)[:-1]
    points = evaluate(coefficients[..., None, :, :], u).reshape(coefficients.shape[0], -1, 2)
    width = nearest_distance(points + np.array([0.0, pitch]), suction_polyline)
    return {
        "at_most_one_inflection": count_sign_changes(curvature) <= 1,
        "slope_of_curvature_at_most_one_sign_change": count_sign_changes(slope) <= 1,
        "flow_width_monotonic_decreasing": np.all(np.diff(width, axis=-1) <= 1e-9, axis=-1),
    }


@dataclass(frozen=True)
class RankedSet:
    """One of the best candidate sets of a search."""

    rank: int
    """1 for the best (smallest Delta-Cx)."""
    index: int
    """Position of the set in the candidate grid."""
    objective: float
    """Delta-Cx of the set [-]."""
    values: Mapping[str, float]
    """The set's parameter values by name."""
    throat_node: list[float] | None = None
    """The placed suction throat node (suction searches) [b]."""

    def to_json(self) -> dict:
        data = {"rank": self.rank, "index": self.index, "objective": self.objective, **self.values}
        if self.throat_node is not None:
            data["throat_node"] = self.throat_node
        return data


@dataclass(frozen=True)
class SearchSummary:
    """What a search found: how many sets passed each check and all of them, and the best sets
    (search_<surface>.json)."""

    surface: str
    sets: int
    passed_each_check: Mapping[str, int]
    passed_all: int
    best: tuple[RankedSet, ...]
    wall_s: float
    """Wall-clock time of the search [s]."""

    def to_json(self) -> dict:
        return {"surface": self.surface, "sets": self.sets, "passed_each_check": dict(self.passed_each_check),
                "passed_all": self.passed_all, "best": [row.to_json() for row in self.best], "wall_s": self.wall_s}


@dataclass(frozen=True)
class SearchResult:
    surface: str
    names: tuple[str, ...]
    values: np.ndarray  # (B, p) all sets in grid order
    objective: np.ndarray  # (B,) Delta-Cx (nan where the spline could not be built)
    checks: dict[str, np.ndarray]  # name -> (B,) bool
    passed: np.ndarray  # (B,) bool, all checks
    best: np.ndarray  # indices of the best `keep` passing sets, best first
    throat_nodes: np.ndarray | None  # (B, 2) placed suction throat node

    def summary(self, keep: int, wall_s: float) -> SearchSummary:
        """The ``keep`` best sets and the counts, for a search that took ``wall_s`` seconds."""
        best = tuple(RankedSet(rank, int(i), float(self.objective[i]),
                               {n: float(v) for n, v in zip(self.names, self.values[i])},
                               None if self.throat_nodes is None else self.throat_nodes[i].tolist())
                     for rank, i in enumerate(self.best[:keep], start=1))
        return SearchSummary(self.surface, int(self.values.shape[0]),
                             {k: int(np.sum(v)) for k, v in self.checks.items()}, int(np.sum(self.passed)), best,
                             wall_s)


def _built_only(coefficients: np.ndarray, built: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The batch with the sets that could not be built (nan or inf) replaced by zeros, so the
    checks can run on every set; their verdicts are masked by ``built`` afterwards."""
    built = built & np.all(np.isfinite(coefficients), axis=(-3, -2, -1))
    return np.where(built[:, None, None, None], coefficients, 0.0), built


def search(blade_spec: SplineBladeSpec, surface: str, blade: SplineBlade | None = None,
           progress: bool = True) -> SearchResult:
    """Run the grid search of `blade_spec.search[surface]` (the pressure side needs the built blade).
    A rounded trailing edge is refused: its join and end curvature follow each candidate's end angle,
    which the vectorised search does not model (a CaseError naming the table)."""
    if blade_spec.trailing_edge.rounded:
        raise CaseError(f"[search.{surface}] with [trailing_edge] shape = \"{blade_spec.trailing_edge.shape}\": the "
                        f"search routine handles the paper's wedge only; search with the wedge (leave [trailing_edge] "
                        f"out), then add the rounded trailing edge")
    spec = blade_spec.search[surface]
    grid = candidate_grid(blade_spec, surface, spec)
    count = grid.values.shape[0]
    objective = np.full(count, np.nan)
    checks: dict[str, np.ndarray] = {}
    throat_nodes = np.full((count, 2), np.nan) if surface == "suction" else None
    if surface == "pressure":
        suction_polyline = blade.suction.point(np.linspace(0.0, blade.suction.parts, 4000))
    bar = tqdm(total=count, desc=f"search {surface}", unit="set", disable=not progress, leave=False)
    for start in range(0, count, CHUNK):
        part = slice(start, min(start + CHUNK, count))
        args = (grid.nodes[part], grid.start_angle[part], grid.start_curvature[part], grid.end_angle[part])
        with np.errstate(all="ignore"):  # sets that cannot be built carry nan and fail "spline_built"
            if surface == "suction":
                k = blade_spec.suction.throat_node - 1
                placed = place_throat_node(
                    args[0], k, throat_centre(blade_spec), blade_spec.cascade.resolved_throat, *args[1:],
                    raise_on_failure=False
                )
                x = placed.nodes[..., 0]
                in_order = (x[:, k - 1] < x[:, k]) & (x[:, k] < x[:, k + 1])  # a placed node obeys the node rules
                coefficients, built = _built_only(placed.coefficients, placed.valid & in_order)
                throat_nodes[part] = placed.nodes[:, k]
                found = suction_checks(coefficients)
            else:
                fit = fit_quartic(*args, raise_on_failure=False)
                coefficients, built = _built_only(fit.coefficients, np.asarray(fit.valid))
                found = pressure_checks(coefficients, suction_polyline, blade.pitch)
            found = {"spline_built": built, **{name: verdict & built for name, verdict in found.items()}}
            for name, verdict in found.items():
                checks.setdefault(name, np.zeros(count, dtype=bool))[part] = verdict
            objective[part] = np.where(built, smoothness_objective(coefficients, spec.exponents, spec.weights), np.nan)
        bar.update(part.stop - part.start)
    bar.close()
    passed = np.logical_and.reduce(list(checks.values()))
    order = np.argsort(np.where(passed, objective, np.inf), kind="stable")
    best = order[: int(np.sum(passed))]
    return SearchResult(surface, grid.names, grid.values, objective, checks, passed, best, throat_nodes)
