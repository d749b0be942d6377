"""The coupled panel + boundary-layer solution (solver.interaction) against XFOIL 6.99 on NACA
sections: drag, transition and laminar separation bubbles, the tables of issue 21 and a plot.

    .venv/bin/python validation/coupled_xfoil.py [SECTIONS] [REYNOLDS] [ALPHAS] [ANGLE]
    e.g. validation/coupled_xfoil.py 0012,4412 3e5,1e6,3e6 0,2,4,6 coupled   (the default)

XFOIL numbers: validation/xfoil/ (polars.csv, bubbles.csv; its README says how they were made:
XFOIL 6.99, Ncrit 9, 240 panel nodes). The geometry is the file XFOIL loaded
(validation/xfoil/airfoils/naca<mptt>.dat), split at its leading edge. An isolated airfoil is a
cascade of pitch 20 chords whose vector-mean angle is XFOIL's alpha (solver.interaction.isolated:
the inlet angle is found for it; alpha1 = alpha would put the blade 0.16-0.8 deg below alpha), the
coupled solution's vector-mean angle with ANGLE "coupled" (its circulation is below the inviscid
one, so at the inviscid angle it sits 0.02-0.04 deg above alpha: a second solution at the
corrected inlet angle), the inviscid solution's with "inviscid";
the Reynolds number on V2 is XFOIL's on V_m times V2/V_m, the drag on V_m is the coupled
solution's (on V1) times (V1/V_m)^2; Tu 0.07 % with N_crit 9, exit Mach 0.01 (XFOIL: Mach 0).

Prints one row per case (CD of both, the error, CL of both (ours from the coupled circulation),
the transition points of both, convergence, the final solution's Newton iterations, the coupled
vector-mean angle's departure from alpha, wall time), the issue's floors (mean |CD error| <= 5 % and
max <= 10 % over Re 3e5-3e6, alpha 0-6; transition within 0.03 chord where XFOIL's is upstream of
0.99) over the converged cases with the total iterations, and the bubbles (laminar separation and
reattachment per surface) against bubbles.csv. Writes validation/output/coupled_xfoil.png (CD
against alpha per section and Re, both codes), validation/output/coupled_xfoil_rows.csv (every
case to all digits, to compare two versions) and validation/coupled_xfoil_bubbles.csv (the bubble
table, committed).
"""

import csv
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from solver.boundary_layer import ViscousConditions  # noqa: E402 - after sys.path.insert
from solver.interaction import InteractionSettings, solve_coupled  # noqa: E402 - after sys.path.insert
from solver.interaction.isolated import (  # noqa: E402 - after sys.path.insert
    coupled_circulation,
    coupled_mean_angle,
    flow_at_inlet,
    mean_angle_flow,
    viscous_inlet_angle,
)

XFOIL = REPO / "validation" / "xfoil"
OUTPUT = REPO / "validation" / "output"
BUBBLE_TABLE = REPO / "validation" / "coupled_xfoil_bubbles.csv"
PITCH = 20.0


def polars() -> dict:
    with open(XFOIL / "polars.csv") as f:
        return {(r["airfoil"].split()[-1], float(r["Re"]), float(r["alpha"])): r for r in csv.DictReader(f)}


def bubbles() -> dict:
    with open(XFOIL / "bubbles.csv") as f:
        return {(r["airfoil"].split()[-1], float(r["Re"]), float(r["alpha"]), r["surface"]): r
                for r in csv.DictReader(f)}


def section(designation: str) -> tuple[np.ndarray, np.ndarray]:
    """(upper, lower) LE -> TE of the Selig file XFOIL loaded, split at its smallest x."""
    points = np.loadtxt(XFOIL / "airfoils" / f"naca{designation}.dat", skiprows=1)
    le = int(np.argmin(points[:, 0]))
    return points[le::-1], points[le:]


@dataclass(frozen=True)
class Point:
    """One coupled isolated-airfoil point: CD and CL on V_m and c, the CoupledSolution, the coupled
    vector-mean angle's departure from alpha [deg] (after the correction with ``angle`` "coupled"),
    wall seconds."""

    cd: float
    cl: float
    solution: object
    angle_error: float
    wall_s: float


