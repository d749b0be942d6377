"""Why a coupled transition point differs from XFOIL's: the e^N growth station by station against
XFOIL's boundary-layer dump (issue 21, the two pressure-side misses of NACA 4412).

    .venv/bin/python validation/transition_xfoil.py [POINTS] [SIDE]
    e.g. validation/transition_xfoil.py 4412:1e6:0,4412:3e6:2 bottom   (the default)

For each point it separates the three places a difference can come from:
1. the amplification model: N integrated with bladegen's envelope rate (XFOIL 6.99's default
   DAMPL, solver.boundary_layer.transition.en.envelope_rate) and interval rate (AXSET) on XFOIL's
   own dumped states (Hk = H at Mach 0, Re_theta = Re |ue| theta, xi): where it reaches N_crit
   against XFOIL's xtr. The same with DAMPL2 (amplification_rate), the variant XFOIL uses only
   after OPER DAMP (IDAMPV = 1);
2. the boundary-layer equations and stations: bladegen's coupled equations (solver.interaction:
   stations, closures, TRCHEK2-like transition) on XFOIL's edge speed, ue prescribed at every
   station (XFOIL's |ue| interpolated in xi, D = 0: no interaction), and the same with the
   trailing-edge stations' speed extrapolated from upstream as the coupled solution's was
   before XFOIL's trailing-edge condition (and the Euler coupling's is);
3. the edge speed: the coupled solution itself (validation/coupled_xfoil.coupled_point, the
   coupled vector-mean angle at alpha), and its lift coefficient against XFOIL's;
4. the trailing-edge station's speed (trailing_edge_speeds): bladegen's panel method and source
   influence D applied to XFOIL's own mass defect, with the panel method's node values, extrapolated
   from upstream (solver.interaction.layout.sharp_trailing_edge) and by XFOIL's sharp trailing-edge
   condition (the coupled solution's), on 81, 121 and 161 nodes a side, against XFOIL's viscous
   trailing-edge speed.
It prints the pressure-side (SIDE) table at XFOIL's stations (x, ue, Hk, Re_theta, the critical
Re_theta of the envelope, dN/dxi, N) for XFOIL's states and for the coupled solution's
(interpolated at XFOIL's x; its ue over V2, XFOIL's over V_inf: V2/V_m - 1 < 0.2 %), writes it to validation/output/transition_<point>.csv and plots N,
Hk and the ratio of the edge speeds against x (validation/output/transition_xfoil.png).
"""

import csv
import dataclasses
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "validation"))

import coupled_xfoil  # noqa: E402 - after sys.path.insert
from solver.boundary_layer import ViscousConditions  # noqa: E402 - after sys.path.insert
from solver.boundary_layer.edge import EdgeGas  # noqa: E402 - after sys.path.insert
from solver.boundary_layer.transition.en import (  # noqa: E402 - after sys.path.insert
    amplification_rate,
    critical_log_re_theta,
    envelope_rate,
    interval_rate,
)
from solver.interaction import InteractionSettings  # noqa: E402 - after sys.path.insert
from solver.interaction.influence import source_panels  # noqa: E402 - after sys.path.insert
from solver.interaction.isolated import mean_angle_flow  # noqa: E402 - after sys.path.insert
from solver.interaction.layout import (  # noqa: E402 - after sys.path.insert
    LOWER,
    UPPER,
    WAKE,
    build_layout,
    inviscid_stagnation,
    sharp_trailing_edge,
)
from solver.interaction.newton import Coupling, iterate  # noqa: E402 - after sys.path.insert
from solver.interaction.panelling import repanel  # noqa: E402 - after sys.path.insert
from solver.interaction.results import collect  # noqa: E402 - after sys.path.insert
from solver.interaction.solve import edge_speed_map, initial_iterate  # noqa: E402 - after sys.path.insert
from solver.panel.geometry import build_contour  # noqa: E402 - after sys.path.insert

