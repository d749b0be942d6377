"""Figures of a blade: the cascade, its curvature, and the cubic-versus-quartic comparison."""

from __future__ import annotations

import numpy as np
from matplotlib.patches import Polygon

from bladegen.pyplot import plt

from .cubic import cubic_through
from .section import BladeSection

COLOURS = {"suction": "tab:red", "pressure": "tab:blue"}


def _samples(surface, total: int = 1600) -> np.ndarray:
    """About `total` parameters along a surface, spread over its parts (knots included)."""
    return surface.sample_parameters(max(2, total // surface.parts))


def outline(blade) -> np.ndarray:
    """Closed contour: suction LE -> TE, then pressure TE -> LE."""
    suction = blade.suction.point(_samples(blade.suction))
    pressure = blade.pressure.point(_samples(blade.pressure))
    return np.vstack([suction, pressure[::-1]])


def plot_cascade(blade: BladeSection, path) -> None:
    """Three blades of the cascade with spline nodes (designed blades), throat circle and line, and
    the file's rounded trailing edge, dashed, where a closure replaces it."""
    contour = outline(blade)
    fig, ax = plt.subplots(figsize=(7, 8))
    for k in (-1, 0, 1):
        shifted = contour + np.array([0.0, k * blade.pitch])
        ax.add_patch(Polygon(shifted, closed=True, facecolor="0.85", edgecolor="none", zorder=1))
        ax.plot(shifted[:, 0], shifted[:, 1], color="0.2", lw=0.8, zorder=2)
    closure = blade.closure
    if closure is not None:
        for k in (-1, 0, 1):
            rounding = closure.rounding + np.array([0.0, k * blade.pitch])
            ax.plot(*rounding.T, color="tab:purple", lw=1.2, ls="--", zorder=3,
                    label=f"{closure.kind} trailing edge, closed over {closure.length_ratio:g} thicknesses" if k == 0 else None)
    for surface in blade.surfaces():
        if surface.spline_nodes is None:
            continue
        marker = "o" if surface.name == "suction" else "s"
        ax.plot(*surface.spline_nodes.T, marker, color=COLOURS[surface.name], ms=5, zorder=4,
                label=f"{surface.name} nodes P1..P{surface.spline_nodes.shape[0]}")
    throat = blade.throat
    angle = np.linspace(0.0, 2.0 * np.pi, 361)
    ax.plot(throat.centre[0] + throat.radius * np.cos(angle), throat.centre[1] + throat.radius * np.sin(angle),
            color="tab:green", lw=0.8, ls="--", zorder=3, label=f"throat circle, o = {throat.radius:.4f}")
    if throat.point is not None:
        ax.plot(*np.vstack([throat.centre, throat.point]).T, color="tab:green", lw=1.5, zorder=3, label="throat line")
    ax.set_aspect("equal")
    ax.set_xlabel("x / b (axial)")
    ax.set_ylabel("y / b (tangential)")
    stagger = f", stagger {blade.stagger:g} deg" if blade.stagger is not None else ""
    ax.set_title(f"Cascade {blade.name}: S/b = {blade.pitch:.4f}{stagger}")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.07), fontsize=8)  # below the axes: clear of the blades
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _robust_limits(values: np.ndarray, margin: float = 0.15) -> tuple[float, float]:
    lo, hi = np.nanmin(values), np.nanmax(values)
    pad = margin * max(hi - lo, 1e-12)
    return lo - pad, hi + pad


def plot_curvature(blade: BladeSection, path) -> None:
    """Curvature and slope of curvature dC/dx against x, both surfaces, the leading edge marked.

    The y ranges follow each surface beyond its nose (``nose_end``): the spline parts of a
    designed blade (the leading edge, dotted, runs off scale towards the nose, where |C| reaches
    2 / (delta^2 cos beta_c) and dC/dx is infinite), or a coordinate blade's surfaces beyond the
    first 10 % of the chord.
    """
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 8), sharex=True)
    scale_c, scale_dc = [], []
    for surface in blade.surfaces():
        tau = _samples(surface)
        g = surface.geometry(tau)
        x = g["point"][:, 0]
        colour = COLOURS[surface.name]
        main, nose = tau >= surface.nose_end, tau <= surface.nose_end
        nodes = surface.spline_nodes
        for ax, key, store in ((top, "curvature", scale_c), (bottom, "dcurvature_dx", scale_dc)):
            ax.plot(x[main], g[key][main], color=colour, label=f"{surface.name}")
            ax.plot(x[nose], g[key][nose], color=colour, ls=":", label=f"{surface.name} leading edge")
            store.append(g[key][main])
            if nodes is not None:
                ax.plot(nodes[:, 0], surface.geometry(np.arange(1.0, surface.parts + 1.0))[key], "o",
                        color=colour, ms=4)
                ax.axvline(nodes[0, 0], color=colour, lw=0.6, ls="--")
    top.set_ylim(*_robust_limits(np.concatenate(scale_c)))
    bottom.set_ylim(*_robust_limits(np.concatenate(scale_dc)))
    top.set_ylabel("curvature C [1/b]")
    bottom.set_ylabel("slope of curvature dC/dx [1/b^2]")
    bottom.set_xlabel("x / b")
    note = "dashed lines: P1, start of the splines; dots: nodes" if blade.suction.spline_nodes is not None else \
        "interpolated from the coordinate file; dotted: first 10 % of the chord"
    top.set_title(f"Blade {blade.name}: curvature ({note})", fontsize=10)
    for ax in (top, bottom):
        ax.axhline(0.0, color="0.5", lw=0.6)
        ax.grid(alpha=0.3)
    top.legend(fontsize=8, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _spline_curve_samples(curve, per_segment: int = 400):
    t = np.linspace(0.0, curve.segments, curve.segments * per_segment + 1)
    g = curve.geometry(t)
    return g["point"][:, 0], g["curvature"], g["dcurvature_dx"]


def plot_cubic_vs_quartic(blade: BladeSection, path) -> None:
    """Curvature and its slope of the quartic splines and of cubic splines through the same nodes."""
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex="col")
    for column, surface in enumerate(blade.surfaces()):
        curves = ((surface.spline, "quartic (C3)", "-"), (cubic_through(surface), "cubic (C2)", "--"))
        for curve, label, style in curves:
            x, c, dc = _spline_curve_samples(curve)
            axes[0, column].plot(x, c, style, label=label)
            axes[1, column].plot(x, dc, style, label=label)
        for row in (0, 1):
            for xk in surface.nodes[1:-1, 0]:
                axes[row, column].axvline(xk, color="0.6", lw=0.6, ls=":")
            axes[row, column].grid(alpha=0.3)
        axes[0, column].set_title(f"{blade.name} {surface.name} surface, P1 to P{surface.nodes.shape[0]} (dotted: knots)")
        axes[0, column].set_ylabel("curvature C [1/b]")
        axes[1, column].set_ylabel("dC/dx [1/b^2]")
        axes[1, column].set_xlabel("x / b")
        axes[0, column].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)

