"""Euler solver benchmark: a case at exit Mach 0.80 (or ``--exit-mach``) on a ladder of meshes, to the
convergence criterion.

    .venv/bin/python benchmarks/bench_euler.py [case_dir] [--levels coarse medium fine finer finest]
        [--repeat 5] [--exit-mach 0.8] [--quads] [--flux roe|hllc] [--stepper newton_krylov|backward_euler|backward_euler_direct]
        [--precision single|double] [--linear-solver auto|pardiso|superlu|ilu0|multigrid] [--direct] [--memory]

Options not given keep the solver's defaults (``EulerSettings``).

Each level's mesh is built once (gmsh, in this process) and saved; every timed run is a fresh
worker process that loads the mesh and solves (so that its peak resident set, from
resource.getrusage, is the solver's: Python, numpy, scipy and the solve, without gmsh). Per
level: cells, iterations, factorisations, linear solves, solver wall time (median and min over
the runs; CPU time too, less sensitive to other load on the machine), peak memory (MB and kB a
cell, the interpreter and its imports included: ~60 MB, ~170 MB with numba); then the exponent b
of a least-squares fit wall ~ cells^b of the medians. Levels: the pipeline's
(``meshing.sizing.LEVELS``, at the default 200 points a surface on medium): coarse, medium, fine,
finer (100 / 200 / 400 / 800 clustered points per surface) and finest (1600 points, ~295k cells,
not in the default ladder). Blade surfaces come from the pipeline (``bladegen.app.run.pipeline``).

Each level is solved as the application solves it (``bladegen.app.run.sequencing.solve_levels``):
coarse directly, medium and finer by grid sequencing (``solver.euler.sequencing``) up the ladder
start, medium, ... to it, each level from the last one's solution, the start solved to
``seed_settings``' orders; the time, CPU and peak memory are then the whole ladder's (the
ladder's solves included, its meshing not), iterations / factorisations / solves are the level's
own and the ``ladder`` column lists every level's. ``--direct``: every level solved directly from
the guessed start (the route of every level before issue 25's sequencing of medium). The table
also prints the peak above the worker's resident set before the solve (the interpreter, numpy,
scipy, numba and the solver's kernels), per cell.

``--memory`` (with ``--direct``): the worker traces the solve's allocations (tracemalloc: numpy's
arrays and Python's, not PARDISO's, which allocates outside) and, after it, prints per level
what the solve held, in kB a cell: the face mesh, the discretisation, the Jacobian pattern (the
arrays' bytes), the values PARDISO keeps, PARDISO's own figure for its factors (iparm 16 + 17),
the Newton GMRES basis and directions as allocated (no directions with LU factors; the pages
are touched only as far as the iterations go) and the traced peak (everything numpy held at its highest). Tracing slows the
solve: its times are not the benchmark's.
"""

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
import tracemalloc
import types
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from bladegen.app.run.sequencing import solve_levels  # noqa: E402 - after sys.path.insert
from meshing.sizing import LEVELS, blade_points  # noqa: E402 - after sys.path.insert

MEDIUM_POINTS = 200
"""Blade points per surface on the medium level (the case default [mesh] surface_points)."""
DEFAULT_LEVELS = ("coarse", "medium", "fine", "finer")
FLOOR_S = 10.0  # A2 medium at 0.8 before the speed work (9-10 s): a slower medium run is a regression
EXIT_MACH = 0.80
MESH_FIELDS = ("points", "triangles", "quads", "periodic_pairs")


def build(case_dir, level, quads=False):
    """(blade section, PassageMesh) of a case at a benchmark level (quad-dominant if ``quads``)."""
    from bladegen.app.case import load_case
    from bladegen.app.run.pipeline import case_section, passage_spec
    from bladegen.points import MIN_CLUSTERED_POINTS, cluster
    from meshing.passage_mesh import build_passage_mesh

    case = load_case(case_dir)
    surfaces = case_section(case)
    points = {s.name: cluster(s, max(blade_points(level, MEDIUM_POINTS), MIN_CLUSTERED_POINTS))
              for s in surfaces.surfaces()}
    return surfaces, build_passage_mesh(passage_spec(case, surfaces, points), level, quads=quads)