N_CRIT = 9.0
OUTPUT = REPO / "validation" / "output"
BRANCH = {"top": UPPER, "bottom": LOWER}
SIDE = {"top": "suction", "bottom": "pressure"}
RATIO_FROM = 0.02
"""x from which the plot shows the ratio of the edge speeds (near the stagnation point both go to 0)."""


def dump(designation: str, reynolds: float, alpha: float) -> dict:
    """XFOIL's DUMP (validation/xfoil/bl) per surface: arrays xi, x, ue (|ue|/V_inf), theta, dstar, H."""
    name = f"naca{designation}_re{reynolds:.0e}_a{alpha:g}.csv".replace("e+0", "e")
    with open(coupled_xfoil.XFOIL / "bl" / name) as f:
        rows = list(csv.DictReader(f))
    out = {}
    for surface in ("top", "bottom", "wake"):
        r = [row for row in rows if row["surface"] == surface]
        out[surface] = {k: np.array([float(row[c]) for row in r]) for k, c in
                        (("xi", "xi"), ("x", "x"), ("ue", "ue_over_vinf"), ("theta", "theta"), ("dstar", "dstar"),
                         ("H", "H"))}
        out[surface]["ue"] = np.abs(out[surface]["ue"])
    return out


def amplification(xi, hk, theta, rt, rate_of=envelope_rate):
    """(dN/dxi at the stations, N): N_k = N_k-1 + A (xi_k - xi_k-1), A the AXSET interval rate of the
    end rates (the coupled solver's laminar amplification equation)."""
    rate = np.real(rate_of(hk, theta, rt))
    n = np.zeros(xi.size)
    for k in range(1, xi.size):
        n[k] = n[k - 1] + float(np.real(interval_rate(rate[k - 1], rate[k], n[k - 1], n[k - 1], theta[k - 1],
                                                      theta[k], N_CRIT))) * (xi[k] - xi[k - 1])
    return rate, n


def crossing_x(x, n) -> float | None:
    """x where N first reaches N_CRIT (linear in N between stations), None if it does not."""
    k = np.flatnonzero(n >= N_CRIT)
    if k.size == 0:
        return None
    k = int(k[0])
    return float(x[k - 1] + (N_CRIT - n[k - 1]) / (n[k] - n[k - 1]) * (x[k] - x[k - 1]))


def on_xfoil_edge_speed(designation: str, reynolds: float, alpha: float, xfoil: dict, trailing_edge: str = "xfoil"):
    """bladegen's coupled equations with XFOIL's edge speed prescribed (module docstring, 2): the
    coupled solution's layout with ue_inviscid = XFOIL's |ue| (over V1) and D = 0; trailing_edge
    "extrapolated": the trailing-edge stations' speed then extrapolated from upstream as the
    coupled solution did before (solver.interaction.layout.sharp_trailing_edge) instead of XFOIL's own.
    Returns the CoupledSolution; raises RuntimeError if Newton moved the stagnation point to another
    panel (the prescription would be lost)."""
    settings = InteractionSettings(n_crit=N_CRIT)
    upper, lower = coupled_xfoil.section(designation)
    flow = mean_angle_flow(upper, lower, alpha, coupled_xfoil.PITCH, settings.panel_points)
    conditions = ViscousConditions(reynolds=reynolds * flow.v2_over_vm, turbulence_intensity=0.07, exit_mach=0.01,
                                   pitch=coupled_xfoil.PITCH, exit_angle=flow.exit_angle)
    contour = build_contour(*repanel(upper, lower, settings.panel_points))
    panels = source_panels(contour, flow.inlet_angle, coupled_xfoil.PITCH, settings.wake_points)
    layout = build_layout(panels, contour, inviscid_stagnation(panels.gamma, contour))
    ue = np.zeros(layout.xi.size)
    for surface, branch in BRANCH.items():
        ids = np.flatnonzero(layout.branch == branch)
        ue[ids] = np.interp(layout.xi[ids], xfoil[surface]["xi"], xfoil[surface]["ue"])
    wake = np.flatnonzero(layout.branch == WAKE)
    ue[wake] = np.interp(layout.xi[wake] - layout.xi[wake[0]], xfoil["wake"]["xi"], xfoil["wake"]["ue"])
    if trailing_edge == "extrapolated":
        sharp_trailing_edge(ue, layout.trailing_edges)
    layout = dataclasses.replace(layout, ue_inviscid=ue / flow.v1_over_vm, influence=np.zeros_like(layout.influence))
    v2 = float(np.cos(np.radians(flow.inlet_angle)) / np.cos(np.radians(panels.exit_angle_deg)))
    te_gap = float(abs(contour.nodes[contour.suction[-1]] - contour.nodes[contour.pressure[-1]]))
    coupling = Coupling(panels, contour, layout, EdgeGas(conditions), N_CRIT, te_gap, edge_speed_map(conditions), v2)
    start = initial_iterate(coupling, coupling.set_xi(layout.xi.copy()), conditions.reynolds)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        report, xi, moved, it = iterate(coupling, start, settings.max_iterations, settings.tolerance)
        if moved is not coupling:
            raise RuntimeError("the stagnation point moved to another panel: XFOIL's edge speed is not prescribed")
        return collect(coupling, it, xi, report, conditions, panels, 0.0)


