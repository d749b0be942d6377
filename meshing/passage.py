"""Blade-passage domain: the blade polygon and the periodic boundaries around it.

Frame: axial chord b = 1, x axial (flow left to right), y tangential, angles in degrees from
the x axis, counter-clockwise positive. The blade above is this blade translated by (0, +S).

The lower periodic boundary is y_l(x) = y_m(x) - S/2 with the mid-passage line

    y_m(x) = y_LE + tan(alpha1) (x - x_LE)                          x <= x_LE
    y_m(x) = w_in L_in + w_out L_out + (1 - w_in - w_out) c(x)      x_LE <= x <= x_TE
    y_m(x) = y_TE + tan(alpha2) (x - x_TE)                          x >= x_TE

where c(x) = (y_s(x) + y_p(x)) / 2 is the mean camber line (suction and pressure y at the same
x), L_in, L_out the inlet and exit lines, and w_in = 1 - q((x - x_LE) / h),
w_out = q((x - x_TE + h) / h) quintic smoothsteps q(t) = 6t^5 - 15t^4 + 10t^3 over a quarter
chord h: y_m is C2 and equals the camber line in the middle of the blade. The upper boundary
is y_l + S.
"""

from dataclasses import dataclass

import numpy as np

from bladegen.angles import normalise_angle
from bladegen.polygons import signed_area
from meshing.errors import MeshingError
from meshing.sizing import TrailingEdgeRegion
from meshing.geometry import (
    crossing_segments,
    point_polyline_distance,
    self_crossings,
)

MAX_FLOW_ANGLE = 80.0  # deg; the periodic lines must stay graphs y(x)
DOMAIN_LENGTHS = (0.25, 10.0)
"""Allowed inlet and outlet distances upstream and downstream of the blade [axial chords]."""
MIN_MESH_POINTS = 3
"""Fewest points per surface (leading edge to trailing edge) the passage can be built on."""
BLEND_FRACTION = 0.25  # of the axial chord, for the smooth joins at LE and TE
SAMPLES_PER_CHORD = 100  # density of the periodic-line points (spline nodes in gmsh)


def _flow_angle(name, value):
    """A flow angle [deg] normalised to (-180, 180] (bladegen.angles), within MAX_FLOW_ANGLE."""
    value = float(value)
    if not np.isfinite(value):
        raise MeshingError(f"{name} = {value}: must be a finite angle in degrees")
    wrapped = normalise_angle(value)
    if abs(wrapped) >= MAX_FLOW_ANGLE:
        raise MeshingError(f"{name} = {value} deg (normalised {wrapped}): |angle| must be below "
                           f"{MAX_FLOW_ANGLE} deg so the periodic boundary is a graph y(x)")
    return wrapped


def _surface(name, points):
    arr = np.asarray(points, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise MeshingError(f"{name}: expected an (n, 2) array of points, got shape {arr.shape}")
    if len(arr) < MIN_MESH_POINTS:
        raise MeshingError(f"{name}: {len(arr)} points, need at least {MIN_MESH_POINTS} (LE to TE)")
    if not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(arr))[0]
        raise MeshingError(f"{name}: non-finite coordinate {arr[tuple(bad)]} at point {bad[0]}")
    steps = np.hypot(*np.diff(arr, axis=0).T)
    if np.any(steps == 0.0):
        raise MeshingError(f"{name}: repeated point at index {int(np.argmin(steps)) + 1}; "
                           "consecutive points must differ")
    return arr


@dataclass(frozen=True)
class PassageSpec:
    """What the mesher needs to know about one cascade passage (validated on construction)."""

    suction: np.ndarray
    """(N, 2) suction (upper) surface points, leading edge to trailing edge [b]."""
    pressure: np.ndarray
    """(M, 2) pressure (lower) surface points, leading edge to trailing edge [b]."""
    pitch: float
    """Blade spacing S in y [b]."""
    inlet_angle: float
    """Inlet flow angle alpha1 [deg]; normalised to (-180, 180]."""
    exit_angle: float
    """Exit flow angle alpha2 [deg]; normalised to (-180, 180]."""
    upstream: float = 1.0
    """Distance of the inlet line upstream of the leading edge [b]; DOMAIN_LENGTHS axial chords."""
    downstream: float = 1.5
    """Distance of the outlet line downstream of the trailing edge [b]; DOMAIN_LENGTHS axial chords."""
    trailing_edge: TrailingEdgeRegion | None = None
    """A fixed refinement region behind the trailing edge (transonic exits), or None."""

    def __post_init__(self):
        suction = _surface("suction", self.suction)
        pressure = _surface("pressure", self.pressure)
        scale = max(np.ptp(suction[:, 0]), np.ptp(pressure[:, 0]), 1.0)
        if np.max(np.abs(suction[0] - pressure[0])) > 1e-12 * scale:
            raise MeshingError(f"suction[0] = {suction[0]} and pressure[0] = {pressure[0]}: both "
                               "surfaces must start at the same leading-edge point")
        for name in ("pitch", "upstream", "downstream"):
            value = float(getattr(self, name))
            if not (np.isfinite(value) and value > 0.0):
                raise MeshingError(f"{name} = {value}: must be a positive length (axial chords)")
            object.__setattr__(self, name, value)
        chord = max(suction[:, 0].max(), pressure[:, 0].max()) - suction[0, 0]
        lo, hi = DOMAIN_LENGTHS
        for name in ("upstream", "downstream"):
            ratio = getattr(self, name) / chord
            if not lo <= ratio <= hi:
                raise MeshingError(f"{name} = {getattr(self, name):.6g}: {ratio:.6g} axial chords "
                                   f"({chord:.6g}); allowed {lo:g} to {hi:g} axial chords")
        object.__setattr__(self, "suction", suction)
        object.__setattr__(self, "pressure", pressure)
        object.__setattr__(self, "inlet_angle", _flow_angle("inlet_angle", self.inlet_angle))
        object.__setattr__(self, "exit_angle", _flow_angle("exit_angle", self.exit_angle))

    @property
    def point_trailing_edge(self):
        """True if both surfaces end at the same point (no trailing-edge segment)."""
        gap = np.max(np.abs(self.suction[-1] - self.pressure[-1]))
        return gap <= 1e-12 * max(np.ptp(self.suction[:, 0]), 1.0)


