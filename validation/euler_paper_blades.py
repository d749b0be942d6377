"""The paper's blades (cases/A1, A2, B1, B2) at exit Mach 0.80 on the medium mesh must converge.

    .venv/bin/python validation/euler_paper_blades.py [case ...]

Asserts convergence, mass conservation (|error| < 1e-6), a loss (numerical entropy error) below
1 %, an exit angle within 3 deg of the case's design exit angle (the Euler exit angle of a
turbine cascade deviates little from the design value), exit Mach 0.80 +- 0.01; writes surface
Mach, Mach contour and convergence plots to validation/output/.
"""

import sys
from pathlib import Path

from euler_common import solve_case

from solver.flow_pictures import plot_convergence, plot_mach_contours, plot_surface_mach

OUT = Path(__file__).parent / "output"
ROOT = Path(__file__).parents[1]


def main(cases):
    OUT.mkdir(exist_ok=True)
    failures = []
    for case in cases:
        name = Path(case).name
        blade, mesh, r, surfaces = solve_case(case, "medium")
        print(f"{name}: cells={r.cells} converged={r.converged} ({r.reason}) it={r.iterations} "
              f"fact={r.factorisations} wall={r.wall_s:.1f} s drop={r.residual_drop:.2f} "
              f"mass_err={r.mass_flow_error:.1e} exit_angle={r.exit_flow_angle_deg:.2f} "
              f"(design {blade.exit_angle:.1f}) exit_M={r.exit_mach:.4f} loss={r.loss:.5f} "
              f"max_M_surface={r.wall.mach_is.max():.3f}")
        plot_surface_mach(surfaces, OUT / f"euler_{name}_surface_mach.png",
                          f"{name}, exit M_is 0.80, medium mesh ({r.cells} cells)")
        plot_mach_contours(mesh, r, OUT / f"euler_{name}_mach.png")
        plot_convergence(r, OUT / f"euler_{name}_convergence.png")
        checks = {
            "converged": r.converged,
            "mass": abs(r.mass_flow_error) < 1e-6,
            "loss": abs(r.loss) < 0.01,
            "angle": abs(r.exit_flow_angle_deg - blade.exit_angle) < 3.0,
            "mach": abs(r.exit_mach - 0.80) < 0.01,
        }
        failures += [f"{name}: {k}" for k, ok in checks.items() if not ok]
    assert not failures, failures
    print("all paper blades passed")


if __name__ == "__main__":
    main(sys.argv[1:] or [ROOT / "cases" / name for name in ("A1", "A2", "B1", "B2")])
