"""What the Euler solution and the coupled boundary layer hand each other (solver.interaction.euler_coupling).

Places. The coupled stations are the nodes of the panel contour (pressure trailing edge -> leading
edge -> suction trailing edge, solver.interaction.panelling); a point of the Euler mesh's blade
wall is placed on it by its arc length a: on each side, the fraction of the side's arc length
along the mesh's surface points (leading edge -> trailing edge) times the contour side's arc
length, from the leading edge (the side of the contour to its node at the mesh side's last point:
a closed trailing edge's sides run on past their last stations to the dead-air wedge's tip,
solver.interaction.panelling). Both polygons follow the same curve (their lengths differ by less
than 1e-4 of a side on A2). Each face takes the arcs of the side whose consecutive points it
joins: the trailing-edge point of a sharp blade is the last point of both sides, at arc 0 on
the pressure side and at the full contour length on the suction side.

Euler -> layer. The edge speed of a wall face is the isentropic speed of its wall pressure,
ue/u2 = (M/sqrt(1 + (g-1)/2 M^2))/q2 (solver.boundary_layer.edge), signed by the direction of the
flow in the face's cell along the contour; the contour nodes take the linear interpolation in a.
In the panel method's terms (V1 = 1 there) the node speed is V2 ue/u2, and gamma = -(signed
speed) (its sign convention, solver.interaction.layout). The wake's speed is the Euler velocity
at the wake nodes: inverse-distance weighting of the four nearest cell centres (the passage and
its periodic images one pitch up and down).

Layer -> Euler. The signed mass defect S(a) is +M on the suction side and -M on the pressure
side, 0 at the stagnation point, linear between the stations. With M = rho_e ue delta* (Euler
units), the mass flux into the fluid through a wall face from a1 to a2 (a2 > a1) is
(S(a2) - S(a1)) / L_face: d(rho_e ue delta*)/ds integrated over the face, so the faces of a side
inject exactly its trailing-edge M. With M = ue delta* (panel units) the same differences over
the contour panels are the source strengths sigma of the panel method (solver.interaction.layout).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from solver.boundary_layer.edge import EdgeGas
from solver.panel.geometry import Contour

from .layout import UPPER, WAKE, Layout, contour_arc

NEIGHBOURS = 4
"""Cell centres weighted for a wake node's Euler velocity."""


@dataclass(frozen=True, eq=False)
class WallPlaces:
    """The Euler blade faces on the contour: arcs of their two nodes (a_low < a_high), their mid arc,
    the unit tangent along the contour (complex), the face lengths and owner cells, and which faces
    lie on a surface (False: a face joining the two surfaces' last points at the trailing edge,
    the base of a blunt one; it takes no flux and gives no speed)."""

    low: np.ndarray
    high: np.ndarray
    middle: np.ndarray
    tangent: np.ndarray
    length: np.ndarray
    owner: np.ndarray
    on_surface: np.ndarray


def wall_places(mesh, blade_faces, contour: Contour) -> WallPlaces:
    """Place the mesh's blade faces (FaceMesh.boundaries['blade']) on the contour (module docstring)."""
    arc = contour_arc(contour.nodes)
    le = int(contour.suction[0])
    side_length = {}
    for name, side in (("suction", arc[le:]), ("pressure", arc[:le + 1])):  # to the node at the mesh side's end
        last = mesh.points[int(mesh.surface_nodes[name][-1])]
        nodes = contour.nodes[le:] if name == "suction" else contour.nodes[:le + 1]
        side_length[name] = abs(side[int(np.argmin(np.abs(nodes - (last[0] + 1j * last[1]))))] - arc[le])
    pair = np.full(blade_faces.nodes.shape, np.nan)
    for name, sign in (("pressure", -1.0), ("suction", 1.0)):   # each side's own arcs (they share the end points)
        ids = np.asarray(mesh.surface_nodes[name])
        along = contour_arc(mesh.points[ids, 0] + 1j * mesh.points[ids, 1])
        node_arc = np.full(mesh.points.shape[0], np.nan)
        node_arc[ids] = arc[le] + sign * along / along[-1] * side_length[name]
        position = np.full(mesh.points.shape[0], -1)
        position[ids] = np.arange(ids.size)
        ends = position[blade_faces.nodes]
        on = (ends >= 0).all(axis=1) & (np.abs(ends[:, 0] - ends[:, 1]) == 1)
        pair[on] = node_arc[blade_faces.nodes[on]]
    on_surface = ~np.isnan(pair).any(axis=1)
    base = blade_faces.nodes[~on_surface]
    ends = {int(mesh.surface_nodes["suction"][-1]), int(mesh.surface_nodes["pressure"][-1])}
    if not all(set(map(int, face)) == ends for face in base):
        raise ValueError("the mesh's blade faces are not all between consecutive surface points (surface_nodes)")
    pair[~on_surface] = arc[-1]
    swap = pair[:, 0] > pair[:, 1]
    ends = np.where(swap[:, None], blade_faces.nodes[:, ::-1], blade_faces.nodes)
    z = mesh.points[:, 0] + 1j * mesh.points[:, 1]
    direction = z[ends[:, 1]] - z[ends[:, 0]]
    low, high = pair.min(axis=1), pair.max(axis=1)
    return WallPlaces(low=low, high=high, middle=pair.mean(axis=1), tangent=direction / np.abs(direction),
                      length=blade_faces.length, owner=blade_faces.owner, on_surface=on_surface)