@dataclass(frozen=True)
class PassageDomain:
    """The meshed region: outside the blade polygon, between the periodic lines."""

    blade: np.ndarray
    """(B, 2) blade polygon, clockwise: suction LE -> TE, then pressure TE -> LE (not repeated)."""
    n_suction: int
    """The first n_suction polygon points are the suction surface (LE and TE included)."""
    lower: np.ndarray
    """(K, 2) lower periodic line, inlet to outlet, x increasing; the upper is lower + (0, S)."""
    pitch: float
    """Blade spacing S [b]."""

    @property
    def upper(self):
        return self.lower + np.array([0.0, self.pitch])

    @property
    def blade_area(self):
        """Area enclosed by the blade polygon [b^2]."""
        return -signed_area(self.blade)


def blade_polygon(spec):
    """Closed clockwise blade polygon: suction LE..TE, then pressure from TE (or its last point) to LE."""
    back = spec.pressure[-2:0:-1] if spec.point_trailing_edge else spec.pressure[:0:-1]
    return np.concatenate([spec.suction, back])


def _monotone_tail(name, surface):
    """The points of `surface` from its leftmost point on that set a new largest x.

    The camber line only needs y(x) of each surface; points where a surface turns back in x (a
    rounded trailing edge that bulges past its last point, say) are left out of it. The
    periodic lines built from it are checked for clearance from the blades afterwards.
    """
    tail = surface[int(np.argmin(surface[:, 0])):]
    keep = np.concatenate([[True], tail[1:, 0] > np.maximum.accumulate(tail[:-1, 0])])
    if np.count_nonzero(keep) < 2:
        raise MeshingError(f"{name}: fewer than two points with increasing x; a surface must run "
                           f"downstream from the leading edge to the trailing edge")
    return tail[keep]


def _smoothstep(t):
    t = np.clip(t, 0.0, 1.0)
    return t**3 * (10.0 + t * (-15.0 + 6.0 * t))


def mid_passage_line(spec, x):
    """y_m(x) of the module docstring at the abscissae x (array) [b]."""
    suction = _monotone_tail("suction", spec.suction)
    pressure = _monotone_tail("pressure", spec.pressure)
    x_le, y_le = spec.suction[0]
    tail_ends = np.array([spec.suction[-1], spec.pressure[-1]])
    x_te, y_te = tail_ends[:, 0].max(), tail_ends[:, 1].mean()
    line_in = y_le + np.tan(np.radians(spec.inlet_angle)) * (x - x_le)
    line_out = y_te + np.tan(np.radians(spec.exit_angle)) * (x - x_te)
    camber = 0.5 * (np.interp(x, suction[:, 0], suction[:, 1])
                    + np.interp(x, pressure[:, 0], pressure[:, 1]))
    h = BLEND_FRACTION * (x_te - x_le)
    w_in = 1.0 - _smoothstep((x - x_le) / h)
    w_out = _smoothstep((x - x_te + h) / h)
    inside = w_in * line_in + w_out * line_out + (1.0 - w_in - w_out) * camber
    return np.where(x <= x_le, line_in, np.where(x >= x_te, line_out, inside))


def build_domain(spec, min_clearance=0.1):
    """Blade polygon and periodic lines of `spec`, checked for a sound passage.

    min_clearance: smallest allowed distance from a periodic line to any blade, as a fraction
    of the pitch. Raises MeshingError for a self-intersecting blade, a blade that overlaps its
    neighbour (pitch too small) or periodic lines that come closer than the clearance.
    """
    blade = blade_polygon(spec)
    crossings = self_crossings(blade)
    if len(crossings):
        i, j = crossings[0]
        raise MeshingError(f"blade contour intersects itself: edge at {blade[i]} crosses edge at "
                           f"{blade[j]} ({len(crossings)} crossings); check the surface points")
    shift = np.array([0.0, spec.pitch])
    ends = np.roll(blade, -1, axis=0)
    if crossing_segments(blade, ends, blade + shift, ends + shift).any():
        raise MeshingError(f"pitch = {spec.pitch}: the blade overlaps the blade above; "
                           "increase the pitch")
    x_le = spec.suction[0, 0]
    x_te = max(spec.suction[-1, 0], spec.pressure[-1, 0])
    x_in, x_out = x_le - spec.upstream, x_te + spec.downstream
    n = int(np.ceil(SAMPLES_PER_CHORD * (x_out - x_in))) + 1
    x = np.linspace(x_in, x_out, n)
    lower = np.stack([x, mid_passage_line(spec, x) - 0.5 * spec.pitch], axis=1)
    clearance = min_clearance * spec.pitch
    for name, blade_copy in (("this blade", blade), ("the blade below", blade - shift)):
        gap = point_polyline_distance(lower, blade_copy, closed=True)
        if gap.min() < clearance:
            where = lower[int(np.argmin(gap))]
            raise MeshingError(
                f"periodic boundary comes within {gap.min():.4g} of {name} near {where} "
                f"(clearance {clearance:.4g} = {min_clearance} x pitch {spec.pitch}); "
                "the pitch is too small or the flow angles do not match the blade")
    return PassageDomain(blade=blade, n_suction=len(spec.suction), lower=lower, pitch=spec.pitch)