TE_PANEL_POINTS = (81, 121, 161)
"""Nodes per side at which trailing_edge_speeds is printed (81: the coupled solution's)."""


@dataclasses.dataclass(frozen=True)
class TrailingEdgeSpeed:
    """The trailing-edge station's speed over V_m of bladegen's panel method and source influence D
    with XFOIL's own mass defect m = ue delta* (interpolated in xi at bladegen's stations, the wake's
    too): inviscid (ue_inv), and with the displacement (ue_inv + D m), from the node values,
    extrapolated from upstream (the coupled solution before) and by XFOIL's sharp trailing-edge
    condition (the coupled solution's, solver.interaction.influence.trailing_edge_speed); XFOIL's
    viscous trailing-edge speed."""

    points: int
    inviscid_node: float
    viscous_node: float
    inviscid_extrapolated: float
    viscous_extrapolated: float
    inviscid_condition: float
    viscous_condition: float
    xfoil: float


def trailing_edge_speeds(designation: str, reynolds: float, alpha: float, xfoil: dict,
                         points: int) -> TrailingEdgeSpeed:
    """TrailingEdgeSpeed on ``points`` nodes a side (module docstring, 4)."""
    upper, lower = coupled_xfoil.section(designation)
    flow = mean_angle_flow(upper, lower, alpha, coupled_xfoil.PITCH, points)
    contour = build_contour(*repanel(upper, lower, points))
    panels = source_panels(contour, flow.inlet_angle, coupled_xfoil.PITCH, InteractionSettings().wake_points)
    s0 = inviscid_stagnation(panels.gamma, contour)
    values = []
    for treatment in ("node", "extrapolated", "condition"):
        layout = build_layout(panels, contour, s0, treatment)
        mass = np.zeros(layout.xi.size)
        for surface, branch in BRANCH.items():
            ids = np.flatnonzero(layout.branch == branch)
            mass[ids] = np.interp(layout.xi[ids], xfoil[surface]["xi"], xfoil[surface]["ue"] * xfoil[surface]["dstar"])
        wake = np.flatnonzero(layout.branch == WAKE)
        side = xfoil["wake"]
        mass[wake] = np.interp(layout.xi[wake] - layout.xi[wake[0]], side["xi"], side["ue"] * side["dstar"])
        te = layout.trailing_edges[1]
        ue_inv = layout.ue_inviscid[te] * flow.v1_over_vm
        values += [ue_inv, ue_inv + float(layout.influence[te] @ mass)]   # (V1/V_m) D (m V_m/V1)
    return TrailingEdgeSpeed(points, *values, float(xfoil["top"]["ue"][-1]))


