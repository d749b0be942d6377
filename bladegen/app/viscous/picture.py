"""boundary_layer.png: theta, H and Cf against x on both surfaces, transition and separation
marked; mach_surface.png: the surface Mach number and p/p01 of the solution, with the coupled
(viscous) ones over them when the boundary layers are coupled to the flow.

The viscous surface Mach number is the isentropic one of the coupled edge velocity ue/u2
(solver.boundary_layer.edge.EdgeGas: q = (ue/u2) q2, Me^2 = q^2 / (1 - (g-1)/2 q^2)), and
p/p01 = (1 - (g-1)/2 q^2)^(g/(g-1)), from the same inlet total state as the inviscid solution.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from bladegen.blade_pictures import COLOURS
from bladegen.pyplot import plt
from solver.boundary_layer.edge import EdgeGas
from solver.interface import SURFACE_NAMES, SurfaceFlow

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


def viscous_mach(result: ViscousResult, name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(x/b, Me, p/p01) of one surface's coupled edge velocity (module docstring)."""
    layer, gas = result.surface(name), EdgeGas(result.conditions)
    msq, _ = gas.state(np.asarray(layer.ue_over_u2, dtype=float))
    ratio = (1.0 - gas.gm1h * (layer.ue_over_u2 * gas.q2) ** 2) ** (gas.gamma / (gas.gamma - 1.0))
    return np.asarray(layer.x), np.sqrt(msq), ratio



def mach_surface_curves(surfaces: Mapping[str, SurfaceFlow], origin=(0.0, 0.0), chord: float = 1.0,
                        viscous: ViscousResult | None = None) -> dict[str, tuple]:
    """The curves of mach_surface.png (solver.flow_pictures.plot_surface_mach): {label: (x/b, M, p/p01)}
    of both surfaces of the solution, x from the leading edge ``origin`` in axial chords
    ``chord``; with ``viscous`` (a coupled result) also those of its edge velocity."""
    curves = {}
    for name in SURFACE_NAMES:
        flow = surfaces[name]
        label = name if viscous is None else f"{name}, inviscid"
        curves[label] = ((np.asarray(flow.x) - origin[0]) / chord, flow.mach_is, flow.p_over_p01)
    if viscous is not None:
        for name in SURFACE_NAMES:
            curves[f"{name}, viscous (coupled)"] = viscous_mach(viscous, name)
    return curves


def mach_surface_title(case_name: str, solver_name: str, exit_mach: float, viscous: ViscousResult | None = None) -> str:
    title = f"{case_name}: {solver_name}, isentropic exit Mach {exit_mach:g}"
    if viscous is None:
        return title
    c = viscous.conditions
    return f"{title}\ncoupled boundary layers at Re = {c.reynolds:.3g}, Tu = {c.turbulence_intensity:g} %"
