"""Fit benchmark: 400-point blades fitted to 1e-4 b (`bladegen fit`'s engine, bladegen.fit).

The blades:
- A1 as `bladegen design` writes it (blade.dat: 400 curvature-clustered points per surface,
  10 decimals), fitted with the default tolerance 1e-4 and the node count left to the fit;
- for information, the same points with Gaussian noise of 1e-4 b (no fit meets the tolerance:
  the fit stops at the noise floor after trying a fifth node per surface);
- "real files" (tests/helpers/real_blade.py): B2, A1 and A2 with a circular rounded trailing edge
  of radius 0.01 b grafted on, 404 points in millimetres (axial chord 50 mm) rounded to
  0.01 mm, read as a coordinate case (`bladegen fit`'s input: bladegen.app.fitting.blade_points);
  the fit keeps B2's rounding (the joined re-solve, bladegen.fit.engine.joined_fit), A1's (the joint
  solve refused, then the surfaces solved one by one) and A2's; A2 is the slowest (8 suction nodes;
  its 4-node fit loses the nose, so it takes the refinement's warm route, bladegen.fit.refine.warm_route,
  and that fit is not solved past its stage 2: bladegen.fit.engine, step 3);
- B2 with a circular nose of radius 0.008 b, and with a 2:1 elliptic nose of semi-axes 0.032 b
  (along the nose direction) / 0.016 b, grafted on as well, given to 1e-5 mm: the paper's
  leading edge misses them, the fit frees the round-nose term nu w^(3/2) (bladegen.leading_edge); their
  rounding is refused before any joined solve (a Gauss-Newton step predicts the misfit).
Prints the median wall and CPU time of REPEATS runs, the fit's work (its residual evaluations
and Jacobians, which the load does not change) and the fit figures, the slope-of-curvature
sign changes after P1 of the points, of the least-squares fit and of the fair fit. Goal
(issue 24): at most 10 s for a 400-point real blade on 2 cores.

`--real` runs the real files only (the nose files among them). Run: .venv/bin/python benchmarks/bench_fit.py [--real]
"""

from __future__ import annotations

import contextlib
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

sys.path.append(str(REPO / "tests"))  # after the packages: tests/solver would shadow solver

from bladegen.app.case import load_case  # noqa: E402 - after sys.path.insert
from bladegen.app.cli import main as bladegen  # noqa: E402 - after sys.path.insert
from bladegen.coordinates import read_coordinates  # noqa: E402 - after sys.path.insert
from bladegen.app.fitting import blade_points  # noqa: E402 - after sys.path.insert
from bladegen.app.run.pipeline import case_section  # noqa: E402 - after sys.path.insert
from bladegen.fit import BladePoints, fit_blade  # noqa: E402 - after sys.path.insert
from bladegen.fit.solve import Problem  # noqa: E402 - after sys.path.insert
from helpers.real_blade import write_real_case  # noqa: E402 - after sys.path.insert

REPEATS = 3
GOAL = 10.0  # [s]
NOSES = {  # real files with a nose the paper's leading edge misses (tests/bladegen/fit/test_fit_round_nose.py)
    "a circular nose of radius 0.008": {"le_radius": 0.008},
    "a 2:1 elliptic nose of semi-axes 0.032 / 0.016": {"le_radius": 0.016, "le_aspect": 2.0},
}
BEFORE = {  # branch fit-te 7d874f8 (the joined fit before its speed-up: the rounding kept for B2, tried and refused
    # for A1), one fit each, 2026-12-21 06:14-06:20 UTC at load 1.2-4.2: (wall [s], CPU [s])
    "A1 real file": (150.0, 82.2),
    "B2 real file": (22.9, 17.6),
}
BEFORE_LABEL = "fit-te 7d874f8 at load 1.2-4.2 (BEFORE)"


def exported_points(name: str) -> tuple[np.ndarray, np.ndarray]:
    """Suction and pressure points (LE -> TE) of the blade.dat `bladegen design` writes."""
    with tempfile.TemporaryDirectory() as out:
        assert bladegen(["--quiet", "design", str(REPO / "cases" / name), "--out", out]) == 0
        loop = read_coordinates(Path(out) / name / "blade.dat")
    i = int(np.argmin(np.linalg.norm(loop, axis=1)))
    return loop[:i + 1][::-1], loop[i:]