def contour_gamma(places: WallPlaces, wall_mach: np.ndarray, cell_velocity: np.ndarray, contour: Contour,
                  gas: EdgeGas, v2: float) -> np.ndarray:
    """gamma at the contour nodes from the Euler wall (module docstring); cell_velocity complex u + i v."""
    speed = gas.velocity_from_mach(wall_mach)
    along = (cell_velocity[places.owner] * np.conj(places.tangent)).real
    signed = np.where(along >= 0.0, speed, -speed)
    keep = np.flatnonzero(places.on_surface)
    order = keep[np.argsort(places.middle[keep])]
    return -v2 * np.interp(contour_arc(contour.nodes), places.middle[order], signed[order])


@dataclass(frozen=True, eq=False)
class WakeWeights:
    """The inverse-distance weights of the NEIGHBOURS nearest cell centres (module docstring) of
    fixed points: ``index`` (K, NEIGHBOURS) into the cells, ``weight`` (K, NEIGHBOURS) summing to 1."""

    index: np.ndarray
    weight: np.ndarray

    def velocity(self, velocity: np.ndarray) -> np.ndarray:
        """The Euler velocity (complex u + i v per cell) at the points."""
        return (self.weight * velocity[self.index]).sum(axis=1)


def wake_weights(points: np.ndarray, centres: np.ndarray, pitch: float) -> WakeWeights:
    """WakeWeights of ``points`` (complex) among the cell ``centres`` (C, 2) of the passage and its
    periodic images one ``pitch`` up and down (made once: the mesh and the wake line stay; the
    k-d tree of the 3 C images took 0.015-0.02 s CPU a query on A2 medium, measured under load)."""
    images = np.vstack([centres + [0.0, k * pitch] for k in (-1, 0, 1)])
    distance, index = cKDTree(images).query(np.c_[points.real, points.imag], k=NEIGHBOURS)
    weight = 1.0 / np.maximum(distance, 1e-12)
    return WakeWeights(index=index % centres.shape[0], weight=weight / weight.sum(axis=1, keepdims=True))


def signed_mass(layout: Layout, contour: Contour, mass: np.ndarray):
    """(arc, S): the signed mass defect at the contour's blade nodes and the stagnation point,
    sorted by arc (module docstring); ``mass`` per station of ``layout``."""
    arc = contour_arc(contour.nodes)
    blade = layout.branch != WAKE
    s = np.where(layout.branch[blade] == UPPER, 1.0, -1.0) * mass[blade]
    a = np.concatenate([arc[layout.node[blade]], [layout.s0]])
    s = np.concatenate([s, [0.0]])
    order = np.argsort(a)
    return a[order], s[order]


def panel_sources(layout: Layout, contour: Contour, mass: np.ndarray) -> np.ndarray:
    """sigma of the blade panels (n,) for the panel-unit mass defect ``mass`` (module docstring);
    the same as the layout's G m (solver.interaction.layout)."""
    arc = contour_arc(contour.nodes)
    a, s = signed_mass(layout, contour, mass)
    at_nodes = np.interp(arc, a, s)
    return np.diff(at_nodes) / np.diff(arc)


def face_mass_flux(places: WallPlaces, layout: Layout, contour: Contour, euler_mass: np.ndarray) -> np.ndarray:
    """Mass flux into the fluid through each Euler wall face (module docstring), for M = rho_e ue delta*
    per station in Euler units."""
    a, s = signed_mass(layout, contour, euler_mass)
    return (np.interp(places.high, a, s) - np.interp(places.low, a, s)) / places.length
