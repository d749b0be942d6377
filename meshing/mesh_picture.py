"""Picture of a PassageMesh: two pitches, with leading- and trailing-edge close-ups (PNG).

Each set of edges is drawn as one polyline broken by NaN separators (one artist, one path), so a
mesh of 20k cells draws in a fraction of a second rather than as 100k separate segments.
"""

import numpy as np

from bladegen.pyplot import plt

_BOUNDARY_COLOURS = {"blade": "black", "inlet": "tab:green", "outlet": "tab:purple",
                     "periodic_lower": "tab:red", "periodic_upper": "tab:blue"}


def _unique_edges(mesh):
    edges = [np.stack([c, np.roll(c, -1, axis=1)], axis=2).reshape(-1, 2)
             for c in (mesh.triangles, mesh.quads) if len(c)]
    return np.unique(np.sort(np.concatenate(edges), axis=1), axis=0)


def _polyline(segments):
    """(E, 2, 2) segments as one (3E, 2) polyline, NaN rows between the segments."""
    gaps = np.full((segments.shape[0], 1, 2), np.nan)
    return np.concatenate([segments, gaps], axis=1).reshape(-1, 2)


def _draw(ax, mesh, edges, zoom_width=None, centre=None):
    """Cell edges of the passage and of its copy at +S, boundaries on top; a close-up (zoom_width
    about centre) draws only the edges that touch its window."""
    segments = mesh.points[edges]
    if zoom_width is not None:
        near = np.all(np.abs(segments - centre).min(axis=1) <= zoom_width, axis=-1)
        segments = segments[near]
    cells = _polyline(segments)
    boundaries = {name: _polyline(mesh.points[pairs]) for name, pairs in mesh.boundary_edges.items()}
    for copy, shade in ((0, "tab:blue"), (1, "tab:orange")):
        offset = np.array([0.0, copy * mesh.pitch])
        ax.plot(*(cells + offset).T, color=shade, lw=0.15 if zoom_width is None else 0.4)
        for name, line in boundaries.items():
            ax.plot(*(line + offset).T, color=_BOUNDARY_COLOURS[name], lw=1.0, label=name if copy == 0 else None)
    ax.set_aspect("equal")


def plot_mesh(mesh, path, title=None):
    """Write a PNG of `mesh` to `path`: two pitches on the left, LE and TE close-ups right."""
    edges = _unique_edges(mesh)
    blade = mesh.points[np.unique(mesh.boundary_edges["blade"])]
    le, te = blade[np.argmin(blade[:, 0])], blade[np.argmax(blade[:, 0])]
    fig = plt.figure(figsize=(12, 9))
    grid = fig.add_gridspec(2, 2, width_ratios=(1.2, 1))
    overview = fig.add_subplot(grid[:, 0])
    _draw(overview, mesh, edges)
    margin = 0.05
    lo = mesh.points.min(axis=0) - margin
    hi = mesh.points.max(axis=0) + np.array([margin, mesh.pitch + margin])
    overview.set_xlim(lo[0], hi[0])
    overview.set_ylim(lo[1], hi[1])
    overview.set_title(title or f"{len(mesh.triangles)} triangles, {len(mesh.quads)} quads, "
                       f"{len(mesh.points)} nodes (two pitches)")
    overview.legend(loc="lower left", fontsize=8)
    for row, (centre, name, half) in enumerate(((le, "leading edge", 0.04), (te, "trailing edge", 0.06))):
        ax = fig.add_subplot(grid[row, 1])
        _draw(ax, mesh, edges, zoom_width=half, centre=centre)
        ax.set_xlim(centre[0] - half, centre[0] + half)
        ax.set_ylim(centre[1] - half, centre[1] + half)
        ax.set_title(f"{name} close-up")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path
