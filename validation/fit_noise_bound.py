"""The best any fit can do on noisy points: the Cramer-Rao bound of the slope of curvature.

Issue 24 asks that Gaussian noise of 1e-3 axial chords on the exported A1..B2 give a fit with
the clean blade's count of slope-of-curvature sign changes. `validation/fit_noise_seeds.py`
measures what `fit_blade` does over many seeds; this script asks what *any* unbiased fit could
do, in the most favourable case: the model is the clean blade's own (the paper's leading edge
and quartic splines with the clean node count, 4 per surface), so the only unknowns are its
parameters x (20 for the paper's blades).

The points are the blade as `bladegen design` exports it (400 per surface), Gaussian noise of
standard deviation sigma on x and y of each; to first order a point's normal distance from the
surface then has standard deviation sigma (its tangential part moves only the foot). With J the
Jacobian of the normal distances at the clean parameters x0 (`bladegen.fit.solve.Problem`, the
fit's own), the Fisher information is J^T J / sigma^2, so any unbiased estimate of x has

    Cov(x) >= C = sigma^2 (J^T J)^-1                      (Cramer-Rao),

and of a function g(x), here dC/ds [1/b^2] at an axial position,

    Var(g) >= grad(g)^T C grad(g),

grad(g) by central differences of the built surface (step 1e-6 of max(1, |x_j|); 1e-5 and 1e-7
give the same bound to 4 digits on A2). Where |dC/ds| of the clean blade is below this standard
deviation, no fit of these points fixes its sign there. The script also draws parameters from
N(x0, C) (the linearised efficient estimate: what least squares in the exact model gives as
sigma -> 0) and counts each draw's sign changes after P1 as the paper's check does
(`bladegen.fit.fairness.paper_sign_changes`): the fraction of draws with the clean count is what
the best unbiased fit achieves. Draws that build no blade (e.g. "pressure P1 lies on the wrong
side of its construction parabola": the clean pressure P1 sits on its parabola, leading-edge
thickness ~0; or "P1 = (...) has no perpendicular foot on the construction parabola") are counted
apart.

`--check N` verifies the bound independently: N least-squares fits (`bladegen.fit.strategy.
fit_parameters`, no fairing, the clean node count) of noisy points (seeds 1..N) and the sample
standard deviation of their dC/ds, which should match the bound within its sampling error
(a relative standard error of 1/sqrt(2(N - 1)) for a standard deviation).

Run: PYTHONPATH=. .venv/bin/python validation/fit_noise_bound.py A2 --sigma 1e-3 1e-4 \
         --at 0.5 0.94 0.958 0.98 [--draws 400] [--check 12]
"""

from __future__ import annotations

import argparse
import re
import sys
import tempfile
from pathlib import Path

import numpy as np
from fit_noise_seeds import CASES, SURFACES, case_section, load_case, slope_at  # also puts the repository on sys.path

from fit_blades import exported_start, with_noise

from bladegen.fit.fairness import paper_sign_changes
from bladegen.fit.solve import Problem
from bladegen.fit.strategy import fit_parameters

EXACT = 1e-8  # [b] RMS distance below which the clean points' fit is the clean blade
STEP = 1e-6  # central-difference step of grad(g), relative to max(1, |x_j|)


def slope_gradients(problem: Problem, x0: np.ndarray, at: np.ndarray) -> dict[str, np.ndarray]:
    """{surface: (len(at), len(x0)) d(dC/ds at `at`)/dx} by central differences."""
    gradients = {name: np.zeros((at.size, x0.size)) for name in SURFACES}
    for j in range(x0.size):
        step = STEP * max(1.0, abs(float(x0[j])))
        plus, minus = x0.copy(), x0.copy()
        plus[j] += step
        minus[j] -= step
        surfaces_plus, surfaces_minus = problem.evaluate(plus)[1], problem.evaluate(minus)[1]
        for name in SURFACES:
            gradients[name][:, j] = (slope_at(surfaces_plus[name], at) - slope_at(surfaces_minus[name], at)) / (2.0 * step)
    return gradients


def unit_covariance(jacobian: np.ndarray) -> np.ndarray:
    """(J^T J)^-1, computed with the columns scaled to unit norm (the raw normal matrix spans ~20 decades)."""
    scale = np.linalg.norm(jacobian, axis=0)
    scaled = jacobian / scale
    return np.linalg.inv(scaled.T @ scaled) / np.outer(scale, scale)


