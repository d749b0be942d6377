"""Make the README figures: the architecture, the conventions, and a generated cascade with its curvature.

Run: .venv/bin/python docs/make_figures.py
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from bladegen.app.case import load_case  # noqa: E402 - after sys.path.insert
from bladegen.app.run.pipeline import case_section  # noqa: E402 - after sys.path.insert
from bladegen.blade_pictures import outline, plot_cascade, plot_curvature  # noqa: E402 - after sys.path.insert


def arc(ax, centre, radius, start_deg, end_deg, text, colour):
    t = np.radians(np.linspace(start_deg, end_deg, 60))
    ax.plot(centre[0] + radius * np.cos(t), centre[1] + radius * np.sin(t), color=colour, lw=1.2)
    tip = np.radians(end_deg)
    ax.annotate("", xy=(centre[0] + radius * np.cos(tip), centre[1] + radius * np.sin(tip)),
                xytext=(centre[0] + radius * np.cos(tip - np.sign(end_deg - start_deg) * 0.12),
                        centre[1] + radius * np.sin(tip - np.sign(end_deg - start_deg) * 0.12)),
                arrowprops=dict(arrowstyle="->", color=colour))
    mid = np.radians(0.5 * (start_deg + end_deg))
    ax.text(centre[0] + 1.25 * radius * np.cos(mid), centre[1] + 1.25 * radius * np.sin(mid), text,
            color=colour, ha="center", va="center")


def conventions(path: Path) -> None:
    blade = case_section(load_case(REPO / "cases" / "A2"))
    contour = outline(blade)
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 6))
    for k in (0, 1):
        shifted = contour + np.array([0.0, k * blade.pitch])
        left.fill(shifted[:, 0], shifted[:, 1], color="0.85")
        left.plot(shifted[:, 0], shifted[:, 1], color="0.3", lw=0.8)
    origin = np.array([-0.5, -1.5])
    left.annotate("", xy=origin + (0.45, 0.0), xytext=origin, arrowprops=dict(arrowstyle="->"))
    left.text(origin[0] + 0.47, origin[1], "x (axial)", va="center")
    left.annotate("", xy=origin + (0.0, 0.45), xytext=origin, arrowprops=dict(arrowstyle="->"))
    left.text(origin[0], origin[1] + 0.5, "y (tangential)", ha="center")
    arc(left, origin, 0.25, 10.0, 80.0, "+", "k")
    # inlet flow
    left.annotate("", xy=(-0.08, 0.0), xytext=(-0.5, 0.0), arrowprops=dict(arrowstyle="->", color="tab:blue", lw=2))
    left.text(-0.5, 0.05, "inlet flow, alpha1 = 0", color="tab:blue")
    # exit flow at -60 degrees from x
    te = np.array([1.0, -1.0])
    direction = np.array([np.cos(np.radians(-60)), np.sin(np.radians(-60))])
    left.annotate("", xy=te + 0.5 * direction, xytext=te, arrowprops=dict(arrowstyle="->", color="tab:red", lw=2))
    left.plot([1.0, 1.45], [-1.0, -1.0], color="tab:red", ls=":", lw=1)
    arc(left, te, 0.3, 0.0, -60.0, "alpha2 = -60 deg\n(clockwise: negative)", "tab:red")
    # stagger
    left.plot([0, 1], [0, -1], color="tab:green", ls="--", lw=1)
    arc(left, np.zeros(2), 0.35, 0.0, -45.0, "stagger\n-45 deg", "tab:green")
    # pitch
    left.annotate("", xy=(1.0, -1.0 + blade.pitch), xytext=(1.0, -1.0),
                  arrowprops=dict(arrowstyle="<->", color="tab:purple"))
    left.text(1.03, -1.0 + 0.5 * blade.pitch, "pitch S", color="tab:purple")
    left.set_aspect("equal")
    left.set_xlim(-0.6, 1.8)
    left.set_ylim(-1.8, 1.35)
    left.set_title("Angles: degrees from the axial direction x, counter-clockwise positive")
    left.axis("off")
    # curvature sign along the direction of travel
    t = np.linspace(0, 1, 200)
    x = t
    y_ccw = 0.6 * t**2
    y_cw = 0.6 * (1 - (1 - t) ** 2) - 1.0
    right.plot(x, y_ccw, color="tab:blue", lw=2)
    right.annotate("", xy=(x[150], y_ccw[150]), xytext=(x[140], y_ccw[140]),
                   arrowprops=dict(arrowstyle="->", color="tab:blue", lw=2))
    right.text(0.05, 0.45, "turning left (counter-clockwise)\nalong the direction of travel: C > 0", color="tab:blue")
    right.plot(x, y_cw, color="tab:red", lw=2)
    right.annotate("", xy=(x[150], y_cw[150]), xytext=(x[140], y_cw[140]),
                   arrowprops=dict(arrowstyle="->", color="tab:red", lw=2))
    right.text(0.05, -0.15, "turning right (clockwise): C < 0", color="tab:red")
    right.text(0.0, -1.15,
               "Surfaces run from the leading edge to the trailing edge, so a turbine's\n"
               "convex suction surface has C < 0 and its concave pressure surface C < 0;\n"
               "the pressure side near the nose turns the other way (C > 0).\n"
               "C = (x'y'' - y'x'') / |r'|^3,   dC/ds = slope of curvature",
               fontsize=9, va="top")
    right.set_xlim(-0.1, 1.2)
    right.set_ylim(-1.8, 0.9)
    right.set_aspect("equal")
    right.axis("off")
    right.set_title("Signed curvature")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


STAGES = (
    ("case.toml", "the case directory", "file"),
    ("Case", "bladegen.app.case", "app"),
    ("BladeSpec", "bladegen.spec / parse", "geometry"),
    ("BladeSection", "bladegen.section_builder", "geometry"),
    ("SurfacePoints", "bladegen.points", "geometry"),
    ("PassageMesh", "meshing", "meshing"),
    ("FlowSolution", "solver.solvers[name]", "solver"),
    ("outputs", "bladegen.app.run\nand .review", "app"),
)
COLOURS = {"file": "0.9", "app": "#fde2c8", "geometry": "#cfe3f7", "meshing": "#d8f0d2", "solver": "#f3d3e6"}


def architecture(path: Path) -> None:
    """The data flow of `bladegen run`: one typed object per stage, in the package that owns it."""
    fig, ax = plt.subplots(figsize=(12, 2.9))
    width, gap = 1.25, 0.28
    for i, (name, owner, kind) in enumerate(STAGES):
        x = i * (width + gap)
        ax.add_patch(plt.Rectangle((x, 0.0), width, 1.0, facecolor=COLOURS[kind], edgecolor="0.3"))
        ax.text(x + width / 2, 0.66, name, ha="center", va="center", fontsize=10, weight="bold")
        ax.text(x + width / 2, 0.3, owner, ha="center", va="center", fontsize=7)
        if i:
            ax.annotate("", xy=(x, 0.5), xytext=(x - gap, 0.5), arrowprops=dict(arrowstyle="->", color="0.2"))
    for j, (kind, label) in enumerate((("app", "application (bladegen.app):\nknows all three"),
                                       ("geometry", "geometry library (bladegen):\nno meshes, no flow"),
                                       ("meshing", "meshing:\nreads surface points"),
                                       ("solver", "solver: arrays in,\nfound by name"))):
        ax.add_patch(plt.Rectangle((j * 3.0, -0.62), 0.25, 0.22, facecolor=COLOURS[kind], edgecolor="0.3"))
        ax.text(j * 3.0 + 0.33, -0.51, label, va="center", fontsize=8)
    ax.set_xlim(-0.1, len(STAGES) * (width + gap))
    ax.set_ylim(-0.75, 1.1)
    ax.axis("off")
    ax.set_title("bladegen run: case file -> blade section -> surface points -> passage mesh -> flow solution -> "
                 "outputs", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def curvature_ramp(path: Path) -> None:
    """B1_round_te's trailing edge: the designed surfaces with B (where the pressure side's curvature ramp
    starts, bladegen.trailing_edge.CurvatureRamp) and the joins, the arc, the flow's closure, and the
    curvature through the ramp and the joins against the arc length from each join."""
    blade = case_section(load_case(REPO / "cases" / "B1_round_te"))
    fig, (shape, curvature) = plt.subplots(1, 2, figsize=(12, 4.8), gridspec_kw={"width_ratios": [1, 1.6]})
    for surface, colour in zip(blade.designed, ("tab:red", "tab:blue")):
        m = surface.spline.segments
        tau = np.concatenate([np.linspace(m - 2.0, m - 1.0, 4000, endpoint=False), np.linspace(m - 1.0, m, 4000)])
        shape.plot(*surface.spline.point(np.linspace(m - 2.0, m, 800)).T, color=colour, lw=1.5,
                   label=f"{surface.name} spline")
        shape.plot(*surface.trailing_edge.derivatives(np.linspace(0.0, 1.0, 80), 0)[0].T, color=colour, lw=3,
                   alpha=0.4, label=f"{surface.name} half arc")
        shape.plot(*surface.nodes[-1], "o", color=colour, ms=5)
        if surface.nodes.shape[0] > blade.suction.nodes.shape[0]:  # a curvature ramp: B is a node
            shape.plot(*surface.nodes[-2], "s", color=colour, ms=6, mfc="none", label=f"{surface.name}: B")
        points = surface.spline.point(tau)
        s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
        s -= s[-1]  # arc length from the join
        curvature.plot(s, surface.spline.geometry(tau)["curvature"], color=colour, label=f"{surface.name}: C, designed")
        curvature.plot([0.0, 0.004], [surface.trailing_edge.join_curvature] * 2, color=colour, lw=3, alpha=0.4)
    closure = blade.closure
    shape.plot(*closure.separation.T, "kx", ms=8, label="closure starts (|C| = 5 % of the arc's)")
    for side in (blade.suction, blade.pressure):
        shape.plot(*side.trailing_edge.derivatives(np.linspace(0.0, 1.0, 60), 0)[0].T, "k--", lw=1)
    shape.plot([], [], "k--", lw=1, label="flow's closure wedge (2.5 t)")
    shape.set(xlim=(0.95, 1.03), ylim=(-0.62, -0.53), aspect="equal", xlabel="x / b", ylabel="y / b",
              title="B1_round_te: trailing edge, t = 0.02 b")
    shape.legend(fontsize=7, loc="upper right")
    curvature.axvline(0.0, color="grey", lw=0.8)
    curvature.set(xlim=(-0.0025, 0.001), xlabel="s - s(join) [b]", ylabel="curvature C [1/b]",
                  title="curvature through the pressure side's ramp (from B, 0.00035 b before J) and the joins")
    curvature.title.set_fontsize(10)
    curvature.grid(alpha=0.3)
    curvature.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    out = REPO / "docs"
    architecture(out / "architecture.png")
    conventions(out / "conventions.png")
    blade = case_section(load_case(REPO / "cases" / "A2"))
    plot_cascade(blade, out / "cascade_A2.png")
    plot_curvature(blade, out / "curvature_A2.png")
    curvature_ramp(out / "trailing_edge_B1_round_te.png")


if __name__ == "__main__":
    main()
