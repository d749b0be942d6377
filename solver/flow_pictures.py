"""Plots of flow solutions (matplotlib, Agg): surface Mach number, Mach contours, convergence.

The surface distributions come split into the two surfaces (solver.interface.SurfaceFlow); the
contour plot fills the blades from the wall faces' outline.
"""

from __future__ import annotations

import numpy as np
from matplotlib.ticker import FuncFormatter, NullFormatter
from matplotlib.tri import Triangulation

from bladegen.polygons import signed_area
from bladegen.pyplot import plt
from solver.euler.output import cell_mach

MACH_STEP = 0.05


def plot_surface_mach(surfaces: dict, path, title: str | None = None) -> None:
    """Isentropic surface Mach number and p/p01 against x, one line per surface."""
    fig, (ax_m, ax_p) = plt.subplots(2, 1, figsize=(6.5, 7), sharex=True)
    for name, (x, mach, ratio) in surfaces.items():
        ax_m.plot(x, mach, label=name)
        ax_p.plot(x, ratio, label=name)
    ax_m.set_ylabel("isentropic Mach number M [-]")
    ax_p.set_ylabel("p / p01 [-]")
    ax_p.set_xlabel("x / b [-]")
    for ax in (ax_m, ax_p):
        ax.grid(alpha=0.3)
        ax.legend()
    if title:
        ax_m.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def _node_values(mesh, cells):
    """Area-weighted average of cell values at the nodes; periodic node copies share the mean."""
    points = np.asarray(mesh.points)
    pairs = np.asarray(mesh.periodic_pairs).reshape(-1, 2)
    canon = np.arange(len(points))
    canon[pairs[:, 1]] = pairs[:, 0]
    total = np.zeros(len(points))
    weight = np.zeros(len(points))
    for block, value in cells:
        area = np.abs(signed_area(points[block]))
        nodes = canon[block].ravel()
        np.add.at(total, nodes, np.repeat(area * value, block.shape[1]))
        np.add.at(weight, nodes, np.repeat(area, block.shape[1]))
    return (total / np.where(weight > 0, weight, 1.0))[canon]


def _blade_polygon(mesh, result):
    """Closed blade outline: upper-surface nodes by x, then lower-surface nodes back; the lower
    surface is moved by the whole number of pitches that brings it onto the upper one (a mesh
    may hold the two surfaces of one blade in different passages, e.g. thin plates)."""
    points = np.asarray(mesh.points)
    wall = result.wall
    upper = np.unique(wall.nodes[wall.normals[:, 1] < 0])
    lower = np.setdiff1d(np.unique(wall.nodes[wall.normals[:, 1] >= 0]), upper)
    upper_xy = points[upper[np.argsort(points[upper, 0])]]
    lower_xy = points[lower[np.argsort(points[lower, 0])[::-1]]].copy()
    lower_xy[:, 1] -= np.round((lower_xy[:, 1].mean() - upper_xy[:, 1].mean()) / mesh.pitch) * mesh.pitch
    return np.concatenate([upper_xy, lower_xy])


def plot_mach_contours(mesh, result, path, pitches: int = 2) -> None:
    """Mach number contours (steps of MACH_STEP) over ``pitches`` passages, blades filled; where
    the flow is supersonic, the sonic line M = 1 in white (a shock is where the contour lines
    bunch up downstream of it)."""
    tri = np.asarray(mesh.triangles).reshape(-1, 3)
    quad = np.asarray(mesh.quads).reshape(-1, 4)
    mach = cell_mach(result)
    nodes = _node_values(mesh, [(tri, mach[: len(tri)]), (quad, mach[len(tri):])])
    triangles = np.concatenate([tri, quad[:, [0, 1, 2]], quad[:, [0, 2, 3]]])
    levels = np.arange(0.0, mach.max() + MACH_STEP, MACH_STEP)
    fig, ax = plt.subplots(figsize=(7, 3.2 * pitches + 1))
    points = np.asarray(mesh.points)
    blade = _blade_polygon(mesh, result) if len(result.wall.nodes) else None
    for k in range(pitches):
        shifted = Triangulation(points[:, 0], points[:, 1] + k * mesh.pitch, triangles)
        filled = ax.tricontourf(shifted, nodes, levels=levels, cmap="viridis")
        ax.tricontour(shifted, nodes, levels=levels, colors="k", linewidths=0.3)
        if mach.max() > 1.0:
            ax.tricontour(shifted, nodes, levels=[1.0], colors="w", linewidths=1.2)
        if blade is not None:
            ax.fill(blade[:, 0], blade[:, 1] + k * mesh.pitch, color="0.6", ec="k", lw=0.6)
    sonic = ", white: M = 1" if mach.max() > 1.0 else ""
    fig.colorbar(filled, ax=ax, label=f"Mach number (contours every {MACH_STEP}{sonic})")
    ax.set_aspect("equal")
    ax.set_xlabel("x / b")
    ax.set_ylabel("y / b")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def plot_convergence(result, path) -> None:
    """Normalised density residual against iteration (decade labels as plain text: mathtext
    labels cost a tenth of a second to typeset)."""
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.semilogy(np.arange(len(result.residual_history)), result.residual_history, "o-", ms=3)
    ax.yaxis.set_major_formatter(FuncFormatter(lambda value, _: f"1e{round(np.log10(value)):d}"))
    ax.yaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("iteration")
    ax.set_ylabel("density residual (L2) / first [-]")
    status = "converged" if result.converged else "NOT converged"
    ax.set_title(f"{status}: {result.reason}", fontsize=9)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
