"""Restricted additive Schwarz against PARDISO on the Newton steps the solver really makes.

    PYTHONPATH=. .venv/bin/python benchmarks/bench_schwarz.py [case_dir] [--levels medium fine finer finest]
        [--configs pardiso 8000:2 4000:1 ...] [--exit-mach 0.8] [--meshes DIR]

Each level is solved as the application solves it (the sequenced ladder of ``bench_euler.py``);
every configuration of every level is a fresh worker process, the configurations of one level
run one after the other (so that their CPU times are taken in the same minutes). A configuration
is "pardiso" (the whole matrix's LU) or "CELLS:OVERLAP" or "CELLS:OVERLAP:coarse"
(``linear_solver = "schwarz"`` with ``schwarz.SchwarzSettings(CELLS, OVERLAP, coarse)``). Per run, for the last level of the ladder: its
subdomains, iterations / factorisations / linear solves, the Newton GMRES iterations of every
Newton step, the LU factors' size (PARDISO's own figure, iparm 16 + 17, summed over the
subdomains; the last factorisation's), the CPU seconds in the factorisations and in the preconditioner solves (the
library's threads counted: ``time.process_time``), the whole ladder's CPU, the peak resident set
(MB, kB a cell) and the surface isentropic Mach numbers' RMS and max difference from the level's
first configuration (the reference: put "pardiso" first). ``--meshes DIR`` keeps the meshes
between invocations (gmsh takes ~25 s for finest).
"""

import argparse
import json
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))
from bench_euler import EXIT_MACH, build, load_mesh, save_mesh  # noqa: E402 - after sys.path.insert
from bladegen.app.run.sequencing import solve_levels  # noqa: E402 - after sys.path.insert


class Timed:
    """The stepper's factors with the CPU time of their factorisations and solves counted."""

    def __init__(self, factors, keep=False):
        self.factors = factors
        self.kept = None  # the last factorised matrix, with ``keep``
        self.fixed = getattr(factors, "fixed", False)
        self.matrix_dtype = factors.matrix_dtype
        self.factorise_cpu = self.solve_cpu = 0.0
        self.keep = keep

    def factorise(self, matrix):
        if self.keep:
            self.kept = matrix.copy()
        start = time.process_time()
        self.factors.factorise(matrix)
        self.factorise_cpu += time.process_time() - start

    def solve(self, b):
        start = time.process_time()
        x = self.factors.solve(b)
        self.solve_cpu += time.process_time() - start
        return x


