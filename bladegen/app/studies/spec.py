"""The ``[optimise]`` and ``[sweep]`` tables of a case file, validated into typed specs.

Read with the rest of the case (:func:`bladegen.app.case.parse_case`): unknown keys, wrong types
and names that are not known (objective terms, optimisers, solvers, levels) are errors naming
the key and what is allowed. What needs the whole case (each variable's key path, its bounds
against the key's own range, the check names of ``relax``) is validated when the command builds
its design space (:func:`bladegen.app.studies.variables.design_space`).

```toml
[optimise]
evaluator = "panel"          # flow solver of the search (panel | euler)
level = "coarse"             # surface-point / mesh level of the search
quantity = "v_over_v2"       # distribution the terms read (default: the evaluator's first)
optimiser = "differential_evolution"
seed = 1
population = 20              # designs per generation, evaluated as one parallel batch
generations = 20
relax = ["suction_convex"]   # geometric checks a design may fail (default: none)
target = "target.csv"        # inverse design: columns x and the quantity
[optimise.variables]         # key path = [lo, hi]
"suction.start_angle" = [2.0, 12.0]
[optimise.objective]         # term = weight
suction_bump = 1.0

[sweep]
sampling = "factorial"       # or "latin_hypercube"
samples = 16                 # latin_hypercube only
seed = 1                     # latin_hypercube only
evaluator = "panel"          # default: the case's [solver] name
level = "coarse"             # default: the case's [mesh] level
[sweep.vary]                 # key path = [lo, hi, n] (factorial) or [lo, hi] (latin_hypercube)
"flow.exit_mach" = [0.6, 0.8, 5]
```
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from bladegen.tables import MISSING, POSITIVE, Table
from meshing.sizing import LEVELS
from solver.solvers import SOLVERS

from bladegen.app.studies.objectives import SOLVER_QUANTITIES, TERMS
from bladegen.app.studies.optimisers import OPTIMISERS

SAMPLINGS = ("factorial", "latin_hypercube")
MAX_SWEEP_POINTS = 10_000
"""Most points of one sweep: 10,000 panel points take some 40 min on 2 cores, Euler ones days
(``--vary flow.exit_mach=0.6:0.8:1000000`` ran on without a word; issue 23)."""
MIN_POPULATION = 5
"""Fewest designs per generation (differential evolution mixes three others into each)."""


@dataclass(frozen=True)
class OptimiseSpec:
    """An optimisation of the blade shape: variables, objective, evaluator and optimiser."""

    variables: Mapping[str, tuple[float, float]]
    """Key path -> (lower, upper) bound."""
    objective: Mapping[str, float]
    """Term name (bladegen.app.studies.objectives.TERMS) -> weight > 0."""
    evaluator: str = "panel"
    """Flow solver of the search (solver.solvers.SOLVERS)."""
    level: str = "coarse"
    """Surface-point (and mesh) level of the search."""
    quantity: str = "v_over_v2"
    """The surface distribution the terms read (objectives.QUANTITIES)."""
    optimiser: str = "differential_evolution"
    """bladegen.app.studies.optimisers.OPTIMISERS name."""
    seed: int = 1
    population: int = 20
    """Designs per generation (one parallel batch)."""
    generations: int = 20
    relax: tuple[str, ...] = ()
    """Geometric checks a candidate may fail; every other check is a constraint."""
    target: str | None = None
    """CSV file of the target distribution, relative to the case directory (term ``target``)."""


@dataclass(frozen=True)
class SweepRange:
    """One varied input: lo..hi, with count points (factorial) or None (latin hypercube)."""

    lower: float
    upper: float
    count: int | None = None


@dataclass(frozen=True)
class SweepSpec:
    """A design sweep over numeric inputs of the case."""

    vary: Mapping[str, SweepRange] = field(default_factory=dict)
    sampling: str = "factorial"
    samples: int = 16
    """Points of a latin hypercube."""
    seed: int = 1
    evaluator: str | None = None
    """Flow solver (None: the case's [solver] name)."""
    level: str | None = None
    """Level (None: the case's [mesh] level)."""

    @property
    def point_count(self) -> int:
        """Points of the sweep: the product of the counts (factorial) or ``samples``."""
        if self.sampling != "factorial":
            return self.samples
        return math.prod(r.count or 1 for r in self.vary.values())


def _string_list(t: Table, key: str) -> tuple[str, ...]:
    value = t.data.get(key, [])
    if not isinstance(value, list) or not all(isinstance(v, str) and v for v in value):
        t.fail(key, value, "expected a list of names (strings)")
    return tuple(value)


def _bounds(t: Table, key: str) -> tuple[float, float]:
    value = t.data[key]
    expected = "[lo, hi], two finite numbers with lo < hi"
    if not isinstance(value, list) or len(value) != 2:
        t.fail(key, value, f"expected {expected}")
    lo, hi = (t.as_number(f"{key}[{i}]", v) for i, v in enumerate(value))
    if not lo < hi:
        t.fail(key, value, f"expected {expected}")
    return lo, hi


def sweep_range(t: Table, key: str, sampling: str) -> SweepRange:
    """``key = [lo, hi, n]`` (factorial, n >= 1; lo <= hi) or ``[lo, hi]`` (latin hypercube, lo < hi)."""
    value = t.data[key]
    size = 3 if sampling == "factorial" else 2
    expected = ("[lo, hi, n]: lo <= hi and n >= 1 points (n = 1 takes lo)" if size == 3
                else "[lo, hi] with lo < hi (a latin hypercube takes [sweep] samples points)")
    if not isinstance(value, list) or len(value) != size:
        t.fail(key, value, f"expected {expected} for sampling = \"{sampling}\"")
    lo, hi = (t.as_number(f"{key}[{i}]", v) for i, v in enumerate(value[:2]))
    count = t.as_integer(f"{key}[2]", value[2], 1) if size == 3 else None
    if hi < lo or (count is None and not lo < hi):
        t.fail(key, value, f"expected {expected}")
    return SweepRange(lo, hi, count)


def parse_optimise(t: Table) -> OptimiseSpec | None:
    """The [optimise] table, or None when the case has none."""
    if not t.data:
        return None
    t.check_keys(("variables", "objective", "evaluator", "level", "quantity", "optimiser", "seed", "population",
                  "generations", "relax", "target"))
    variables_table, objective_table = t.table("variables"), t.table("objective")
    if not variables_table.data:
        t.fail("variables", {}, "name at least one design variable: \"key.path\" = [lo, hi]", table=True)
    variables = {key: _bounds(variables_table, key) for key in variables_table.data}
    objective_table.check_keys(TERMS.names())
    if not objective_table.data:
        t.fail("objective", {}, f"name at least one term with its weight (terms: {', '.join(TERMS.names())})",
               table=True)
    objective = {key: objective_table.number(key, POSITIVE) for key in objective_table.data}
    evaluator = t.choice("evaluator", tuple(SOLVERS.names()), OptimiseSpec.evaluator)
    quantities = SOLVER_QUANTITIES[evaluator]
    target = t.string("target", None)
    if "target" in objective and target is None:
        t.fail("target", MISSING, f"the objective has a target term: give target = \"file.csv\" with the columns "
                                  f"x and {t.data.get('quantity', quantities[0])}")
    if target is not None and "target" not in objective:
        t.fail("target", target, "the objective has no target term, so the file would be ignored: add target = "
                                 "WEIGHT to [optimise.objective], or remove this key")
    return OptimiseSpec(
        variables=MappingProxyType(variables), objective=MappingProxyType(objective), evaluator=evaluator,
        level=t.choice("level", tuple(LEVELS), OptimiseSpec.level),
        quantity=t.choice("quantity", quantities, quantities[0]),
        optimiser=t.choice("optimiser", tuple(OPTIMISERS.names()), OptimiseSpec.optimiser),
        seed=t.integer("seed", 0, default=OptimiseSpec.seed),
        population=t.integer("population", MIN_POPULATION, default=OptimiseSpec.population),
        generations=t.integer("generations", 1, default=OptimiseSpec.generations),
        relax=_string_list(t, "relax"), target=target)


def parse_sweep(t: Table) -> SweepSpec | None:
    """The [sweep] table, or None when the case has none."""
    if not t.data:
        return None
    t.check_keys(("vary", "sampling", "samples", "seed", "evaluator", "level"))
    sampling = t.choice("sampling", SAMPLINGS, SweepSpec.sampling)
    vary = t.table("vary", required=False)
    spec = SweepSpec(
        vary=MappingProxyType({key: sweep_range(vary, key, sampling) for key in vary.data}), sampling=sampling,
        samples=t.integer("samples", 1, MAX_SWEEP_POINTS, default=SweepSpec.samples),
        seed=t.integer("seed", 0, default=SweepSpec.seed),
        evaluator=t.choice("evaluator", tuple(SOLVERS.names()), None) if "evaluator" in t.data else None,
        level=t.choice("level", tuple(LEVELS), None) if "level" in t.data else None)
    if spec.point_count > MAX_SWEEP_POINTS:
        t.fail("vary", vary.data, f"{spec.point_count:,} points; at most {MAX_SWEEP_POINTS:,} in one sweep", table=True)
    return spec
