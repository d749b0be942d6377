"""Where a sequenced Euler solve's CPU time goes: every phase of the ladder to one level, timed.

    PYTHONPATH=. .venv/bin/python benchmarks/bench_euler_phases.py [case_dir] [--level medium]
        [--repeat 6] [--exit-mach 0.8]

The ladder is the application's (``bladegen.app.run.sequencing.solve_levels``: the start, then
medium, ... up to ``--level``, the start solved to ``seed_settings``), its meshes built first
(gmsh, not timed) and solved ``--repeat`` times in this process. Around each phase's function a
timer adds ``time.process_time`` (CPU of the whole process: MKL's and numba's threads counted) and
a call count, per ladder level: the ``Passage`` builds, the transfer and the reference residual r0
of a sequenced level, PARDISO's analysis, numerical factorisation and solve phases, the Jacobian
assemblies, the residual evaluations (the limiter within them), the Newton GMRES (its
preconditioner solves and products within it), the relaxation and the results. Phases nest (an
evaluation inside a GMRES is in both), so the rows do not add up; "level (solve_passage)" is the
level's solve without its build, transfer and r0. The first run loads the compiled kernels and is
left out: the table gives the median and minimum of the others, and the thread count each run chose.
"""

import argparse
import sys
import time
from collections import defaultdict
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from bench_euler import EXIT_MACH, build  # noqa: E402 - after sys.path.insert
from bladegen.app.run.sequencing import solve_levels  # noqa: E402 - after sys.path.insert
from meshing.sizing import LEVELS  # noqa: E402 - after sys.path.insert

PARDISO_PHASES = {11: "PARDISO analysis (phase 11)", 22: "PARDISO factorisation (phase 22)",
                  33: "PARDISO solve (phase 33)"}


class PhaseTimers:
    """CPU seconds and calls per (level, phase) of the functions ``wrap`` replaced."""

    def __init__(self):
        self.level = "?"
        self.seconds, self.calls = defaultdict(float), defaultdict(int)

    def wrap(self, owner, attribute, phase):
        """Time ``owner.attribute`` (a function or method) as ``phase``; a callable ``phase(args)``
        names the phase from the call's arguments."""
        function = getattr(owner, attribute)

        def timed(*args, **kwargs):
            key = (self.level, phase(args) if callable(phase) else phase)
            start = time.process_time()
            try:
                return function(*args, **kwargs)
            finally:
                self.seconds[key] += time.process_time() - start
                self.calls[key] += 1

        setattr(owner, attribute, timed)

    def reset(self):
        self.seconds.clear()
        self.calls.clear()


def install(timers, names_by_mesh):
    """Wrap the solver's phases (see the module); a ``Passage`` of a mesh in ``names_by_mesh`` (id ->
    level name) makes its level the current one."""
    from solver.euler import discretisation, implicit, jacobian, pardiso, sequencing, solve

    timers.wrap(solve.Passage, "__init__", "Passage build")
    build_passage = solve.Passage.__init__

    def passage_init(passage, mesh, *args, **kwargs):  # outside the timer: the build is its level's
        timers.level = names_by_mesh.get(id(mesh), "?")
        build_passage(passage, mesh, *args, **kwargs)

    solve.Passage.__init__ = passage_init
    timers.wrap(sequencing, "transferred_state", "transfer")
    timers.wrap(sequencing, "reference_residual", "reference residual r0")
    timers.wrap(sequencing, "solve_passage", "level (solve_passage)")
    timers.wrap(pardiso.PardisoLU, "_call", lambda args: PARDISO_PHASES.get(args[1], f"PARDISO phase {args[1]}"))
    timers.wrap(jacobian.JacobianAssembler, "matrix", "Jacobian assembly")
    timers.wrap(discretisation.Discretisation, "evaluate", "residual evaluations")
    timers.wrap(discretisation.Discretisation, "limiter_values", "limiter (in the evaluations)")
    timers.wrap(implicit, "gmres", "Newton GMRES (its solves and products in it)")
    timers.wrap(solve, "_relaxation", "relaxation")
    timers.wrap(solve, "_result", "results")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("case", nargs="?", default=str(ROOT / "cases" / "A2"))
    parser.add_argument("--level", default="medium", choices=[name for name in LEVELS if name != "coarse"])
    parser.add_argument("--repeat", type=int, default=6)
    parser.add_argument("--exit-mach", type=float, default=EXIT_MACH)
    args = parser.parse_args()
    if args.repeat < 2:
        parser.error(f"--repeat {args.repeat}: give at least 2 (the first run is left out)")
    from solver.euler import EulerFlowConditions, EulerSettings
    from solver.euler.sequencing import seed_settings, solve_sequenced

    names = solve_levels("euler", args.level)
    built = [build(args.case, name) for name in names]
    meshes = [mesh for _, mesh in built]
    surfaces = built[-1][0]
    conditions = EulerFlowConditions(surfaces.inlet_angle, args.exit_mach, exit_angle_guess_deg=surfaces.exit_angle)
    settings = EulerSettings(progress=False)
    timers = PhaseTimers()
    install(timers, {id(mesh): name for mesh, name in zip(meshes, names)})
    runs = []
    for _ in range(args.repeat):
        timers.reset()
        start = time.process_time()
        ladder = solve_sequenced(meshes, conditions, settings, first_settings=seed_settings(settings))
        total = time.process_time() - start
        runs.append((total, dict(timers.seconds), dict(timers.calls),
                     [r.threads for r in ladder.levels], " + ".join(
                         f"{r.iterations}/{r.factorisations}/{r.linear_solves}" for r in ladder.levels)))
    kept = runs[1:]
    totals = [run[0] for run in kept]
    print(f"{Path(args.case).name} to {args.level} at exit Mach {args.exit_mach:.2f}: ladder {kept[0][4]}, "
          f"converged={ladder.converged}, threads {[run[3] for run in kept]}; ladder CPU median "
          f"{np.median(totals):.3f} s, min {min(totals):.3f} s ({len(kept)} runs after the first)")
    print("| level | phase | calls | CPU median [s] | CPU min [s] | median share of the ladder |")
    print("|---|---|---|---|---|---|")
    for key in sorted(kept[0][1], key=lambda k: (names.index(k[0]) if k[0] in names else -1, -kept[0][1][k])):
        values = [run[1].get(key, 0.0) for run in kept]
        print(f"| {key[0]} | {key[1]} | {kept[0][2][key]} | {np.median(values):.3f} | {min(values):.3f} | "
              f"{np.median([v / t for v, t in zip(values, totals)]):.0%} |")


if __name__ == "__main__":
    main()