def worker(paths, config, exit_mach, out, capture=None):
    from solver.euler import EulerFlowConditions, EulerSettings, implicit
    from solver.euler.factors import lu_factors
    from solver.euler.schwarz import SchwarzFactors, SchwarzSettings
    from solver.euler.sequencing import seed_settings, solve_sequenced

    newton, captured = [], {}
    made = {"level": 0, "factors": None}  # the last level's factors only: keeping every level's
    # would hold the coarser levels' LU factors alive and raise the peak
    if config == "pardiso":
        name = "pardiso"
        make = lu_factors
    else:
        name = "schwarz"
        cells, overlap, *coarse = config.split(":")

        def make(_, precision):
            return SchwarzFactors(precision, SchwarzSettings(int(cells), int(overlap), coarse == ["coarse"]))

    def factors(solver_name, precision):
        made["factors"] = None
        made["level"] += 1
        made["factors"] = Timed(make(solver_name, precision), keep=capture is not None)
        return made["factors"]

    gmres = implicit.gmres

    def counted(*args, **kwargs):
        x, iterations, relative = gmres(*args, **kwargs)
        if capture is not None and not any(level == made["level"] for level, _, _ in newton):
            captured.clear()
            captured[made["level"]] = args[2].copy()  # the level's first Newton right-hand side
        newton.append((made["level"], iterations, relative))
        return x, iterations, relative

    implicit.lu_factors, implicit.gmres = factors, counted
    loaded = [load_mesh(path) for path in paths]
    meshes, (_, inlet_angle, exit_angle) = [m for m, _, _ in loaded], loaded[-1]
    conditions = EulerFlowConditions(inlet_angle, exit_mach, exit_angle_guess_deg=exit_angle)
    settings = EulerSettings(progress=False, linear_solver=name)
    cpu = time.process_time()
    ladder = solve_sequenced(meshes, conditions, settings, first_settings=seed_settings(settings))
    cpu = time.process_time() - cpu
    r, last = ladder.result, made["factors"]
    np.save(out, r.wall.mach_is)
    if capture is not None:
        matrix = last.kept
        np.savez(capture, data=matrix.data, indices=matrix.indices, indptr=matrix.indptr, shape=matrix.shape,
                 rhs=captured[made["level"]])
    subdomains = getattr(last.factors, "subdomains", None)
    libraries = last.factors.factors if subdomains is not None else [last.factors]  # the subdomains' LUs, or the LU
    factors_mb = sum(int(lu.iparm[15]) + int(lu.iparm[16]) for lu in libraries if hasattr(lu, "iparm")) / 1024.0
    print(json.dumps(dict(
        cells=r.cells, converged=r.converged, iterations=r.iterations, factorisations=r.factorisations,
        solves=r.linear_solves, ladder=" + ".join(f"{x.iterations}/{x.factorisations}/{x.linear_solves}"
                                                  for x in ladder.levels),
        newton=[it for level, it, _ in newton if level == made["level"]],
        subdomains=1 if subdomains is None else len(subdomains),
        grown=0 if subdomains is None else int(sum(len(s.unknowns) for s in subdomains) // 4),
        factors_mb=factors_mb, factorise_cpu=last.factorise_cpu, solve_cpu=last.solve_cpu, cpu=cpu,
        peak_mb=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0)))


def operator_figures(capture, configs, rtols=(1e-1, 1e-2, 1e-3), cap=60):
    """Per configuration, on the captured last matrix of a level (V/dt + J1 of its last factorisation)
    and its first Newton right-hand side: the factors' size, one factorisation's and one
    application's CPU (the mean of 5), and the GMRES iterations on that matrix to each of ``rtols``
    (at most ``cap``; a single-precision basis, as the Newton steps')."""
    import scipy.sparse as sp

    from solver.euler import pardiso
    from solver.euler.krylov import gmres
    from solver.euler.schwarz import SchwarzFactors, SchwarzSettings

    data = np.load(capture)
    matrix = sp.bsr_matrix((data["data"], data["indices"], data["indptr"]), shape=tuple(data["shape"]))
    rhs = data["rhs"]
    print("| config | subdomains | factors [MB] | factorise CPU [s] | solve CPU [s] | GMRES its to "
          + " / ".join(f"{r:g}" for r in rtols) + " |")
    print("|---|---|---|---|---|---|")
    for config in configs:
        if config == "pardiso":
            lu = pardiso.PardisoLU(np.float32)
        else:
            cells, overlap, *coarse = config.split(":")
            lu = SchwarzFactors("single", SchwarzSettings(int(cells), int(overlap), coarse == ["coarse"]))
        lu.factorise(matrix)  # the analysis and decomposition: once a solve, not timed here
        start = time.process_time()
        lu.factorise(matrix)
        factorise = time.process_time() - start
        start = time.process_time()
        for _ in range(5):
            lu.solve(rhs)
        solve = (time.process_time() - start) / 5
        libraries = lu.factors if config != "pardiso" else [lu]
        size = sum(int(f.iparm[15]) + int(f.iparm[16]) for f in libraries if hasattr(f, "iparm")) / 1024.0
        its = [gmres(matrix.dot, lu.solve, rhs, rtol, cap, basis_dtype=np.float32)[1] for rtol in rtols]
        print(f"| {config} | {len(libraries)} | {size:.0f} | {factorise:.3f} | {solve:.4f} | "
              f"{' / '.join(map(str, its))} |", flush=True)


def meshes(case, level, folder):
    """The ladder's level names up to ``level``; their meshes saved in ``folder`` (built if missing)."""
    needed = list(solve_levels("euler", level))
    for name in needed:
        path = folder / f"{Path(case).name}_{name}.npz"
        if not path.exists():
            surfaces, mesh = build(case, name)
            save_mesh(mesh, surfaces, path)
    return needed


def operator_level(args, folder):
    """``--operator``: capture the last level's matrix (a PARDISO ladder) if not yet saved, then
    the operator figures of every configuration on it."""
    capture = Path(args.operator)
    if not capture.exists():
        needed = meshes(args.case, args.levels[-1], folder)
        subprocess.run([sys.executable, __file__, f"--exit-mach={args.exit_mach}", "--config", "pardiso",
                        "--out", str(folder / "mach_capture.npy"), "--operator", str(capture), "--worker",
                        *(str(folder / f"{Path(args.case).name}_{n}.npz") for n in needed)], check=True)
    operator_figures(capture, args.configs)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("case", nargs="?", default=str(ROOT / "cases" / "A2"))
    parser.add_argument("--levels", nargs="+", default=["medium", "fine", "finer"])
    parser.add_argument("--configs", nargs="+", default=["pardiso", "8000:2"])
    parser.add_argument("--exit-mach", type=float, default=EXIT_MACH)
    parser.add_argument("--meshes", default=None)
    parser.add_argument("--operator", help="capture (once) the last level's last matrix and first Newton "
                        "right-hand side to this .npz, then print the configurations' operator figures on it")
    parser.add_argument("--worker", nargs="+", help=argparse.SUPPRESS)
    parser.add_argument("--config", help=argparse.SUPPRESS)
    parser.add_argument("--out", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        return worker(args.worker, args.config, args.exit_mach, args.out, args.operator)
    folder = Path(args.meshes or "/tmp/bench_schwarz_meshes")
    folder.mkdir(parents=True, exist_ok=True)
    if args.operator:
        return operator_level(args, folder)
    print("| level | cells | config | subdomains | grown/cells | ladder (it/LU/solves) | Newton GMRES its "
          "| factors [MB] | factorise CPU [s] | solve CPU [s] | ladder CPU [s] | peak [MB] | peak [kB/cell] "
          "| dM RMS | dM max |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for level in args.levels:
        needed = meshes(args.case, level, folder)
        reference = None
        for config in args.configs:
            out = folder / f"mach_{level}_{config.replace(':', '_')}.npy"
            text = subprocess.run([sys.executable, __file__, f"--exit-mach={args.exit_mach}", "--config", config,
                                   "--out", str(out), "--worker",
                                   *(str(folder / f"{Path(args.case).name}_{n}.npz") for n in needed)],
                                  check=True, capture_output=True, text=True).stdout
            run = json.loads(text.strip().splitlines()[-1])
            mach = np.load(out)
            reference = mach if reference is None else reference
            diff = mach - reference
            print(f"| {level} | {run['cells']} | {config} | {run['subdomains']} | "
                  f"{run['grown'] / run['cells']:.2f} | {run['ladder']} | {run['newton']} | {run['factors_mb']:.0f} | "
                  f"{run['factorise_cpu']:.2f} | {run['solve_cpu']:.2f} | {run['cpu']:.2f} | {run['peak_mb']:.0f} | "
                  f"{run['peak_mb'] * 1024 / run['cells']:.2f} | {np.sqrt(np.mean(diff ** 2)):.1e} | "
                  f"{np.abs(diff).max():.1e} |{'' if run['converged'] else ' NOT CONVERGED'}", flush=True)


if __name__ == "__main__":
    main()