def save_mesh(mesh, surfaces, path):
    arrays = {name: getattr(mesh, name) for name in MESH_FIELDS}
    arrays.update({f"edges_{k}": v for k, v in mesh.boundary_edges.items()})
    np.savez(path, pitch=mesh.pitch, inlet_angle=surfaces.inlet_angle, exit_angle=surfaces.exit_angle, **arrays)


def load_mesh(path):
    data = np.load(path)
    mesh = types.SimpleNamespace(**{name: data[name] for name in MESH_FIELDS}, pitch=float(data["pitch"]),
                                 boundary_edges={k[6:]: data[k] for k in data.files if k.startswith("edges_")})
    return mesh, float(data["inlet_angle"]), float(data["exit_angle"])


def resident_mb():
    """The process's resident set now [MB] (Linux /proc)."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return float(line.split()[1]) / 1024.0
    return float("nan")


def held_bytes(value, seen) -> int:
    """Bytes of the numpy arrays reachable from ``value`` (attributes, dict values, sequences;
    an array's base counted once)."""
    if isinstance(value, np.ndarray):
        base = value if not isinstance(value.base, np.ndarray) else value.base
        if id(base) in seen:
            return 0
        seen.add(id(base))
        return base.nbytes
    if isinstance(value, dict):
        return sum(held_bytes(v, seen) for v in value.values())
    if isinstance(value, (list, tuple)):
        return sum(held_bytes(v, seen) for v in value)
    if hasattr(value, "__dataclass_fields__"):
        return sum(held_bytes(getattr(value, name), seen) for name in value.__dataclass_fields__)
    if type(value).__module__.startswith("solver.") and hasattr(value, "__dict__"):
        return sum(held_bytes(v, seen) for v in vars(value).values())
    return 0


def memory_items(passage, traced_peak):
    """What a solve on ``passage`` held [MB] by item (see the module's ``--memory``)."""
    from solver.euler import implicit, pardiso

    seen = set()
    factors = getattr(passage.stepper.factors, "factors", passage.stepper.factors)  # "auto": the library's
    cells = passage.fm.n_cells
    basis = np.dtype(getattr(passage.stepper, "basis_dtype", np.float64)).itemsize
    directions = 0 if getattr(passage.stepper.factors, "fixed", False) else 4  # float32, flexible GMRES only
    items = {"face mesh": held_bytes(passage.fm, seen),
             "discretisation": held_bytes({k: v for k, v in vars(passage.disc).items() if k != "fm"}, seen),
             "Jacobian pattern": held_bytes({k: v for k, v in vars(passage.stepper.assembler).items() if k != "disc"}, seen),
             "values kept for the factors": held_bytes(getattr(factors, "values", None), seen),
             "Newton GMRES basis and directions (allocated)":
                 4 * cells * ((implicit.KRYLOV_MAX + 1) * basis + implicit.KRYLOV_MAX * directions),
             "traced peak (numpy and Python)": traced_peak}
    if isinstance(factors, pardiso.PardisoLU):
        items["PARDISO factors (iparm 16 + 17)"] = (int(factors.iparm[15]) + int(factors.iparm[16])) * 1024
    return {name: value / 2**20 for name, value in items.items()}


def worker(paths, options, exit_mach=EXIT_MACH, memory=False):
    """One solve of the last saved mesh of ``paths`` with the given EulerSettings fields (with more
    than one, of all of them, coarse to fine, by grid sequencing from the first, solved to
    ``seed_settings``); prints its figures as JSON (with ``memory``, and what the solve held by item)."""
    from solver.euler import EulerSettings, EulerFlowConditions, solve_passage
    from solver.euler.sequencing import seed_settings, solve_sequenced
    from solver.euler.solve import Passage

    loaded = [load_mesh(path) for path in paths]
    meshes, (_, inlet_angle, exit_angle) = [m for m, _, _ in loaded], loaded[-1]
    conditions = EulerFlowConditions(inlet_angle, exit_mach, exit_angle_guess_deg=exit_angle)
    settings = EulerSettings(progress=False, **options)
    before_mb = resident_mb()
    if memory:
        tracemalloc.start()
    cpu = time.process_time()
    if len(meshes) > 1:
        ladder = solve_sequenced(meshes, conditions, settings, first_settings=seed_settings(settings))
        r, levels, wall = ladder.result, ladder.levels, ladder.wall_s
    else:
        passage = Passage(meshes[-1], conditions, settings)
        r = solve_passage(meshes[-1], conditions, settings, passage=passage)
        levels, wall = (r,), r.wall_s
    cpu = time.process_time() - cpu
    items = {}
    if memory:
        traced_peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        items = memory_items(passage, traced_peak)
    print(json.dumps(dict(
        cells=r.cells, converged=r.converged, reason=r.reason, iterations=r.iterations,
        factorisations=r.factorisations, linear_solves=r.linear_solves, wall_s=wall, cpu_s=cpu, threads=r.threads,
        ladder=" + ".join(f"{x.iterations}/{x.factorisations}/{x.linear_solves}" for x in levels),
        peak_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0, before_mb=before_mb,
        residual_drop=r.residual_drop, mass_flow_error=r.mass_flow_error,
        exit_angle=r.exit_flow_angle_deg, exit_mach=r.exit_mach, loss=r.loss,
        mixed_out_mach=r.mixed_out_mach, mixed_out_angle=r.mixed_out_angle_deg,
        max_mach=float(r.wall.mach_is.max()), memory=items)))


def scaling_exponent(cells, seconds):
    """b of the least-squares line log t = a + b log n."""
    return float(np.polyfit(np.log(cells), np.log(seconds), 1)[0])


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("case", nargs="?", default=str(ROOT / "cases" / "A2"))
    parser.add_argument("--levels", nargs="+", default=list(DEFAULT_LEVELS), choices=list(LEVELS))
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--exit-mach", type=float, default=EXIT_MACH, help="isentropic exit Mach number")
    parser.add_argument("--quads", action="store_true", help="quad-dominant meshes")
    parser.add_argument("--flux")
    parser.add_argument("--stepper")
    parser.add_argument("--precision")
    parser.add_argument("--linear-solver")
    parser.add_argument("--direct", action="store_true",
                        help="solve every level directly (default: as the application does, medium and finer "
                             "by grid sequencing from the ladder's start, the whole ladder timed)")
    parser.add_argument("--memory", action="store_true",
                        help="trace the solve's allocations and print what it held by item, kB a cell (with --direct)")
    parser.add_argument("--worker", nargs="+", help=argparse.SUPPRESS)
    args = parser.parse_args()
    fields = {"flux": args.flux, "stepper": args.stepper, "factorisation_precision": args.precision,
              "linear_solver": args.linear_solver}
    options = {k: v for k, v in fields.items() if v is not None}
    from solver.gas import EXIT_MACH_MAX

    if not 0.0 < args.exit_mach <= EXIT_MACH_MAX:
        parser.error(f"--exit-mach {args.exit_mach:g} is not allowed; use 0 < M2is <= {EXIT_MACH_MAX:g}")
    if args.worker:
        return worker(args.worker, options, args.exit_mach, args.memory)
    if args.memory and not args.direct:
        parser.error("--memory reports a direct solve's items; add --direct")
    flags = [f"--exit-mach={args.exit_mach}"] + ["--memory"] * args.memory + [f"--{name}={value}" for name, value in
             (("flux", args.flux), ("stepper", args.stepper), ("precision", args.precision),
              ("linear-solver", args.linear_solver)) if value]
    rows, paths = [], {}
    with tempfile.TemporaryDirectory() as tmp:
        for level in args.levels:
            needed = [level] if args.direct else list(solve_levels("euler", level))
            for name in needed:
                if name not in paths:
                    surfaces, mesh = build(args.case, name, args.quads)
                    paths[name] = Path(tmp) / f"{name}.npz"
                    save_mesh(mesh, surfaces, paths[name])
            runs = []
            for _ in range(args.repeat):
                out = subprocess.run([sys.executable, __file__, *flags, "--worker", *map(str, (paths[n] for n in needed))],
                                     check=True, capture_output=True, text=True).stdout
                runs.append(json.loads(out.strip().splitlines()[-1]))
            walls = [run["wall_s"] for run in runs]
            cpus, threads = [run["cpu_s"] for run in runs], [run["threads"] for run in runs]
            first = runs[0]
            rows.append(dict(level=level, median=float(np.median(walls)), min=min(walls),
                             cpu=float(np.median([run["cpu_s"] for run in runs])),
                             peak=max(run["peak_mb"] for run in runs), runs=runs, **first))
            print(f"{level}: {first['cells']} cells, converged={first['converged']} ({first['reason']}), "
                  f"drop {first['residual_drop']:.2f}, mass error {first['mass_flow_error']:.1e}, "
                  f"exit M {first['exit_mach']:.4f}, angle {first['exit_angle']:.3f} deg, mixed-out M "
                  f"{first['mixed_out_mach']:.4f}, angle {first['mixed_out_angle']:.3f} deg, loss {first['loss']:.5f}, "
                  f"max surface M_is {first['max_mach']:.3f}; wall {', '.join(f'{w:.2f}' for w in walls)} s, CPU "
                  f"{', '.join(f'{cpu:.2f}' for cpu in cpus)} s, threads {threads}",
                  flush=True)
    print(f"\n{Path(args.case).name}, exit M {args.exit_mach:.2f}, {'quad-dominant' if args.quads else 'triangle'} meshes, "
          f"settings {options or 'default'}, {'direct solves' if args.direct else 'the application route'}, "
          f"{args.repeat} runs a level")
    print("| level | cells | iterations | factorisations | linear solves | ladder (it/LU/solves) | wall median [s] "
          "| wall min [s] | CPU median [s] | peak [MB] | peak [kB/cell] | peak above start [kB/cell] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for row in rows:
        above = max(run["peak_mb"] - run["before_mb"] for run in row["runs"])
        print(f"| {row['level']} | {row['cells']} | {row['iterations']} | {row['factorisations']} | "
              f"{row['linear_solves']} | {row['ladder']} | {row['median']:.2f} | {row['min']:.2f} | {row['cpu']:.2f} | "
              f"{row['peak']:.0f} | {row['peak'] * 1024 / row['cells']:.1f} | {above * 1024 / row['cells']:.1f} |")
    if args.memory:
        print("\n| level | " + " | ".join(rows[0]["memory"]) + " |")
        print("|---|" + "---|" * len(rows[0]["memory"]))
        for row in rows:
            print(f"| {row['level']} | " + " | ".join(f"{mb:.1f} MB = {mb * 1024 / row['cells']:.2f} kB/cell"
                                                    for mb in row["memory"].values()) + " |")
    if len(rows) > 1:
        exponent = scaling_exponent([r["cells"] for r in rows], [r["median"] for r in rows])
        cpu_exponent = scaling_exponent([r["cells"] for r in rows], [r["cpu"] for r in rows])
        print(f"fitted scaling exponent (median wall ~ cells^b): b = {exponent:.2f}; CPU: b = {cpu_exponent:.2f}")
    for row in rows:
        if row["level"] == "medium" and args.exit_mach == EXIT_MACH and row["median"] > FLOOR_S:
            print(f"SLOW: medium {row['median']:.1f} s > {FLOOR_S} s floor")
        if not all(run["converged"] for run in row["runs"]):
            print(f"NOT CONVERGED: {row['level']}")


if __name__ == "__main__":
    main()
