"""Grid convergence of the Euler solution: A2 at exit Mach 0.80 on coarse / medium / fine meshes.

    .venv/bin/python validation/euler_grid_convergence.py [case_dir]

Surface isentropic Mach numbers are interpolated to 181 stations 0.05 <= x <= 0.95 on each
surface; e_cm = RMS(M_coarse - M_medium), e_mf = RMS(M_medium - M_fine). With mesh spacing
h ~ cells^-1/2 and ratios r_cm, r_mf, the observed order is p = ln(e_cm/e_mf) / ln(r), r their
geometric mean (second order: p ~ 2). Entropy error: area-weighted RMS of (s - s1)/R and the
mixed-out loss. Asserts convergence at every level, e_mf < e_cm and a shrinking entropy error.
"""

import sys
from pathlib import Path

import numpy as np
from euler_common import solve_case

from solver.flow_pictures import plot_surface_mach

ROOT = Path(__file__).parents[1]
STATIONS = np.linspace(0.05, 0.95, 181)


def main(case):
    levels = ("coarse", "medium", "fine")
    solved = {level: solve_case(case, level) for level in levels}
    runs = {level: s[2] for level, s in solved.items()}
    mach, entropy = {}, {}
    for level, r in runs.items():
        surfaces = solved[level][3]
        mach[level] = np.concatenate([np.interp(STATIONS, x, m) for x, m, _ in surfaces.values()])
        areas = r.cell_areas
        entropy[level] = np.sqrt(np.sum(areas * (r.entropy / r.conditions.gas_constant) ** 2) / areas.sum())
        print(f"{level:6s}: cells={r.cells} converged={r.converged} ({r.reason}) it={r.iterations} "
              f"wall={r.wall_s:.1f} s exit_angle={r.exit_flow_angle_deg:.3f} loss={r.loss:.2e} "
              f"entropy_rms={entropy[level]:.3e} max_M={r.wall.mach_is.max():.4f}")
    e_cm = np.sqrt(np.mean((mach["coarse"] - mach["medium"]) ** 2))
    e_mf = np.sqrt(np.mean((mach["medium"] - mach["fine"]) ** 2))
    r_cm = np.sqrt(runs["medium"].cells / runs["coarse"].cells)
    r_mf = np.sqrt(runs["fine"].cells / runs["medium"].cells)
    order = np.log(e_cm / e_mf) / np.log(np.sqrt(r_cm * r_mf))
    print(f"surface Mach RMS differences: coarse-medium {e_cm:.2e}, medium-fine {e_mf:.2e}, "
          f"ratio {e_cm / e_mf:.2f}; h ratios {r_cm:.3f}, {r_mf:.3f}; observed order {order:.2f}")
    name = Path(case).name
    out = Path(__file__).parent / "output"
    out.mkdir(exist_ok=True)
    combined = {}
    for level in runs:
        for side, data in solved[level][3].items():
            combined[f"{side} {level}"] = data
    plot_surface_mach(combined, out / f"euler_{name}_grid_convergence.png", f"{name}: coarse / medium / fine")
    assert all(r.converged for r in runs.values()), "a level did not converge"
    assert e_mf < e_cm, "surface Mach differences do not shrink"
    assert entropy["fine"] < entropy["medium"] < entropy["coarse"], "entropy error does not shrink"
    print("grid convergence checks passed")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ROOT / "cases" / "A2")
