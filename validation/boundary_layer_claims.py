"""The paper's boundary-layer claims, measured: A1 against A2, and the quartic against the cubic
spline through the same nodes and end conditions (the paper's Figure-3 comparison).

    .venv/bin/python validation/boundary_layer_claims.py [euler|panel] [coarse|medium|fine]
    .venv/bin/python validation/boundary_layer_claims.py coupled [coarse|medium|fine]

The paper argues that a continuous slope of curvature (its quartic splines) is better for the
boundary layer than the slope-of-curvature corners a cubic spline has at its knots. Here each of
A1 and A2 is built twice: as designed (quartic) and with cubic splines through the same nodes,
end angles and end-segment lengths, the leading edge matched to the cubic at P1
(bladegen.cubic.build_cubic_blade). Each blade is solved by the inviscid solver (default: Euler,
medium mesh, exit Mach 0.8) and its boundary layers are marched at Re = 8e5 (axial chord,
isentropic exit state) and Tu = 1 % and 4 %, with the default methods (two-equation laminar,
Abu-Ghannam & Shaw transition with Mayle's short-bubble criterion, lag-entrainment), exactly as
`bladegen run` does with a [viscous] table. Printed and written to validation/output/
(boundary_layer_claims.json, .png): theta_te, transition x and kind, separation x (upstream of
the trailing-edge region; a separation inside it is listed apart, see bladegen.app.viscous.inputs) and
the profile loss Y per blade and Tu; the figure shows the curvature, the surface Mach number,
theta and H on both surfaces at Tu = 1 %.

``coupled``: the same claims with the coupled viscous-inviscid solution. The coupled method runs
on the panel method, which is in its range at low Mach number only, so both methods are taken at
isentropic exit Mach 0.3: the coupled panel answer and the one-way march on the Euler solution
(the panel method's one-way march is refused at its singular trailing-edge speed). Blades A1, A2
and A2_redesigned, each quartic (as designed) and cubic, at Re 8e5 and 3e6, Tu 1 %. Printed: Y
of both methods, suction transition, convergence, the cubic's Y over the quartic's, and the
ranking of A1, A2 and A2_redesigned per Re and method; written to
validation/output/boundary_layer_claims_coupled.json.
"""

import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from boundary_layer_common import OUTPUT, SPLINES, boundary_layer, inviscid

from bladegen.blade_pictures import COLOURS

BLADES = ("A1", "A2")
REYNOLDS = 8e5
TU = (1.0, 4.0)
SIDES = ("suction", "pressure")


def row(result) -> dict:
    """The figures of one blade at one Tu."""
    out = {"profile_loss": result.profile_loss, "converged": result.solution.converged,
           "warnings": list(result.warnings)}
    for side in SIDES:
        layer = result.surface(side)
        out[side] = {"theta_te": layer.theta_te, "delta_star_te": layer.delta_star_te,
                     "transition_x": layer.transition_x, "transition_kind": layer.transition_kind,
                     "transition_criterion": layer.transition_criterion,
                     "separation_x": result.separation_x(side), "reattachment_x": layer.reattachment_x,
                     "trailing_edge_separation_x": result.trailing_edge_separation_x(side)}
    return out


def _x(value) -> str:
    return "-" if value is None else f"{value:.3f}"


def print_table(table: dict, solver: str, level: str) -> None:
    kind = {None: "", "natural": " nat", "separation-induced": " sep"}
    print(f"Re = {REYNOLDS:.0e}, {solver} {level} mesh; x / b; separation: upstream of the trailing-edge region "
          f"[in it]; nat/sep: natural / separation-induced transition")
    head = (f"{'blade':<12}{'Tu':>4}{'th_te suc':>10}{'th_te pre':>10}{'x_tr suc':>11}{'x_tr pre':>11}"
            f"{'x_sep suc':>15}{'x_sep pre':>15}{'Y':>8}")
    print(head + "\n" + "-" * len(head))
    for (blade, tu), r in table.items():
        s, p = r["suction"], r["pressure"]
        sep = lambda d: f"{_x(d['separation_x'])} [{_x(d['trailing_edge_separation_x'])}]"
        print(f"{blade:<12}{tu:>4g}{s['theta_te']:>10.5f}{p['theta_te']:>10.5f}"
              f"{_x(s['transition_x']) + kind[s['transition_kind']]:>11}"
              f"{_x(p['transition_x']) + kind[p['transition_kind']]:>11}{sep(s):>15}{sep(p):>15}"
              f"{r['profile_loss']:>8.4f}{'' if r['converged'] else '  NOT CONVERGED'}")
        for warning in r["warnings"]:
            print(f"    warning: {warning}")