def coupled_point(designation: str, reynolds: float, alpha: float, settings: InteractionSettings,
                  angle: str = "coupled") -> Point:
    """The isolated airfoil at alpha (module docstring). angle "inviscid": the inlet angle puts the
    inviscid solution at the vector-mean angle alpha; "coupled" (the default): then once corrected
    so that the coupled solution is there (solver.interaction.isolated.viscous_inlet_angle), which
    costs a second coupled solution."""
    upper, lower = section(designation)
    start = time.perf_counter()
    flow = mean_angle_flow(upper, lower, alpha, PITCH, settings.panel_points)

    def solve(flow):
        c = ViscousConditions(reynolds=reynolds * flow.v2_over_vm, turbulence_intensity=0.07, exit_mach=0.01,
                              pitch=PITCH, exit_angle=flow.exit_angle)
        return solve_coupled(upper, lower, flow.inlet_angle, PITCH, c, settings)

    r = solve(flow)
    if angle == "coupled" and r.converged:
        inlet = viscous_inlet_angle(flow.inlet_angle, coupled_mean_angle(r, flow.inlet_angle, PITCH), alpha)
        flow = flow_at_inlet(upper, lower, inlet, PITCH, settings.panel_points)
        r = solve(flow)
    cl = 2.0 * coupled_circulation(r, flow.inlet_angle) * flow.v1_over_vm
    return Point(r.drag_coefficient * flow.v1_over_vm**2, cl, r,
                 coupled_mean_angle(r, flow.inlet_angle, PITCH) - alpha, time.perf_counter() - start)


def number(text: str):
    return float(text) if text not in ("", None) else None


def main(sections, reynolds, alphas, angle) -> None:
    ref, ref_bubbles = polars(), bubbles()
    settings = InteractionSettings(n_crit=9.0)
    rows, bubble_rows = [], []
    print(f"vector-mean angle of the {angle} solution at alpha")
    print("| case | Re | alpha | CD bladegen | CD XFOIL | error % | CL bladegen (XFOIL) | xtr top (XFOIL) | "
          "xtr bottom (XFOIL) | converged | Newton iterations | alpha_m - alpha [deg] | s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for designation in sections:
        for re in reynolds:
            for alpha in alphas:
                x = ref[(designation, re, alpha)]
                point = coupled_point(designation, re, alpha, settings, angle)
                cd, r, wall = point.cd, point.solution, point.wall_s
                top, bottom = r.boundary_layers.suction, r.boundary_layers.pressure
                xt, xb = float(x["xtr_top"]), float(x["xtr_bot"])
                error = 100.0 * (cd / float(x["CD"]) - 1.0)
                rows.append((designation, re, alpha, cd, float(x["CD"]), error, top.transition_x, xt,
                             bottom.transition_x, xb, r.converged, r.iterations, point.cl))
                print(f"| NACA {designation} | {re:.0e} | {alpha:g} | {cd:.5f} | {float(x['CD']):.5f} | "
                      f"{error:+.1f} | {point.cl:.4f} ({float(x['CL']):.4f}) | {top.transition_x:.3f} ({xt:.3f}) | "
                      f"{bottom.transition_x:.3f} ({xb:.3f}) | {'yes' if r.converged else 'NO'} | "
                      f"{r.iterations} | {point.angle_error:+.4f} | {wall:.1f} |", flush=True)
                for surface, layer in (("top", top), ("bottom", bottom)):
                    b = ref_bubbles.get((designation, re, alpha, surface))
                    if b is None:
                        continue
                    bubble_rows.append({
                        "airfoil": f"NACA {designation}", "Re": f"{re:.0f}", "alpha": f"{alpha:g}", "surface": surface,
                        "converged": r.converged,
                        "separation_x": layer.laminar_separation_x, "separation_x_xfoil": number(b["bubble_start_x"]),
                        "reattachment_x": layer.reattachment_x, "reattachment_x_xfoil": number(b["bubble_end_x"]),
                        "transition_x": layer.transition_x, "transition_x_xfoil": float(b["xtr"])})
    summary(rows)
    write_rows(rows)
    if bubble_rows:
        bubble_table(bubble_rows)
    plot(rows)


def summary(rows) -> None:
    ok = [row for row in rows if row[10]]
    if ok:
        errors = np.abs([row[5] for row in ok])
        dx = [abs(t - xt) for row in ok for t, xt in ((row[6], row[7]), (row[8], row[9])) if xt < 0.99]
        print(f"\n{len(ok)} of {len(rows)} converged; over them mean |CD error| {errors.mean():.1f} %, max "
              f"{errors.max():.1f} %; transition |dx| mean {np.mean(dx):.3f}, max {np.max(dx):.3f} chord, "
              f"{sum(d > 0.03 for d in dx)} of {len(dx)} beyond 0.03; {sum(row[11] for row in rows)} Newton iterations "
              f"in the final solutions")


def write_rows(rows) -> None:
    """Every case's CD, transition points, iterations and CL to all digits, for comparing two versions:
    validation/output/coupled_xfoil_rows.csv."""
    OUTPUT.mkdir(parents=True, exist_ok=True)
    with open(OUTPUT / "coupled_xfoil_rows.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["section", "Re", "alpha", "CD", "CD_xfoil", "error_pct", "xtr_top", "xtr_top_xfoil",
                         "xtr_bottom", "xtr_bottom_xfoil", "converged", "iterations", "CL"])
        writer.writerows([[repr(v) if isinstance(v, float) else v for v in row] for row in rows])


