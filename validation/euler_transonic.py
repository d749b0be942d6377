"""Transonic exits (issue 25): A2 at isentropic exit Mach 1.0, 1.1 and 1.2 with the default
settings, and the grid convergence of the exit angle and the loss at 1.1 over three levels.

    .venv/bin/python validation/euler_transonic.py [case_dir] [--levels coarse,medium,fine] [--refine F]

For every run: converged or not, iterations, factorisations, wall time, the mass-flow error,
the mass-averaged exit Mach number and angle, the mixed-out Mach number and angle, the
mixed-out loss Y = (p01 - p02)/(p01 - p2) and the mass-averaged entropy rise at the outlet
faces (the shocks' part of the loss; mixing adds the rest). Grid convergence: with h ~ cells^-1/2,
the observed order p = ln(|f_c - f_m| / |f_m - f_f|) / ln(r) (r the mean ratio of h) and the
Richardson estimate f_f + (f_f - f_m) / (r^p - 1) of the exit angle and the loss.

No published surface data of a cascade at exit Mach ~1 (VKI LS89, Arts et al. 1990) was found
in public repositories: this script checks convergence, conservation and grid convergence,
and the exact answers (Rankine-Hugoniot, uniform transonic flow) are in
tests/solver/euler/test_transonic.py. Writes validation/output/euler_transonic_*.png.
"""

import argparse
import dataclasses
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np

from bladegen.app.case import load_case
from bladegen.app.run.pipeline import evaluate
from solver.euler import EulerSettings
from solver.flow_pictures import plot_mach_contours, plot_surface_mach

ROOT = Path(__file__).parents[1]
OUT = Path(__file__).parent / "output"


def solve(case_dir, exit_mach, level, refine):
    case = load_case(case_dir)
    case = dataclasses.replace(case, flow=dataclasses.replace(case.flow, exit_mach=exit_mach),
                               mesh=dataclasses.replace(case.mesh, trailing_edge_refinement=refine),
                               solver=dataclasses.replace(case.solver, settings={"euler": EulerSettings(progress=False)}))
    return evaluate(case, "euler", level, "tri")


def outlet_entropy(result):
    """Mass-averaged (s - s1)/R over the cells next to the outlet (largest x) [-]."""
    x = result.cell_centres[:, 0]
    near = x > x.max() - 0.05
    weight = result.rho[near] * result.u[near] * result.cell_areas[near]
    return float(weight @ result.entropy[near] / weight.sum() / result.conditions.gas_constant)


def shock_positions(run):
    """Per surface: x of the steepest fall of the isentropic Mach number (dM/dx most negative)
    downstream of the surface's Mach peak, and the fall across the three points around it."""
    found = {}
    for side, flow in run.solution.surfaces.items():
        order_x = flow.x.argsort()
        x, mach = flow.x[order_x], flow.mach_is[order_x]
        peak = int(mach.argmax())
        if peak >= len(x) - 3:
            continue
        slope = np.diff(mach[peak:]) / np.diff(x[peak:])
        k = peak + int(slope.argmin())
        found[side] = (float(x[k]), float(mach[max(k - 1, 0)] - mach[min(k + 2, len(x) - 1)]))
    return found


def report(label, run):
    r = run.solution.result
    print(f"{label}: cells={r.cells} converged={r.converged} ({r.reason}) it={r.iterations} "
          f"LU={r.factorisations} wall={r.wall_s:.1f} s mass_error={r.mass_flow_error:.1e} "
          f"exit M={r.exit_mach:.4f} angle={r.exit_flow_angle_deg:.3f} mixed-out M={r.mixed_out_mach:.4f} "
          f"angle={r.mixed_out_angle_deg:.3f} loss Y={r.loss:.4f} outlet ds/R={outlet_entropy(r):.4f} "
          f"max wall M={r.wall.mach_is.max():.3f}", flush=True)
    for side, (x, fall) in shock_positions(run).items():
        print(f"    {side}: steepest Mach fall at x = {x:.3f} (dM = {fall:.3f} over 3 points)")
    return r


def order(values, cells):
    """Observed order and Richardson estimate of a quantity on three levels (coarsest first)."""
    c, m, f = values
    ratio = np.sqrt(np.sqrt(cells[1] / cells[0]) * np.sqrt(cells[2] / cells[1]))
    p = np.log(abs(c - m) / abs(m - f)) / np.log(ratio)
    return p, f + (f - m) / (ratio**p - 1.0)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("case", nargs="?", default=str(ROOT / "cases" / "A2"))
    parser.add_argument("--machs", default="1.0,1.1,1.2")
    parser.add_argument("--levels", default="coarse,medium,fine")
    parser.add_argument("--refine", type=float, default=1.0, help="[mesh] trailing_edge_refinement")
    args = parser.parse_args()
    OUT.mkdir(exist_ok=True)
    name = Path(args.case).name
    runs = {}
    for mach in map(float, args.machs.split(",")):
        run = solve(args.case, mach, "medium", args.refine)
        runs[mach] = report(f"M2is {mach:g} medium", run)
        plot_mach_contours(run.mesh, run.solution.result, OUT / f"euler_transonic_{name}_{mach:g}_contours.png")
    surfaces = {}
    grid = {}
    for level in args.levels.split(","):
        run = solve(args.case, 1.1, level, args.refine) if level != "medium" or 1.1 not in runs else None
        result = runs[1.1] if run is None else report(f"M2is 1.1 {level}", run)
        grid[level] = result
        if run is not None:
            for side, flow in run.solution.surfaces.items():
                order_x = flow.x.argsort()
                surfaces[f"{side} {level}"] = (flow.x[order_x], flow.mach_is[order_x], flow.p_over_p01[order_x])
    if len(surfaces):
        plot_surface_mach(surfaces, OUT / f"euler_transonic_{name}_1.1_levels.png", f"{name}: M2is 1.1, levels")
    if len(grid) == 3:
        cells = [r.cells for r in grid.values()]
        for label, pick in (("exit angle [deg]", lambda r: r.exit_flow_angle_deg),
                            ("mixed-out angle [deg]", lambda r: r.mixed_out_angle_deg), ("loss Y", lambda r: r.loss)):
            values = [pick(r) for r in grid.values()]
            p, extrapolated = order(values, cells)
            print(f"{label}: {', '.join(f'{v:.4f}' for v in values)}; observed order {p:.2f}, "
                  f"Richardson {extrapolated:.4f}")
    failed = [m for m, r in runs.items() if not r.converged] + [k for k, r in grid.items() if not r.converged]
    assert not failed, f"not converged: {failed}"
    assert all(abs(r.mass_flow_error) < 1e-6 for r in [*runs.values(), *grid.values()]), "mass error above 1e-6"
    print("transonic checks passed")


if __name__ == "__main__":
    main()