def station_table(xfoil_side: dict, ours, reynolds: float) -> dict:
    """Columns at XFOIL's stations (module docstring): XFOIL's states (Re_theta on XFOIL's Re) and the
    coupled solution's laminar ones interpolated at XFOIL's x (NaN beyond its transition; N of each
    integrated on its own stations)."""
    hk_x, rt_x = xfoil_side["H"], reynolds * xfoil_side["ue"] * xfoil_side["theta"]
    rate_x, n_x = amplification(xfoil_side["xi"], hk_x, xfoil_side["theta"], rt_x)
    lam = np.asarray(ours.x) <= ours.transition_x
    hk_o, rt_o, th_o = np.real(ours.Hk), np.real(ours.re_theta), np.asarray(ours.theta)
    rate_o, n_o = amplification(np.asarray(ours.s), hk_o, th_o, rt_o)
    x = xfoil_side["x"]

    def at(v):
        return np.interp(x, ours.x[lam], np.asarray(v)[lam], right=np.nan)

    return {"x": x, "ue_xfoil": xfoil_side["ue"], "hk_xfoil": hk_x, "re_theta_xfoil": rt_x,
            "re_theta_crit_xfoil": 10.0 ** critical_log_re_theta(hk_x), "dn_dxi_xfoil": rate_x, "n_xfoil": n_x,
            "ue_ours": at(ours.ue_over_u2), "hk_ours": at(hk_o), "re_theta_ours": at(rt_o),
            "re_theta_crit_ours": 10.0 ** critical_log_re_theta(at(hk_o)), "dn_dxi_ours": at(rate_o),
            "n_ours": at(n_o)}


