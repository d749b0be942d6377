"""Time of `bladegen run` around the flow solver: design, mesh and every output, per stage.

    .venv/bin/python benchmarks/bench_pipeline.py [case_dir] [--level medium] [--solver euler] [--repeats 3]

Each repeat runs the whole pipeline into a fresh output directory (nothing reused) and splits
the wall time into the stages: design (blade, analysis, geometry files and plots), mesh (gmsh,
mesh files, mesh.png) and solve (the solver's own wall time, then everything written after it).
Prints the median of the repeats with a run's default pictures (bladegen.app.run.pictures) and
with none (--no-plots). Goal (issue 9): at most 2 s outside the
solver for A2 at the medium level.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from bladegen.app.case import load_case
from bladegen.app.run.pipeline import run_case
from bladegen.app.run.pictures import KEY_PLOTS_ONLY, NO_PLOTS, Plots


def one_run(case_dir: Path, level: str, solver: str, plots: Plots) -> dict[str, float]:
    case = load_case(case_dir)
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        summary, stages = run_case(case, Path(tmp), solver, level, plots=plots)
        total = time.perf_counter() - start
    times = {stage.name.split("_")[0]: stage.seconds for stage in stages}
    times["solver"] = summary.flow.wall_s
    times["solve outputs"] = times.pop("solve") - summary.flow.wall_s
    times["outside the solver"] = total - summary.flow.wall_s
    times["total"] = total
    return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("case", nargs="?", default="cases/A2", type=Path)
    parser.add_argument("--level", default="medium")
    parser.add_argument("--solver", default="euler")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    for plots in (KEY_PLOTS_ONLY, NO_PLOTS):
        runs = [one_run(args.case, args.level, args.solver, plots) for _ in range(args.repeats)]
        print(f"{args.case} {args.level} {args.solver}, plots: {plots.mode} (median of {args.repeats}):")
        for key in runs[0]:
            print(f"  {key:20s} {statistics.median(r[key] for r in runs):7.2f} s")


if __name__ == "__main__":
    main()
