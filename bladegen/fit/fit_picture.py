"""fit.png: the points over the fitted blade, the normal deviation along each surface, and the
curvature of the interpolated points against the fitted blade's."""

from __future__ import annotations

import textwrap

import numpy as np

from bladegen.blade_pictures import COLOURS
from bladegen.pyplot import plt

from .interpolation import PointCurve
from .model import SURFACES
from .result import FitResult

TITLE_WIDTH = 150  # characters a line of the figure's title (13 in wide at 11 pt)

SAMPLES_PER_PART = 400
NOSE = 0.05  # [b] the curvature panels' scale leaves out the nose, where |C| reaches 1 / (nose radius)


def _curvature_panel(ax, result: FitResult, name: str) -> None:
    surface = result.surfaces[name]
    tau = surface.sample_parameters(SAMPLES_PER_PART)
    g = surface.geometry(tau)
    s = surface.arc_length(tau)
    ax.plot(s, g["curvature"], color=COLOURS[name], lw=1.8, zorder=3, label="fitted blade (quartic splines)")
    data = PointCurve(result.points[name])
    t = np.linspace(0.0, data.t[-1], 20 * data.t.size)
    ax.plot(t, data.curvature(t), color="0.55", lw=0.5, zorder=1, label="interpolated points (quintic spline)")
    knots = surface.arc_length(np.arange(1.0, surface.parts + 1.0))
    ax.plot(knots, surface.geometry(np.arange(1.0, surface.parts + 1.0))["curvature"], "o", mfc="none",
            color=COLOURS[name], ms=5, zorder=4, label="nodes")
    away = g["point"][:, 0] > NOSE
    lo, hi = np.min(g["curvature"][away]), np.max(g["curvature"][away])
    pad = 0.3 * (hi - lo) + 0.5
    ax.set_ylim(lo - pad, hi + pad)
    ax.set_xlabel("arc length s from the leading edge [b] (points: chord length)")
    ax.set_ylabel("curvature C [1/b]")
    signs = result.surface(name).quality.slope_sign_changes
    verdict = "passes" if signs["fit"] <= 1 else "fails"
    ax.set_title(f"{name} surface curvature (scale set beyond x = {NOSE:g})\nslope-of-curvature sign changes after "
                 f"P1: points {signs['points']}, least squares {signs['plain_fit']}, fair fit {signs['fit']}\n"
                 f"(the paper: at most 1; {verdict})", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)


def plot_fit(result: FitResult, path, title: str = "") -> None:
    """Write fit.png for `result` to `path`."""
    fig, axes = plt.subplots(2, 2, figsize=(13, 9.5))
    ax = axes[0, 0]
    for name in SURFACES:
        surface = result.surfaces[name]
        ax.plot(*surface.point(surface.sample_parameters(SAMPLES_PER_PART)).T, color=COLOURS[name], lw=1.2,
                zorder=3, label=f"fitted {name} surface")
        ax.plot(*result.points[name].T, ".", color="0.2", ms=1.5, zorder=2,
                label="points fitted" if name == "suction" else None)
        if result.excluded[name].size:
            ax.plot(*result.excluded[name].T, "x", color="tab:purple", ms=4,
                    label="trailing-edge region (not fitted)" if name == "suction" else None)
        spline = result.surface(name)
        ax.plot(*spline.nodes.T, "o" if name == "suction" else "s", mfc="none", color=COLOURS[name], ms=6,
                zorder=4, label=f"{name} nodes P1..P{spline.nodes.shape[0]}")
    angle = np.linspace(0.0, 2.0 * np.pi, 361)
    centre = np.array(result.throat_centre)
    ax.plot(centre[0] + result.throat * np.cos(angle), centre[1] + result.throat * np.sin(angle), "--",
            color="tab:green", lw=0.8, label=f"throat circle, o = {result.throat:.5f}")
    ax.set_aspect("equal")
    ax.set_xlim(-0.1, 1.15)
    ax.set_ylim(min(np.min(p[:, 1]) for p in result.points.values()) - 0.1,
                max(np.max(p[:, 1]) for p in result.points.values()) + 0.1)
    ax.set_xlabel("x [b]")
    ax.set_ylabel("y [b]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="lower left")
    ax.set_title("points and the fitted blade", fontsize=9)

    ax = axes[0, 1]
    for name in SURFACES:
        surface = result.surfaces[name]
        feet = result.feet[name]
        s = surface.arc_length(feet.tau)
        q = result.surface(name).quality
        ax.plot(s, feet.distance, ".-", color=COLOURS[name], ms=3, lw=0.6,
                label=f"{name}: max {q.max_deviation:.2g}, RMS {q.rms_deviation:.2g}, "
                      f"{result.surface(name).nodes.shape[0]} nodes")
        worst = int(np.argmax(np.abs(feet.distance)))
        ax.plot(s[worst], feet.distance[worst], "o", mfc="none", color=COLOURS[name], ms=9)
    ax.axhline(result.tolerance, color="0.4", ls="--", lw=0.8, label=f"tolerance +-{result.tolerance:g}")
    ax.axhline(-result.tolerance, color="0.4", ls="--", lw=0.8)
    ax.set_xlabel("arc length s of the foot from the leading edge [b]")
    ax.set_ylabel("normal distance of the point from the fitted surface [b]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title("deviation along the surfaces (+ to the left walking LE -> TE)", fontsize=9)
    for ax, name in zip(axes[1], SURFACES):
        _curvature_panel(ax, result, name)
    # wrapped: a list of failed checks ran past both edges of the figure (the Mark II fit)
    fig.suptitle(textwrap.fill(title or "bladegen fit: quartic-spline blade fitted to the points", TITLE_WIDTH), fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
