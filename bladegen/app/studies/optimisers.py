"""Derivative-free optimisers by name, each driving a batch evaluator.

An optimiser is a function ``optimiser(problem, evaluate_batch) -> OptimiserResult`` registered
in :data:`OPTIMISERS`. ``evaluate_batch(X)`` takes an (S, N) array of S designs of N variables
and returns their S objective values; it is where the designs are spread over the cluster and
recorded, so an optimiser only proposes batches. Every optimiser is deterministic for a seed
(given a deterministic evaluator) and starts from a population that holds the case's own design,
so the result is never worse than the starting blade.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from solver.registry import Registry

OPTIMISERS = Registry("optimiser")
BatchEvaluator = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True, eq=False)
class OptimisationProblem:
    """Bounds, starting design and budget of an optimisation (in the variables' own units)."""

    lower: np.ndarray
    upper: np.ndarray
    initial: np.ndarray
    population: int
    generations: int
    """Generations after the initial population: population x (generations + 1) designs in all."""
    seed: int

    def initial_population(self) -> np.ndarray:
        """A seeded latin hypercube of ``population`` designs whose first row is the case's design."""
        from scipy.stats import qmc  # 0.3-0.8 s to import: only when optimising, not when a case is read

        unit = qmc.LatinHypercube(d=self.lower.size, rng=np.random.default_rng(self.seed)).random(self.population)
        designs = qmc.scale(unit, self.lower, self.upper)
        designs[0] = self.initial
        return designs


@dataclass(frozen=True)
class OptimiserResult:
    x: tuple[float, ...]
    objective: float
    generations: int
    evaluations: int
    message: str


@OPTIMISERS.register("differential_evolution")
def differential_evolution(problem: OptimisationProblem, evaluate_batch: BatchEvaluator) -> OptimiserResult:
    """scipy's differential evolution (Storn & Price 1997; strategy best1bin, mutation F in
    [0.5, 1) dithered per generation, crossover 0.7), one generation per batch ("deferred"
    updating), no gradient polish; it runs every generation (no early stop on the spread)."""
    from scipy.optimize import differential_evolution as scipy_differential_evolution

    result = scipy_differential_evolution(
        lambda x: evaluate_batch(np.asarray(x).T), list(zip(problem.lower, problem.upper)),
        maxiter=problem.generations, init=problem.initial_population(), rng=np.random.default_rng(problem.seed),
        tol=0.0, atol=0.0, polish=False, updating="deferred", vectorized=True)
    return OptimiserResult(tuple(float(v) for v in result.x), float(result.fun), int(result.nit), int(result.nfev),
                           str(result.message))