@contextlib.contextmanager
def counted_work():
    """{"residuals": n, "jacobians": m}: the residual evaluations and Jacobians (bladegen.fit.solve.Problem)
    taken inside the block, the fit's work, which the machine's load does not change."""
    counts = {"residuals": 0, "jacobians": 0}
    originals = {"residuals": Problem.evaluate, "jacobians": Problem.jacobian}

    def counting(key: str):
        def call(self, *args, **kwargs):
            counts[key] += 1
            return originals[key](self, *args, **kwargs)
        return call

    Problem.evaluate, Problem.jacobian = counting("residuals"), counting("jacobians")
    try:
        yield counts
    finally:
        Problem.evaluate, Problem.jacobian = originals["residuals"], originals["jacobians"]


def timed(points: BladePoints) -> tuple[float, float, dict, object]:
    """(median wall time [s], median CPU time [s], the last fit's work (counted_work), last result) of
    REPEATS fits."""
    walls, cpus = [], []
    for _ in range(REPEATS):
        with counted_work() as work:
            wall, cpu = time.perf_counter(), time.process_time()
            result = fit_blade(points)
            walls.append(time.perf_counter() - wall)
            cpus.append(time.process_time() - cpu)
    return statistics.median(walls), statistics.median(cpus), work, result


def report(label: str, points: BladePoints, goal: bool) -> None:
    """Print the timing (against GOAL if `goal`) and the fit figures."""
    wall, cpu, work, result = timed(points)
    verdict = f", goal {GOAL:g} s: {'met' if wall <= GOAL else 'NOT met'}" if goal else ""
    print(f"{label}: {wall:.2f} s wall (median of {REPEATS}; {cpu:.2f} s CPU){verdict}")
    print(f"  work: {work['residuals']} residual evaluations, {work['jacobians']} Jacobians")
    before = next((times for key, times in BEFORE.items() if label.startswith(key)), None)
    if before is not None:
        print(f"  {BEFORE_LABEL}: {before[0]:.1f} s wall, {before[1]:.1f} s CPU")
    if result.rounding is not None or result.rounding_note is not None:
        print("  trailing-edge rounding: " + ("kept (joined fit)" if result.rounding is not None
                                              else f"left out ({result.rounding_note.split(';')[0]})"))
    for name in ("suction", "pressure"):
        q = result.surface(name).quality
        print(f"  {name}: {q.points} points, {result.surface(name).nodes.shape[0]} nodes, max deviation "
              f"{q.max_deviation:.3g} at (x, y) = ({q.max_at[0]:.4f}, {q.max_at[1]:.4f}), RMS {q.rms_deviation:.3g}, "
              f"tolerance {'met' if q.tolerance_met else 'not met: ' + q.reason.split(':')[0]}"
              + ("" if result.surface(name).three_halves_thickness is None
                 else f", round nose nu = {result.surface(name).three_halves_thickness:.4g}"))
        signs = q.slope_sign_changes
        print(f"    slope-of-curvature sign changes after P1: points {signs['points']}, least squares "
              f"{signs['plain_fit']}, fair fit {signs['fit']}; fairing RMS {q.fairing.rms_before:.3g} -> "
              f"{q.fairing.rms_after:.3g} (bound {q.fairing.rms_bound:.3g})")


def main() -> None:
    if "--real" not in sys.argv[1:]:
        designed()
    with tempfile.TemporaryDirectory() as out:
        for name in ("B2", "A1", "A2"):
            source = load_case(REPO / "cases" / name)
            real = load_case(write_real_case(Path(out) / name, case_section(source), source.blade.cascade))
            report(f"{name} real file (404 points, mm, 0.01 mm, rounded trailing edge)", blade_points(real), goal=True)
        source = load_case(REPO / "cases" / "B2")
        for label, options in NOSES.items():
            nose = load_case(write_real_case(Path(out) / "B2_nose", case_section(source), source.blade.cascade,
                                             decimals=5, **options))
            report(f"B2 with {label} (404 points, 1e-5 mm)", blade_points(nose), goal=True)


def designed() -> None:
    """A1 as `bladegen design` writes it, clean and with noise 1e-4."""
    case = load_case(REPO / "cases" / "A1")
    cascade = case.blade.cascade
    suction, pressure = exported_points("A1")
    frame = (cascade.resolved_pitch, cascade.inlet_angle, cascade.exit_angle)
    report("A1, 400 points per surface, tolerance 1e-4", BladePoints(suction, pressure, *frame), goal=True)
    rng = np.random.default_rng(0)
    noisy = [p.copy() for p in (suction, pressure)]
    for p in noisy:
        p[1:-1] += 1e-4 * rng.standard_normal(p[1:-1].shape)
    report("A1 with noise 1e-4 (no fit meets 1e-4; it tries a fifth node per surface)",
           BladePoints(*noisy, *frame), goal=False)


if __name__ == "__main__":
    main()
