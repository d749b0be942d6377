"""boundary_layer.png: theta, H and Cf against x on both surfaces, transition and separation marked."""

from __future__ import annotations

import numpy as np

from bladegen.blade_pictures import COLOURS
from bladegen.pyplot import plt
from solver.interface import SURFACE_NAMES

from bladegen.app.viscous.inputs import ViscousResult

H_RANGE = (1.0, 4.5)
"""Shape-factor axis: laminar bubbles reach H of 10 and more, which would flatten the rest."""
CF_FROM = 0.05
"""The Cf axis is scaled on x > CF_FROM: Cf is unbounded towards the stagnation point."""


def _events(result: ViscousResult, name: str) -> list[tuple[float, str, str]]:
    """(x, marker, label) of the events on one surface."""
    layer = result.surface(name)
    events = []
    if layer.transition_x is not None:
        events.append((layer.transition_x, "^", f"{name} transition ({layer.transition_kind})"))
    if result.separation_x(name) is not None:
        events.append((result.separation_x(name), "x", f"{name} separation"))
    if layer.reattachment_x is not None:
        events.append((layer.reattachment_x, "v", f"{name} reattachment"))
    if result.trailing_edge_separation_x(name) is not None:
        events.append((result.trailing_edge_separation_x(name), "+", f"{name} separation in the TE region"))
    return events


def plot_boundary_layer(result: ViscousResult, path, title: str) -> None:
    """Three panels against x/b: theta, H, Cf; a vertical line at each event on every panel and
    its marker on the H panel; the trailing-edge region shaded."""
    fig, axes = plt.subplots(3, 1, figsize=(8, 10), sharex=True)
    quantities = (("theta", "momentum thickness theta / b"), ("H", "shape factor H = delta*/theta"),
                  ("cf", "skin friction Cf"))
    for name in SURFACE_NAMES:
        layer, colour = result.surface(name), COLOURS[name]
        for ax, (key, _) in zip(axes, quantities):
            ax.plot(layer.x, getattr(layer, key), color=colour, label=name if ax is axes[1] else None)
        for x, marker, label in _events(result, name):
            for ax in axes:
                ax.axvline(x, color=colour, lw=0.7, ls="--")
            axes[1].plot([x], [min(np.interp(x, layer.x, layer.H), H_RANGE[1])], marker, color=colour, ms=8, mew=2,
                         label=label)
    end = max(float(result.surface(n).x[-1]) for n in SURFACE_NAMES)
    for ax, (_, label) in zip(axes, quantities):
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.axvspan(min(result.trailing_edge_start.values()), end, color="0.85", zorder=0)
    axes[1].set_ylim(*H_RANGE)
    axes[2].axhline(0.0, color="0.4", lw=0.7)
    cf = np.concatenate([result.surface(n).cf[result.surface(n).x > CF_FROM] for n in SURFACE_NAMES])
    axes[2].set_ylim(min(-0.002, 1.2 * float(cf.min())), 1.2 * float(cf.max()))
    # one legend, where theta is still thin (upper left): the surfaces and the events of the H panel
    axes[0].legend(*axes[1].get_legend_handles_labels(), fontsize=8, ncol=2, loc="upper left",
                   title="shaded: trailing-edge region", title_fontsize=8)
    axes[2].set_xlabel("x / b (from the leading edge)")
    axes[0].set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
