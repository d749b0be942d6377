"""A2 boundary-layer sweep: Reynolds number 1e5..3e6 x turbulence intensity 0.5..6 %.

    .venv/bin/python validation/boundary_layer_sweep.py [euler|panel] [coarse|medium|fine]

On the inviscid solution of the run pipeline (bladegen.app.run.pipeline.evaluate, solved once), the
boundary layers as `bladegen run` computes them with a [viscous] table (bladegen.app.viscous.inputs).
Writes validation/output/boundary_layer_sweep.png (profile loss Y against Re per Tu; suction- and
pressure-side transition x against Tu per Re) and boundary_layer_sweep.json, and prints the
numbers. Default methods: two-equation laminar, Abu-Ghannam & Shaw transition, lag-entrainment.
A1 against A2, and the quartic against the cubic splines: boundary_layer_claims.py.
"""

import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from boundary_layer_common import OUTPUT, boundary_layer

from solver.boundary_layer import BoundaryLayerSettings

REYNOLDS = (1e5, 2e5, 4e5, 8e5, 1.5e6, 3e6)
TU = (0.5, 1.0, 2.0, 4.0, 6.0)


def _row(result):
    bl = result.solution
    return {"loss": bl.profile_loss.total_pressure_loss, "zeta": bl.profile_loss.entropy_loss,
            **{f"{side}_{key}": getattr(getattr(bl, side), key) for side in ("suction", "pressure")
               for key in ("transition_x", "transition_kind", "laminar_separation_x", "reattachment_x",
                           "turbulent_separation_x", "theta_te", "delta_star_te")},
            **{f"{side}_trailing_edge_separation_x": result.trailing_edge_separation_x(side)
               for side in ("suction", "pressure")},
            "converged": bl.converged}


def sweep(solver, level, settings):
    return {(re, tu): _row(boundary_layer("A2", re, tu, solver, level, settings=settings))
            for tu in TU for re in REYNOLDS}


def _fmt(v, spec=".3f"):
    return "  -  " if v is None else format(v, spec)


def plot(table, path):
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
    for tu in TU:
        ax1.loglog(REYNOLDS, [table[(re, tu)]["loss"] for re in REYNOLDS], "o-", label=f"Tu {tu:g} %")
    ax1.set_xlabel("Re (axial chord, isentropic exit)")
    ax1.set_ylabel("profile loss Y = (p01 - p02)/(p01 - p2)")
    ax1.set_title("A2 mixed-out profile loss")
    ax1.grid(True, which="both", alpha=0.3)
    ax1.legend()
    for re, style in ((2e5, "o"), (8e5, "s"), (3e6, "^")):
        for side, line in (("suction", "-"), ("pressure", "--")):
            xs = [table[(re, tu)][f"{side}_transition_x"] for tu in TU]
            ax2.plot(TU, [np.nan if x is None else x for x in xs], style + line, label=f"{side}, Re {re:.0e}")
    ax2.set_xlabel("turbulence intensity Tu [%]")
    ax2.set_ylabel("transition onset x / b")
    ax2.set_title("A2 transition onset (none: not plotted)")
    ax2.grid(True, alpha=0.3)
    ax2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    solver = sys.argv[1] if len(sys.argv) > 1 else "euler"
    level = sys.argv[2] if len(sys.argv) > 2 else "coarse"
    settings = BoundaryLayerSettings()
    OUTPUT.mkdir(parents=True, exist_ok=True)
    table = sweep(solver, level, settings)
    print(f"A2 ({solver} {level}), {settings.laminar} / {settings.transition} / {settings.turbulent}")
    print(f"{'Tu %':>5} {'Re':>8} {'Y':>8} {'zeta':>8} {'x_tr suc':>9} {'kind':>6} {'x_tr pre':>9} {'kind':>6} "
          f"{'lsep suc':>8} {'tsep suc':>8} {'th_te suc':>9} {'th_te pre':>9}")
    for (re, tu), r in table.items():
        kind = {None: "-", "natural": "nat", "separation-induced": "sep"}
        print(f"{tu:5.1f} {re:8.2g} {r['loss']:8.4f} {r['zeta']:8.4f} {_fmt(r['suction_transition_x']):>9} "
              f"{kind[r['suction_transition_kind']]:>6} {_fmt(r['pressure_transition_x']):>9} "
              f"{kind[r['pressure_transition_kind']]:>6} {_fmt(r['suction_laminar_separation_x']):>8} "
              f"{_fmt(r['suction_turbulent_separation_x']):>8} {r['suction_theta_te']:9.5f} "
              f"{r['pressure_theta_te']:9.5f}{'' if r['converged'] else '  NOT CONVERGED'}")
    plot(table, OUTPUT / "boundary_layer_sweep.png")
    (OUTPUT / "boundary_layer_sweep.json").write_text(json.dumps(
        {"sweep": [{"reynolds": re, "tu": tu, **r} for (re, tu), r in table.items()]}, indent=1))


if __name__ == "__main__":
    main()