def draw_counts(problem: Problem, x0: np.ndarray, covariance: np.ndarray, draws: int, seed: int):
    """({surface: sign-change counts of the draws that build a blade}, {reason: draws that do not})."""
    factor = np.linalg.cholesky(covariance)
    rng = np.random.default_rng(seed)
    counts, refused = {name: [] for name in SURFACES}, {}
    for _ in range(draws):
        try:
            surfaces = problem.evaluate(x0 + factor @ rng.standard_normal(x0.size))[1]
        except Exception as exc:  # noqa: BLE001 - Problem's own _Failed: the draw builds no blade
            reason = re.sub(r"\([^)]*\)", "(...)", str(exc))  # numbers left out: the same reason counted once
            refused[reason] = refused.get(reason, 0) + 1
            continue
        for name in SURFACES:
            counts[name].append(paper_sign_changes(surfaces[name]))
    return counts, refused


def checked_spread(points: dict, throat, start, sigma: float, fits: int, at: np.ndarray) -> dict[str, np.ndarray]:
    """{surface: sample standard deviation of dC/ds at `at`} over `fits` least-squares fits of noisy points."""
    slopes = {name: [] for name in SURFACES}
    for seed in range(1, fits + 1):
        noisy = {name: with_noise(points[name], sigma, 1000 * seed + i) for i, name in enumerate(SURFACES)}
        solution = fit_parameters(noisy, throat, start)
        for name in SURFACES:
            slopes[name].append(slope_at(solution.surfaces[name], at))
    return {name: np.std(slopes[name], axis=0, ddof=1) for name in SURFACES}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("blade", choices=("A1", "A2", "B1", "B2"))
    parser.add_argument("--sigma", type=float, nargs="+", default=[1e-3, 1e-4])
    parser.add_argument("--at", type=float, nargs="+", default=[0.3, 0.5, 0.958])
    parser.add_argument("--draws", type=int, default=400)
    parser.add_argument("--check", type=int, default=0, help="least-squares fits of noisy points to check the bound")
    args = parser.parse_args(argv)
    case = load_case(CASES / args.blade)
    clean = case_section(case)
    points, throat, start = exported_start(args.blade, case.blade.cascade, Path(tempfile.mkdtemp()))
    solution = fit_parameters(points, throat, start)
    rms = {name: float(np.sqrt(np.mean(solution.feet[name].distance ** 2))) for name in SURFACES}
    if max(rms.values()) > EXACT:
        print(f"{args.blade}: the clean points' fit is not the clean blade (RMS {rms}); no bound", file=sys.stderr)
        return 1
    problem = Problem(points, throat, solution.parameters)
    x0 = problem.base[problem.free]
    covariance = unit_covariance(problem.jacobian(x0))
    at = np.array(args.at)
    gradients = slope_gradients(problem, x0, at)
    print(f"{args.blade}: {x0.size} parameters, {sum(p.shape[0] for p in points.values())} points, "
          f"clean fit RMS {rms['suction']:.1e} / {rms['pressure']:.1e} b")
    for sigma in args.sigma:
        spread = {name: sigma * np.sqrt(np.einsum("ij,jk,ik->i", gradients[name], covariance, gradients[name]))
                  for name in SURFACES}
        checked = checked_spread(points, throat, start, sigma, args.check, at) if args.check > 1 else None
        counts, refused = draw_counts(problem, x0, sigma**2 * covariance, args.draws, seed=7)
        print(f"\nsigma = {sigma:g} b")
        for name in SURFACES:
            target = paper_sign_changes(getattr(clean, name))
            seen = np.array(counts[name])
            histogram = {int(c): int(n) for c, n in zip(*np.unique(seen, return_counts=True))}
            print(f"{name}: clean {target} sign changes; {seen.size} of {args.draws} draws build a blade: {histogram}, "
                  f"{np.mean(seen == target):.2f} with the clean count")
            for i, x in enumerate(at):
                c = float(slope_at(getattr(clean, name), at[i:i + 1])[0])
                line = (f"  x = {x:.3f}: clean dC/ds {c:+8.4f}, bound sd {spread[name][i]:7.4f}, "
                        f"|clean| / sd {abs(c) / spread[name][i]:7.3f}")
                if checked is not None:
                    line += f"; {args.check} least-squares fits: sd {checked[name][i]:7.4f}"
                print(line)
        if refused:
            print("draws that build no blade: " + "; ".join(f"{n} x {reason}" for reason, n in refused.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