def main(points, surface: str) -> None:
    OUTPUT.mkdir(parents=True, exist_ok=True)
    ref = coupled_xfoil.polars()
    tables = []
    for designation, reynolds, alpha in points:
        xfoil = dump(designation, reynolds, alpha)
        side = xfoil[surface]
        x_ref = float(ref[(designation, reynolds, alpha)][f"xtr_{surface[:3]}"])
        rt = reynolds * side["ue"] * side["theta"]
        n_dampl = amplification(side["xi"], side["H"], side["theta"], rt)[1]
        n_dampl2 = amplification(side["xi"], side["H"], side["theta"], rt, amplification_rate)[1]
        exact = on_xfoil_edge_speed(designation, reynolds, alpha, xfoil)
        prescribed = getattr(exact.boundary_layers, SIDE[surface])
        extrapolated = on_xfoil_edge_speed(designation, reynolds, alpha, xfoil, "extrapolated")
        point = coupled_xfoil.coupled_point(designation, reynolds, alpha, InteractionSettings(n_crit=N_CRIT))
        coupled = getattr(point.solution.boundary_layers, SIDE[surface])
        print(f"NACA {designation} Re {reynolds:.0e} alpha {alpha:g}, {surface}: XFOIL xtr {x_ref:.4f}")
        print(f"  1. N on XFOIL's states reaches {N_CRIT:g} at x {crossing_x(side['x'], n_dampl):.4f} (DAMPL), "
              f"{crossing_x(side['x'], n_dampl2):.4f} (DAMPL2)")
        print(f"  2. bladegen's equations on XFOIL's edge speed: xtr {prescribed.transition_x:.4f}")
        for label, r in (("XFOIL's", exact), ("extrapolated", extrapolated)):
            te = r.boundary_layers
            print(f"     with the trailing-edge speed {label}: CD {r.drag_coefficient:.5f} (on V1: V1/V_m - 1 < 0.1 %), "
                  f"delta*_te upper {te.suction.delta_star_te:.3e}, lower {te.pressure.delta_star_te:.3e}")
        for te in (trailing_edge_speeds(designation, reynolds, alpha, xfoil, n) for n in TE_PANEL_POINTS):
            print(f"  4. trailing-edge speed over V_m on XFOIL's mass defect, {te.points} nodes a side: node values "
                  f"{te.inviscid_node:.4f} inviscid, {te.viscous_node:.4f} with D m; extrapolated {te.inviscid_extrapolated:.4f}"
                  f", {te.viscous_extrapolated:.4f}; XFOIL's condition {te.inviscid_condition:.4f}, "
                  f"{te.viscous_condition:.4f}; XFOIL's {te.xfoil:.4f}")
        print(f"  3. coupled: xtr {coupled.transition_x:.4f} ({'converged' if point.solution.converged else 'NOT converged'}"
              f"), CL {point.cl:.4f} against XFOIL's {float(ref[(designation, reynolds, alpha)]['CL']):.4f}")
        table = station_table(side, coupled, reynolds)
        end = np.searchsorted(table["x"], x_ref) + 2
        name = f"transition_{designation}_re{reynolds:.0e}_a{alpha:g}_{surface}.csv".replace("e+0", "e")
        with open(OUTPUT / name, "w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow(list(table))
            for k in range(end):
                writer.writerow([f"{table[c][k]:.6g}" for c in table])
        print("  x      | XFOIL: ue     Hk    Re_th  Re_th,c  dN/dxi      N | coupled: ue     Hk    Re_th  Re_th,c"
              "  dN/dxi      N")
        for k in range(0, end, max(1, end // 16)):
            print(f"  {table['x'][k]:.4f} | " + " ".join(
                f"{table[f'ue_{w}'][k]:.4f} {table[f'hk_{w}'][k]:6.3f} {table[f're_theta_{w}'][k]:7.1f} "
                f"{table[f're_theta_crit_{w}'][k]:7.1f} {table[f'dn_dxi_{w}'][k]:7.2f} {table[f'n_{w}'][k]:6.3f} |"
                for w in ("xfoil", "ours")))
        tables.append((f"NACA {designation} Re {reynolds:.0e} alpha {alpha:g}", table, x_ref, coupled.transition_x))
    plot(tables, surface)


def plot(tables, surface: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, len(tables), figsize=(5.5 * len(tables), 9), squeeze=False, sharex="col")
    for col, (title, t, x_ref, x_ours) in enumerate(tables):
        mask = t["x"] <= max(x_ref, x_ours) + 0.05
        for row, (key, label) in enumerate((("n", "N"), ("hk", "Hk"))):
            axes[row, col].plot(t["x"][mask], t[f"{key}_xfoil"][mask], "k-", label="XFOIL")
            axes[row, col].plot(t["x"][mask], t[f"{key}_ours"][mask], "C1--", label="bladegen coupled")
            axes[row, col].set_ylabel(label)
        away = mask & (t["x"] > RATIO_FROM)
        axes[2, col].plot(t["x"][away], 100.0 * (t["ue_ours"][away] / t["ue_xfoil"][away] - 1.0), "C1--")
        axes[2, col].set_ylabel(f"ue bladegen / ue XFOIL - 1 [%] (x > {RATIO_FROM:g})")
        for ax in axes[:, col]:
            ax.axvline(x_ref, color="k", lw=0.8, ls=":")
            ax.axvline(x_ours, color="C1", lw=0.8, ls=":")
            ax.grid(alpha=0.3)
        axes[0, col].axhline(N_CRIT, color="grey", lw=0.8)
        axes[0, col].set_title(f"{title}, {surface} side (dotted: transition)", fontsize=9)
        axes[0, col].legend(fontsize=8)
        axes[-1, col].set_xlabel("x / c")
    fig.tight_layout()
    fig.savefig(OUTPUT / "transition_xfoil.png", dpi=100)
    plt.close(fig)


if __name__ == "__main__":
    args = sys.argv[1:] + [None] * 2
    spec = args[0] or "4412:1e6:0,4412:3e6:2"
    points = [(d, float(r), float(a)) for d, r, a in (p.split(":") for p in spec.split(","))]
    main(points, args[1] or "bottom")
