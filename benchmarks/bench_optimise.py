"""Speed of optimise and sweep on Dask local clusters.

    .venv/bin/python benchmarks/bench_optimise.py [--workers 2] [--skip-optimise] [--panel-points 64]
                                                  [--euler-points 6]

Prints:
- the A1 redesign (`bladegen optimise cases/A1`, its [optimise] table, panel search and Euler
  medium confirmation of the winner and of A1) end to end, cluster start included (goal: at most
  3 minutes on 2 cores);
- panel sweeps of A1, designs per second (goal: at least 20 on 2 cores): a latin hypercube over
  the front-suction-surface variables (every point a new blade) and a factorial over exit Mach
  (one blade, so each worker designs it once and solves it for every exit Mach);
- Euler coarse sweep points per minute, and the speed-up of 2 workers over 1 on them.
Sweep rates exclude the cluster start (printed apart). The machine is shared: the load average is
printed with each figure; compare runs at similar load.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

from bladegen.app.case import load_case
from bladegen.app.studies.executor import cluster
from bladegen.app.studies.optimise import run_optimise
from bladegen.app.studies.spec import SweepRange, SweepSpec
from bladegen.app.studies.sweep import run_sweep

CASES = Path(__file__).resolve().parents[1] / "cases"
FRONT = {"suction.start_angle": SweepRange(2.0, 10.0), "suction.start_curvature": SweepRange(-5.0, -2.5),
         "suction.nodes[0][1]": SweepRange(0.06, 0.08)}


def load() -> str:
    return "load average {:.1f} {:.1f} {:.1f}".format(*os.getloadavg())


def sweep_rate(spec: SweepSpec, workers: int) -> tuple[float, int, float]:
    """(designs per second, points, cluster start [s]) of one sweep of A1 into a fresh directory."""
    case = load_case(CASES / "A1")
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        with cluster(None, workers) as executor:
            started = time.perf_counter() - start
            result = run_sweep(case, Path(tmp), spec, executor, plots=False)
    assert result.failed == 0, [r["reason"] for r in result.rows if r["reason"]]
    return result.designs_per_second, len(result.rows), started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--skip-optimise", action="store_true")
    parser.add_argument("--panel-points", type=int, default=64)
    parser.add_argument("--euler-points", type=int, default=6)
    args = parser.parse_args()

    if not args.skip_optimise:
        with tempfile.TemporaryDirectory() as tmp:
            start = time.perf_counter()
            with cluster(None, args.workers) as executor:
                result = run_optimise(load_case(CASES / "A1"), Path(tmp) / "A2_redesigned", executor,
                                      "bench_optimise")
            total = time.perf_counter() - start
        print(f"A1 redesign: {total:.1f} s end to end on {args.workers} workers ({result.evaluations} designs, "
              f"{result.rejected} rejected; {result.seconds:.1f} s after the cluster start) [{load()}]")
        print(f"  Euler medium: bump {result.before['suction_bump']:.4f} -> {result.after['suction_bump']:.4f}, "
              f"peak {result.before['peak_mach']:.4f} -> {result.after['peak_mach']:.4f}")

    lhs = SweepSpec(FRONT, "latin_hypercube", samples=args.panel_points, evaluator="panel", level="coarse")
    rate, points, started = sweep_rate(lhs, args.workers)
    print(f"panel sweep, new blade per point: {rate:.1f} designs/s ({points} points, {args.workers} workers; "
          f"cluster start {started:.1f} s) [{load()}]")
    mach = SweepSpec({"flow.exit_mach": SweepRange(0.5, 0.85, args.panel_points)}, evaluator="panel", level="coarse")
    rate, points, _ = sweep_rate(mach, args.workers)
    print(f"panel sweep, one blade over exit Mach: {rate:.1f} designs/s ({points} points) [{load()}]")

    euler = SweepSpec({"suction.start_angle": SweepRange(3.0, 8.0, args.euler_points)}, evaluator="euler",
                      level="coarse")
    rates = {}
    for workers in (1, 2):
        rates[workers], points, _ = sweep_rate(euler, workers)
        print(f"Euler coarse sweep: {60 * rates[workers]:.1f} designs/min on {workers} worker(s) ({points} points) "
              f"[{load()}]")
    print(f"speed-up of 2 workers over 1 on Euler coarse points: {rates[2] / rates[1]:.2f}")


if __name__ == "__main__":
    main()