def fmt(v) -> str:
    return "-" if v is None else f"{v:.3f}"


def bubble_table(rows) -> None:
    """Print the bubble rows and write them to BUBBLE_TABLE."""
    print("\n| case | Re | alpha | surface | separation (XFOIL) | reattachment (XFOIL) | transition (XFOIL) |")
    print("|---|---|---|---|---|---|---|")
    for b in rows:
        print(f"| {b['airfoil']} | {float(b['Re']):.0e} | {b['alpha']} | {b['surface']} | "
              f"{fmt(b['separation_x'])} ({fmt(b['separation_x_xfoil'])}) | "
              f"{fmt(b['reattachment_x'])} ({fmt(b['reattachment_x_xfoil'])}) | "
              f"{fmt(b['transition_x'])} ({fmt(b['transition_x_xfoil'])}) |")
    with open(BUBBLE_TABLE, "w", newline="") as f:
        f.write("# validation/coupled_xfoil.py: laminar separation and reattachment x/c per surface, the coupled\n"
                "# solution against XFOIL 6.99 (validation/xfoil/bubbles.csv); empty: no bubble\n")
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        for b in rows:
            writer.writerow({k: ("" if v is None else (f"{v:.4f}" if isinstance(v, float) else v)) for k, v in b.items()})


def plot(rows) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    OUTPUT.mkdir(parents=True, exist_ok=True)
    groups = sorted({(row[0], row[1]) for row in rows})
    fig, axes = plt.subplots(1, len({g[0] for g in groups}), figsize=(11, 4.5), squeeze=False)
    for ax, designation in zip(axes[0], sorted({g[0] for g in groups})):
        for k, (s, re) in enumerate(g for g in groups if g[0] == designation):
            pts = [row for row in rows if row[0] == s and row[1] == re]
            colour = f"C{k}"
            ax.plot([p[2] for p in pts], [p[4] for p in pts], "o-", color=colour, label=f"XFOIL Re {re:.0e}")
            ax.plot([p[2] for p in pts], [p[3] for p in pts], "x--", color=colour, label=f"bladegen Re {re:.0e}")
            for p in pts:
                if not p[10]:
                    ax.plot(p[2], p[3], "s", mfc="none", color="k", ms=10)
        ax.set_title(f"NACA {designation}: drag coefficient (squares: not converged)", fontsize=9)
        ax.set_xlabel("alpha [deg]")
        ax.set_ylabel("CD")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(OUTPUT / "coupled_xfoil.png", dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    args = sys.argv[1:] + [None] * 4
    sections = (args[0] or "0012,4412").split(",")
    reynolds = [float(v) for v in (args[1] or "3e5,1e6,3e6").split(",")]
    alphas = [float(v) for v in (args[2] or "0,2,4,6").split(",")]
    angle = args[3] or "coupled"
    if angle not in ("coupled", "inviscid"):
        sys.exit(f"ANGLE={angle!r}: must be 'coupled' or 'inviscid'")
    main(sections, reynolds, alphas, angle)
