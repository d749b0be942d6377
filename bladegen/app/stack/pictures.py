"""Pictures of a stacked blade: the blade in 3D with its sections and stacking line, and the
spanwise distributions of its inputs and figures."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from bladegen.blade_pictures import COLOURS

SPANWISE = (("exit_angle", "exit angle alpha2 [deg]"), ("stagger", "stagger [deg]"),
            ("pitch", "pitch S/b [-]"), ("throat", "throat o/b [-]"),
            ("lift_coefficient", "Zweifel CL [-]"), ("max_thickness", "max thickness / b [-]"))


def plot_blade3d(points: list[dict[str, np.ndarray]], anchors: np.ndarray, spec, path) -> None:
    """The sections (suction red, pressure blue), spanwise lines through equal fractions of the
    surfaces' points, and the stacking line through the sections' stacking points."""
    fig = plt.figure(figsize=(8, 7))
    ax = fig.add_subplot(projection="3d")
    for name in ("suction", "pressure"):
        stack = np.array([p[name] for p in points])  # (sections, points, 3)
        for p in stack:
            ax.plot(*p.T, color=COLOURS[name], lw=0.9)
        for j in np.linspace(0, stack.shape[1] - 1, 13).astype(int):
            ax.plot(*stack[:, j].T, color="0.55", lw=0.5)
    ax.plot(*anchors.T, "k--o", ms=3, lw=1.2, label=f"stacking line ({spec.stacking.replace('_', ' ')})")
    everything = np.vstack([p[n] for p in points for n in p])
    centre, half = everything.mean(axis=0), 0.5 * np.ptp(everything, axis=0).max()
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    unit = spec.unit
    ax.set_xlabel(f"x (axial) [{unit}]")
    ax.set_ylabel(f"y [{unit}]")
    ax.set_zlabel(f"z [{unit}]" + (" (radial at theta = 0)" if spec.annulus else " (span)"))
    row = (f"annulus r = {spec.annulus.hub_radius:g}..{spec.annulus.tip_radius:g} {unit}, "
           f"{spec.annulus.blade_count} blades" if spec.annulus else f"linear cascade, span {spec.height:g} {unit}")
    ax.set_title(f"{spec.name}: {len(points)} sections, {row}")
    ax.view_init(elev=22, azim=-60)
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_spanwise(rows: list[dict], spec, path) -> None:
    """Inputs and figures against the span fraction; the given sections as filled markers, and the
    number of failed checks of every section."""
    span = np.array([r["span"] for r in rows])
    given = np.array([r["given"] for r in rows])
    fig, axes = plt.subplots(2, 4, figsize=(13, 6), sharex=True)
    panels = list(SPANWISE) + [("failed", "failed paper checks [-]")]
    for ax, (key, label) in zip(axes.ravel(), panels):
        values = np.array([len(r["failed_checks"]) if key == "failed" else r[key] for r in rows], dtype=float)
        ax.plot(span, values, "-", color="0.4", lw=1)
        ax.plot(span[given], values[given], "o", color="tab:red", ms=6, label="given section")
        ax.plot(span[~given], values[~given], ".", color="0.2", ms=5, label="interpolated")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes.ravel()[0].legend(fontsize=8)
    last = axes.ravel()[-1]
    last.axis("off")
    last.text(0.0, 1.0, "\n".join(f"span {r['span']:.3g}: " + (", ".join(c.replace("_", " ") for c in r["failed_checks"])
                                                               or "all checks pass") for r in rows if r["given"]),
              va="top", fontsize=7, wrap=True, transform=last.transAxes)
    for ax in axes[1]:
        ax.set_xlabel("span fraction (hub 0, tip 1)")
    fig.suptitle(f"{spec.name}: spanwise inputs and figures")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