def plot(results: dict, solver: str, level: str, path) -> None:
    """Columns A1, A2; rows: curvature, surface Mach number, theta, H (Tu = 1 %); quartic solid,
    cubic dashed."""
    fig, axes = plt.subplots(4, 2, figsize=(12, 14), sharex=True)
    for column, blade in enumerate(BLADES):
        for spline, style in zip(SPLINES, ("-", "--")):
            _, run = inviscid(blade, solver, level, spline)
            result = results[(blade, spline, TU[0])]
            for surface in run.section.surfaces():
                colour = COLOURS[surface.name]
                label = f"{spline} {surface.name}"
                tau = surface.sample_parameters(400)
                tau = tau[tau >= 1.0]  # P1 to the trailing edge: the splines
                g = surface.geometry(tau)
                axes[0, column].plot(g["point"][:, 0], g["curvature"], style, color=colour, label=label)
                flow = run.solution.surfaces[surface.name]
                axes[1, column].plot(flow.x, flow.mach_is, style, color=colour, label=label)
                layer = result.surface(surface.name)
                axes[2, column].plot(layer.x, layer.theta, style, color=colour, label=label)
                axes[3, column].plot(layer.x, layer.H, style, color=colour, label=label)
                if layer.transition_x is not None:
                    axes[3, column].plot([layer.transition_x], [np.interp(layer.transition_x, layer.x, layer.H)],
                                         "^", color=colour, mfc="none" if spline == "cubic" else colour, ms=8)
        losses = ", ".join(f"{spline} Y = {results[(blade, spline, TU[0])].profile_loss:.4f}" for spline in SPLINES)
        axes[0, column].set_title(f"{blade}: quartic (solid) and cubic (dashed) through the same nodes", fontsize=10)
        axes[2, column].set_title(f"Re {REYNOLDS:.0e}, Tu {TU[0]:g} %: {losses}", fontsize=10)
        axes[0, column].set_ylim(-8.0, 2.0)
        axes[3, column].set_ylim(1.0, 4.5)
        axes[3, column].set_xlabel("x / b")
    for ax, label in zip(axes[:, 0], ("curvature C [1/b] (P1 to TE)", f"isentropic Mach ({solver} {level})",
                                      "momentum thickness theta / b", "shape factor H (triangles: transition)")):
        ax.set_ylabel(label)
    for ax in axes.ravel():
        ax.grid(alpha=0.3)
    axes[1, 0].legend(fontsize=8, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


COUPLED_BLADES = ("A1", "A2", "A2_redesigned")
COUPLED_REYNOLDS = (8e5, 3e6)
COUPLED_EXIT_MACH = 0.3
METHODS = (("one-way", "euler"), ("coupled", "panel"))
"""(method, solver): the one-way march on Euler's solution, the coupled panel solution."""


def coupled_claims(level: str) -> None:
    """The ``coupled`` mode (module docstring)."""
    rows = []
    for blade in COUPLED_BLADES:
        for spline in SPLINES:
            for reynolds in COUPLED_REYNOLDS:
                row = {"blade": blade, "spline": spline, "reynolds": reynolds}
                for method, solver in METHODS:
                    result = boundary_layer(blade, reynolds, TU[0], solver, level, spline,
                                            exit_mach=COUPLED_EXIT_MACH)
                    row[method] = {"profile_loss": result.profile_loss, "converged": result.converged,
                                   "method": result.method,
                                   "transition_x_suction": result.surface("suction").transition_x,
                                   "transition_x_pressure": result.surface("pressure").transition_x}
                rows.append(row)
                print(f"{blade} {spline} Re {reynolds:.0e}: " + ", ".join(
                    f"{m} Y {row[m]['profile_loss']:.4f}{'' if row[m]['converged'] else ' NOT CONVERGED'}"
                    for m, _ in METHODS), flush=True)
    print(f"\nexit Mach {COUPLED_EXIT_MACH}, Tu {TU[0]:g} %, {level} level; one-way: marched on the Euler solution; "
          f"coupled: panel method (! = not converged)")
    head = f"{'blade':<15}{'spline':<9}{'Re':>7}{'Y one-way':>11}{'Y coupled':>11}{'x_tr s 1-way':>14}{'x_tr s cpl':>12}"
    print(head + "\n" + "-" * len(head))
    for r in rows:
        mark = lambda m, r=r: "" if r[m]["converged"] else "!"
        print(f"{r['blade']:<15}{r['spline']:<9}{r['reynolds']:>7.0e}"
              f"{r['one-way']['profile_loss']:>10.4f}{mark('one-way'):1}{r['coupled']['profile_loss']:>10.4f}"
              f"{mark('coupled'):1}{_x(r['one-way']['transition_x_suction']):>14}"
              f"{_x(r['coupled']['transition_x_suction']):>12}")
    find = {(r["blade"], r["spline"], r["reynolds"]): r for r in rows}
    print("\ncubic Y over quartic Y - 1 [%]:")
    for blade in COUPLED_BLADES:
        for reynolds in COUPLED_REYNOLDS:
            q, c = find[(blade, "quartic", reynolds)], find[(blade, "cubic", reynolds)]
            flag = lambda m, q=q, c=c: "" if q[m]["converged"] and c[m]["converged"] else "!"
            print(f"  {blade:<15}Re {reynolds:.0e}: " + ", ".join(
                f"{m} {100 * (c[m]['profile_loss'] / q[m]['profile_loss'] - 1):+.1f}{flag(m)}" for m, _ in METHODS))
    print("\nranking of the quartic blades, lowest Y first:")
    for reynolds in COUPLED_REYNOLDS:
        for method, _ in METHODS:
            order = sorted(COUPLED_BLADES, key=lambda b: find[(b, "quartic", reynolds)][method]["profile_loss"])
            print(f"  Re {reynolds:.0e} {method:<8}: " + " < ".join(
                f"{b} {find[(b, 'quartic', reynolds)][method]['profile_loss']:.4f}"
                f"{'' if find[(b, 'quartic', reynolds)][method]['converged'] else '!'}" for b in order))
    OUTPUT.mkdir(parents=True, exist_ok=True)
    (OUTPUT / "boundary_layer_claims_coupled.json").write_text(json.dumps(
        {"level": level, "exit_mach": COUPLED_EXIT_MACH, "tu": TU[0], "rows": rows}, indent=1))


def main() -> None:
    if len(sys.argv) > 1 and sys.argv[1] == "coupled":
        coupled_claims(sys.argv[2] if len(sys.argv) > 2 else "medium")
        return
    solver = sys.argv[1] if len(sys.argv) > 1 else "euler"
    level = sys.argv[2] if len(sys.argv) > 2 else "medium"
    OUTPUT.mkdir(parents=True, exist_ok=True)
    results, table = {}, {}
    for blade in BLADES:
        for spline in SPLINES:
            _, run = inviscid(blade, solver, level, spline)
            s = run.solution.summary
            print(f"{blade} {spline}: {solver} {level}, converged {s.converged} ({s.reason}), exit angle "
                  f"{s.exit_flow_angle_deg:.2f} deg, {s.cells} cells")
            for tu in TU:
                results[(blade, spline, tu)] = result = boundary_layer(blade, REYNOLDS, tu, solver, level, spline)
                table[(f"{blade} {spline}", tu)] = row(result)
    print_table(table, solver, level)
    plot(results, solver, level, OUTPUT / "boundary_layer_claims.png")
    (OUTPUT / "boundary_layer_claims.json").write_text(json.dumps(
        {"solver": solver, "level": level, "reynolds": REYNOLDS,
         "rows": [{"blade": blade, "tu": tu, **r} for (blade, tu), r in table.items()]}, indent=1))


if __name__ == "__main__":
    main()
