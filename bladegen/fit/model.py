"""The parameters of a fitted blade and the surfaces they build (paper eqs. 9-12, 20-21).

A surface is the leading-edge curve from the origin to P1 followed by the quartic spline through
P1..Pn (bladegen.surface.Surface). Its parameters:
- spline: nodes P1..Pn [b] (Pn the trailing-edge point, fixed by the data), start angle beta_1
  and end angle beta_r [deg], start curvature C(P1) [1/b]; on the suction surface node k is the
  throat node, placed by the throat solver (bladegen.throat) on the circle of radius o about
  P_TE,p + (0, S) with the spline perpendicular to the radius, so it is not free;
- leading edge, shared by both surfaces: the construction angle beta_c [deg] and the root
  thickness delta [b^(1/2)] (one beta_c for slope continuity at the origin, one delta for
  curvature continuity there: the nose curvature is 2 / (delta^2 cos beta_c) on either side,
  method.md); per side the construction parabola y = e1 w + e2 w^2, e1 = tan(beta_c) and, for
  a round nose, the coefficient nu of w^(3/2) in the thickness (bladegen.leading_edge; absent:
  the paper's thickness, nu = 0, not fitted) and, for a nose joined to the surfaces with a jump of
  curvature, the shoulder mu w^(5/2) / (w0 + w)^2 (mu and w0, fitted as ln w0 so that w0 stays
  positive; nu then not fitted but the circular nose's, LeadingEdgeParameters.circular_nu).

Only e2 of a construction point (Xc, Yc) is identifiable (any point of the parabola gives the
same blade); the fit reports the point at Xc = CONSTRUCTION_X, Yc = e1 Xc + e2 Xc^2, the
paper's Xc of all four Table-1 blades.

The free parameters are packed into one vector for the least-squares solver:
    [beta_c, delta, e2_s, e2_p, (nu_s, nu_p, with a round nose; or mu_s, mu_p, ln w0_s, ln w0_p, with a
     shoulder), suction free nodes (x, y)...,
     beta_1s, C_1s, beta_rs, pressure free nodes (x, y)..., beta_1p, C_1p, beta_rp].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from bladegen.analysis import ROUND_OFF_ZERO
from bladegen.leading_edge import LeadingEdgeSide
from bladegen.parse import SHOULDER_THICKNESS_RANGE, SHOULDER_WIDTH_RANGE, THREE_HALVES_RANGE
from bladegen.polycurve import PiecewiseCurve
from bladegen.quartic import fit_quartic
from bladegen.surface import Surface
from bladegen.errors import LeadingEdgeError, ThroatError
from bladegen.throat import place_throat_node, place_throat_node_on_arc
from bladegen.trailing_edge import TrailingEdgeArc, TrailingEdgeEllipse

CONSTRUCTION_X = 0.2
"""Xc [b] of the reported construction points (the paper's value in Table 1)."""

SURFACES = ("suction", "pressure")
MIN_SPEED_RATIO = 0.25
SIDE = {"suction": 1.0, "pressure": -1.0}
WIDTH_LIMITS = (1e-6, 0.1)
"""Bounds of w0 [b] as a fitted shoulder reads it: 1e-6 b (far below any point spacing) to 0.1 b,
the end of the case key's range (bladegen.parse.SHOULDER_WIDTH_RANGE)."""


@dataclass(frozen=True)
class ThroatCircle:
    """The throat circle: centre P_TE,p + (0, S) [b] and radius o [b]."""

    centre: np.ndarray
    radius: float


@dataclass(frozen=True)
class SplineParameters:
    """Quartic-spline inputs of one surface (paper eqs. 9-12)."""

    nodes: np.ndarray
    """(n, 2) nodes P1..Pn [b], the trailing-edge point last; the throat node as placed."""
    start_angle: float
    """beta_1 at P1 [deg]."""
    start_curvature: float
    """Signed curvature C(P1) [1/b]."""
    end_angle: float
    """beta_r at Pn [deg]."""
    throat_index: int | None = None
    """0-based index of the node on the throat circle (suction surface), or None."""

    @property
    def free_nodes(self) -> np.ndarray:
        """Indices of the nodes the fit moves: all but the trailing edge and the throat node."""
        n = self.nodes.shape[0]
        return np.array([i for i in range(n - 1) if i != self.throat_index], dtype=int)

    @property
    def size(self) -> int:
        """Number of free parameters."""
        return 2 * self.free_nodes.size + 3

    def key(self) -> bytes:
        """The values that determine the spline, for caching built splines."""
        return self.nodes.tobytes() + np.array([self.start_angle, self.start_curvature, self.end_angle]).tobytes()


@dataclass(frozen=True)
class LeadingEdgeParameters:
    """Leading-edge construction (paper eqs. 20-21), shared angle and root thickness."""

    construction_angle: float
    """beta_c [deg]."""
    root_thickness: float
    """delta [b^(1/2)], the coefficient of sqrt(w) in T(w), both sides."""
    e2: tuple[float, float]
    """Curvature coefficient e2 [1/b] of the suction and the pressure construction parabola."""
    three_halves: tuple[float, float] | None = None
    """nu [b^(-1/2)] of w^(3/2) in T(w), suction and pressure, fitted (a round nose); None: the
    paper's thickness (nu = 0), not fitted."""
    shoulder: tuple[float, float, float, float] | None = None
    """(mu_s, mu_p [b^(1/2)], ln w0_s, ln w0_p [w0 in b]) of the shoulder mu w^(5/2) / (w0 + w)^2 in T(w),
    fitted; nu is then not fitted but `circular_nu` (`three_halves` None); None: no shoulder."""
    held_nose: tuple[float, float] | None = None
    """(R [b], beta_c [deg]) of the points' nose circle (bladegen.fit.nose), held: the construction line
    through its centre and delta `held_root_thickness`, so that the leading-edge curve osculates the
    circle at the front (their slots of the vector are read from here, not from x); None: both fitted."""
    circle_widths: tuple[float | None, float | None] | None = None
    """wc [b] of the held circle's run on the suction and the pressure side (bladegen.leading_edge,
    bladegen.fit.nose.NoseCircle.run_widths; None: no run on that side), held; None: no runs."""
    e2_bound: float | None = None
    """[1/b] the largest |e2| of either side that builds a blade (a big nose, bladegen.fit.start._big_nose:
    with P1 inside the nose circle the misfit flattens towards e2 -> -infinity and the solves ran away there);
    beyond it `build_leading_edge` refuses, so the solves retreat from it; None: unbounded."""
    speed_ratio: float | None = None
    """[-] the least speed |r'(u)| over its chord of a last spline segment shorter than the one before it that
    builds a blade (`irregularity`'s short_ratio), for a big nose (bladegen.fit.start.BIG_NOSE_SPEED_RATIO); None:
    every segment MIN_SPEED_RATIO."""

    def circle_width(self, side: int) -> float | None:
        """wc [b] of side 0 (suction) or 1 (pressure); None without a run there."""
        return None if self.circle_widths is None else self.circle_widths[side]

    @property
    def free_size(self) -> int:
        """Parameters the fit moves: `size` less beta_c and delta where the nose is held."""
        return self.size - len(self.held_slots)

    @property
    def held_slots(self) -> tuple[int, ...]:
        """Indices in the vector (`vector`, first in the blade's) that no solve may move: beta_c and delta of
        a held nose, read from `held_nose` (`with_vector` ignores them, so their Jacobian columns are only the
        round-off of rebuilding the same blade; docs/fitting.md, "Why the A1 circle fit changed from run to run")."""
        return () if self.held_nose is None else (0, 1)

    @property
    def size(self) -> int:
        """Vector length: beta_c, delta, e2 of both sides and, with a round nose, nu of both, with a
        shoulder mu and ln w0 of both."""
        return 4 + (0 if self.three_halves is None else 2) + (0 if self.shoulder is None else 4)

    def nu(self, side: int) -> float:
        """nu of side 0 (suction) or 1 (pressure); 0 without a round nose, `circular_nu` with a shoulder."""
        if self.shoulder is not None:
            return self.circular_nu()
        return 0.0 if self.three_halves is None else self.three_halves[side]

    def circular_nu(self) -> float:
        """nu of a shouldered leading edge: the one that makes its nose a circle to O(w^(3/2)) on
        both sides (the shoulder is O(w^(5/2))): a circle of radius R on a straight construction line of
        slope e1 has the thickness sqrt(2 R v - v^2), v = w sqrt(1 + e1^2) the distance along the line,
        = delta sqrt(w) - (1 + e1^2) w^(3/2) / (2 delta) + O(w^(5/2)), delta = sqrt(2 R) (1 + e1^2)^(1/4)."""
        e1 = math.tan(math.radians(self.construction_angle))
        return -(1.0 + e1 * e1) / (2.0 * self.root_thickness)

    def mu(self, side: int) -> float:
        """The shoulder's mu [b^(1/2)] of side 0 (suction) or 1 (pressure); 0 without a shoulder."""
        return 0.0 if self.shoulder is None else self.shoulder[side]

    def w0(self, side: int) -> float:
        """The shoulder's width w0 [b] of side 0 or 1; 1 (unused) without a shoulder. exp(ln w0) is read
        within WIDTH_LIMITS (beyond them the solve sees no change, and w0 stays a number)."""
        if self.shoulder is None:
            return 1.0
        ln_width = min(max(self.shoulder[2 + side], math.log(WIDTH_LIMITS[0]) - 1.0), math.log(WIDTH_LIMITS[1]) + 1.0)
        return min(max(math.exp(ln_width), WIDTH_LIMITS[0]), WIDTH_LIMITS[1])

    def in_case_range(self) -> bool:
        """Whether nu (and the shoulder's mu, delta + mu and w0) of both sides lie in the case keys'
        ranges (bladegen.parse), so that the fitted case loads; True without a round nose."""
        return ((self.three_halves is None or all(nu in THREE_HALVES_RANGE for nu in self.three_halves))
                and (self.shoulder is None or all(
                    self.mu(side) in SHOULDER_THICKNESS_RANGE and self.root_thickness + self.mu(side) > 0.0
                    and self.w0(side) in SHOULDER_WIDTH_RANGE for side in (0, 1))))

    def round_nose(self) -> LeadingEdgeParameters:
        """These parameters with nu fitted (from 0 on both sides when it was not)."""
        return self if self.three_halves is not None else replace(self, three_halves=(0.0, 0.0))

    def with_shoulder(self, widths: tuple[float, float]) -> LeadingEdgeParameters:
        """These parameters with the shoulder fitted, from mu = 0 and `widths` w0 [b], and nu `circular_nu`."""
        return replace(self, three_halves=None, shoulder=(0.0, 0.0, *(math.log(w) for w in widths)))

    def with_held_nose(self, radius: float, angle: float, shoulder: tuple[float, float, float, float],
                       keep_x: tuple[float, float],
                       circle_widths: tuple[float | None, float | None] | None = None) -> LeadingEdgeParameters:
        """These parameters with the nose held to the circle of `radius` R [b] whose centre lies at
        `angle` beta_c [deg] from the origin, and the shoulder `shoulder` (the field's layout); e2 of
        each side moved so that its parabola keeps its height at `keep_x` [b] (suction, pressure: P1's x,
        so that P1 stays on its side of it), e2' = e2 + (e1 - e1') / x."""
        e1, held = (math.tan(math.radians(a)) for a in (self.construction_angle, angle))
        e2 = tuple(e + (e1 - held) / x for e, x in zip(self.e2, keep_x))
        return replace(self, construction_angle=angle, root_thickness=held_root_thickness(radius, angle), e2=e2,
                       three_halves=None, shoulder=shoulder, held_nose=(radius, angle), circle_widths=circle_widths)

    def vector(self) -> list[float]:
        """The leading-edge block of the parameter vector."""
        return [self.construction_angle, self.root_thickness, *self.e2, *(self.three_halves or ()), *(self.shoulder or ())]

    def with_vector(self, x: np.ndarray) -> LeadingEdgeParameters:
        """These parameters with the values of the leading-edge block x (the layout of `vector`)."""
        nu = None if self.three_halves is None else (float(x[4]), float(x[5]))
        shoulder = None if self.shoulder is None else tuple(float(v) for v in x[-4:])
        if self.held_nose is not None:
            return replace(self, e2=(float(x[2]), float(x[3])), shoulder=shoulder)
        return LeadingEdgeParameters(float(x[0]), float(x[1]), (float(x[2]), float(x[3])), nu, shoulder)

    def construction_point(self, side: int) -> tuple[float, float]:
        """(Xc, Yc) [b] at Xc = CONSTRUCTION_X of side 0 (suction) or 1 (pressure)."""
        e1 = np.tan(np.radians(self.construction_angle))
        return (CONSTRUCTION_X, float(e1 * CONSTRUCTION_X + self.e2[side] * CONSTRUCTION_X**2))


def held_root_thickness(radius: float, construction_angle: float) -> float:
    """delta [b^(1/2)] of the nose of radius R = `radius` [b] on a construction line at beta_c =
    `construction_angle` [deg]: R = delta^2 cos(beta_c) / 2 (bladegen.leading_edge), so
    delta = sqrt(2 R) (1 + e1^2)^(1/4), e1 = tan(beta_c)."""
    e1 = math.tan(math.radians(construction_angle))
    return math.sqrt(2.0 * radius) * (1.0 + e1 * e1) ** 0.25


@dataclass(frozen=True)
class BladeParameters:
    """Everything that defines the fitted blade besides the cascade."""

    leading_edge: LeadingEdgeParameters
    suction: SplineParameters
    pressure: SplineParameters

    def spline(self, name: str) -> SplineParameters:
        return self.suction if name == "suction" else self.pressure

    def with_spline(self, name: str, spline: SplineParameters) -> BladeParameters:
        return replace(self, **{name: spline})

    def with_leading_edge(self, leading_edge: LeadingEdgeParameters) -> BladeParameters:
        return replace(self, leading_edge=leading_edge)

    @property
    def sizes(self) -> tuple[int, int, int]:
        """Vector lengths of the leading edge, the suction and the pressure block."""
        return self.leading_edge.size, self.suction.size, self.pressure.size

    def vector(self) -> np.ndarray:
        parts = [self.leading_edge.vector()]
        for spline in (self.suction, self.pressure):
            parts.append(spline.nodes[spline.free_nodes].ravel())
            parts.append([spline.start_angle, spline.start_curvature, spline.end_angle])
        return np.concatenate([np.asarray(p, dtype=float) for p in parts])

    def block(self, name: str) -> np.ndarray:
        """Vector indices of the spline parameters of surface `name`."""
        n_le, n_s, n_p = self.sizes
        return np.arange(n_le, n_le + n_s) if name == "suction" else np.arange(n_le + n_s, n_le + n_s + n_p)

    def start_jet(self, name: str) -> np.ndarray:
        """Vector indices of P1's second coordinate (its offset from the surface, in the
        curvilinear coordinates of bladegen.fit.solve), beta_1 and C(P1) of surface `name`."""
        block = self.block(name)
        return np.array([block[1], block[-3], block[-2]])

    def node_slots(self) -> list[tuple[int, str, int]]:
        """(vector index of x, surface, node index) of every free node; its y follows x."""
        slots, offset = [], self.leading_edge.size
        for name in SURFACES:
            spline = self.spline(name)
            slots += [(offset + 2 * k, name, int(node)) for k, node in enumerate(spline.free_nodes)]
            offset += spline.size
        return slots

    def spline_with_vector(self, name: str, x: np.ndarray) -> SplineParameters:
        """The spline parameters of surface `name` of `with_vector(x)`, without the rest."""
        return _spline_with(self.spline(name), x[self.block(name)])

    def with_vector(self, x: np.ndarray) -> BladeParameters:
        """These parameters with the free ones taken from x (the layout of `vector`)."""
        n_le, n_s, _ = self.sizes
        le = self.leading_edge.with_vector(x[:n_le])
        return BladeParameters(le, _spline_with(self.suction, x[n_le:n_le + n_s]),
                               _spline_with(self.pressure, x[n_le + n_s:]))


def _spline_with(spline: SplineParameters, x: np.ndarray) -> SplineParameters:
    nodes = spline.nodes.copy()
    free = spline.free_nodes
    nodes[free] = x[:2 * free.size].reshape(-1, 2)
    start_angle, start_curvature, end_angle = (float(v) for v in x[2 * free.size:])
    return replace(spline, nodes=nodes, start_angle=start_angle, start_curvature=start_curvature,
                   end_angle=end_angle)


@dataclass(frozen=True)
class BuiltSpline:
    """A solved quartic spline with its parameters as placed."""

    parameters: SplineParameters
    """The spline parameters, the throat node on the throat circle."""
    coefficients: np.ndarray
    """(n-1, 5, 2) segment coefficients (bladegen.quartic)."""
    a_start: float
    """End-segment arc length A at P1 [b]."""
    a_end: float
    """End-segment arc length A at Pn [b]."""
    ramp: np.ndarray | None = None
    """(6, 2) a_k of the curvature ramp from the spline's end B to the join on a trailing-edge arc
    (bladegen.trailing_edge.CurvatureRamp), or None; ``coefficients`` are then the quartics P1..B."""
    arc: TrailingEdgeArc | None = None
    """The half arc of the trailing edge after Pn (bladegen.fit.model.ArcEnd), or None: a wedge."""

    def curve(self) -> tuple[np.ndarray, PiecewiseCurve]:
        """(nodes, curve) of the surface's spline part: the quartics and, with a ramp, the ramp (its
        start B a node, the quartics padded to degree 5, as bladegen.blade.ramped_spline lays them)."""
        if self.ramp is None:
            return self.parameters.nodes, PiecewiseCurve(self.coefficients)
        padded = np.pad(self.coefficients, ((0, 0), (0, 1), (0, 0)))
        nodes = np.insert(self.parameters.nodes, -1, self.ramp[0], axis=0)
        return nodes, PiecewiseCurve(np.concatenate([padded, self.ramp[None]]))


@dataclass(frozen=True)
class ArcEnd:
    """One surface's end on the fitted rounding, as the fitted case builds it (bladegen.blade): Pn is
    the join J of the circle for the spline's end angle, met G2 (bladegen.blade.spline_to_arc: the
    matched end scale, else a curvature ramp); the suction throat node lies at the throat o from
    the blade above's circle (bladegen.throat.place_throat_node_on_arc). For a circle the join and
    its curvature -+1/r depend on the end angle only, so the ellipse's axis (the bisector of the end
    angles it was laid with) does not matter."""

    ellipse: TrailingEdgeEllipse
    side: str
    throat: float
    """o [b] from the blade above's arc to the throat node."""
    pitch: float
    """S [b]: the blade above is this one moved by (0, S)."""
    warm: bool = True
    """Start each throat placement from the last one's A (the fit's evaluations are near each other;
    bladegen.throat.place_throat_node_on_arc start); False: from the chords, as the written case is built
    (bladegen.blade)."""
    last: dict = field(default_factory=dict, compare=False, repr=False)
    """{"a": (A1, An)} of the last throat placement, with ``warm``."""

    def build(self, spline: SplineParameters) -> BuiltSpline:
        """The spline ending on the arc; ValueError subclasses when it cannot (bladegen.blade's errors)."""
        from bladegen.blade import spline_to_arc

        arc = TrailingEdgeArc(self.ellipse, self.side, self.ellipse.join_angle(self.side, spline.end_angle, "fit"))
        nodes = spline.nodes.copy()
        nodes[-1] = arc.join
        if not nodes[-1, 0] > nodes[-2, 0]:
            raise ValueError(f"the join x = {nodes[-1, 0]:.6g} is not downstream of the last node")
        k = spline.throat_index
        if k is not None:
            place = lambda start: place_throat_node_on_arc(
                nodes, k, self.ellipse, (0.0, self.pitch), self.throat, spline.start_angle, spline.start_curvature,
                spline.end_angle, arc.join_curvature, start=start)
            try:
                placed, _ = place(self.last.get("a") if self.warm else None)
            except ThroatError:  # from the chord lengths, as without a last placement
                if "a" not in self.last or not self.warm:
                    raise
                placed, _ = place(None)
            self.last["a"] = (float(placed.a_start), float(placed.a_end))
            if not placed.nodes[k - 1, 0] < placed.nodes[k, 0] < placed.nodes[k + 1, 0]:
                raise ValueError("the throat node leaves the x order of its neighbours")
            return BuiltSpline(replace(spline, nodes=placed.nodes), placed.coefficients, float(placed.a_start),
                               float(placed.a_end), arc=arc)
        out, coefficients, a_start, a_end = spline_to_arc(spline, nodes, arc)
        if out.shape[0] == nodes.shape[0]:
            return BuiltSpline(replace(spline, nodes=nodes), coefficients, float(a_start), float(a_end), arc=arc)
        return BuiltSpline(replace(spline, nodes=nodes), coefficients[:-1, :5], float(a_start), float(a_end),
                           coefficients[-1].copy(), arc)


def build_splines(splines: list[SplineParameters], throat: ThroatCircle | None,
                  end: ArcEnd | None = None) -> list[BuiltSpline]:
    """Solve splines of one surface (same node count and throat node) in one batch; the throat
    node, if any, is moved onto the throat circle by bladegen.throat (the current node is the
    starting guess). With ``end``, each ends on the trailing-edge arc instead (ArcEnd.build, one by
    one). Raises ValueError subclasses when any of them has no solution."""
    if end is not None:
        return [end.build(spline) for spline in splines]
    nodes = np.stack([spline.nodes for spline in splines])
    angles = np.array([[spline.start_angle, spline.start_curvature, spline.end_angle] for spline in splines]).T
    k = splines[0].throat_index
    if k is None:
        solved = fit_quartic(nodes, *angles)
    else:
        solved = place_throat_node(nodes, k, throat.centre, throat.radius, *angles)
        nodes = solved.nodes
    return [BuiltSpline(replace(spline, nodes=nodes[i]), solved.coefficients[i], float(solved.a_start[i]),
                        float(solved.a_end[i])) for i, spline in enumerate(splines)]


def build_spline(spline: SplineParameters, throat: ThroatCircle | None) -> BuiltSpline:
    """`build_splines` of one spline."""
    return build_splines([spline], throat)[0]


def irregularity(coefficients: np.ndarray, joined: bool = False, short_ratio: float | None = None) -> str | None:
    """Why the spline (n-1, 5, 2) is no fair blade surface, or None.

    Its x must rise along every segment (x' > 0, sampled at nine points per segment: the case
    format takes the surfaces as rising in x from node to node, and past the end of a rounded
    trailing edge no point would see a loop), and its speed |r'(u)| must stay above
    MIN_SPEED_RATIO times the segment's chord (the exact minimum of the degree-6 polynomial
    |r'|^2 on [0, 1], unless its Bernstein coefficients already bound it above with BOUND_MARGIN):
    a segment that nearly stops has a near-cusp, a curvature spike that points one interval apart
    cannot see. The Table-1 blades have speed ratios of 0.61 and more. With `short_ratio`, the last
    segment, where shorter (in chord) than the one before it, must keep that larger ratio: the speed at
    a node is shared by its two segments (r' is continuous in the parameter), so the last segment leaves
    its node at about the speed of the longer one before, and the end scale A_n of r'(P_n) = A_n t_n
    (bladegen.quartic) is its own length: it must slow down within it (LeadingEdgeParameters.speed_ratio,
    a big nose). A spline ``joined`` to a
    trailing-edge arc (bladegen.fit.model.ArcEnd) is slow at its end by design: the matched end scale
    that meets the arc's curvature there is short, so its last segment is held to x rising only.
    """
    if np.min(_SLOPE_BASIS @ coefficients[:, 1:, 0].T) <= 0.0:
        return "a spline segment turns back in x"
    if joined:
        coefficients = coefficients[:-1]
    d = coefficients[:, 1:, :] * np.arange(1.0, 5.0)[:, None]  # r'(u) of every segment (segments, 4, 2)
    speed2 = _product(d[..., 0], d[..., 0]) + _product(d[..., 1], d[..., 1])  # |r'|^2, degree 6 (segments, 7)
    chord = np.linalg.norm(np.sum(coefficients[:, 1:], axis=1), axis=-1)
    least = MIN_SPEED_RATIO * chord
    if short_ratio is not None and chord.size > 1 and chord[-1] < chord[-2]:
        least[-1] = short_ratio * chord[-1]
    if np.all(speed2 @ _BERNSTEIN.T >= (BOUND_MARGIN * least[:, None]) ** 2):
        return None  # |r'|^2 is at least its least Bernstein coefficient on [0, 1]: no segment is slow
    slope = speed2[:, 1:] * np.arange(1.0, 7.0)  # d|r'|^2/du, degree 5 (segments, 6)
    if np.all(slope[:, -1] != 0.0):  # the roots of all segments at once, as eigenvalues of their companion matrices
        companion = np.zeros((slope.shape[0], 5, 5))  # laid as numpy.polynomial.polynomial.polycompanion lays them
        companion[:, np.arange(1, 5), np.arange(4)] = 1.0
        companion[:, :, -1] -= slope[:, :-1] / slope[:, -1:]
        roots = np.linalg.eigvals(companion)
    else:  # a lower degree somewhere: the segments' roots one by one
        roots = np.array([np.pad(np.polynomial.polynomial.polyroots(c).astype(complex), (0, 5), constant_values=-1.0)[:5]
                          for c in slope])
    inside = (np.abs(roots.imag) < 1e-9) & (roots.real > 0.0) & (roots.real < 1.0)
    u = np.concatenate([np.zeros((slope.shape[0], 1)), np.ones((slope.shape[0], 1)), roots.real], axis=1)
    values = speed2[:, -1:] + 0.0 * u  # |r'|^2 at u = 0, 1 and the critical points, by Horner's rule
    for k in range(speed2.shape[1] - 2, -1, -1):
        values = values * u + speed2[:, k:k + 1]
    values[:, 2:][~inside] = np.inf
    slowest = np.sqrt(np.maximum(np.min(values, axis=1), 0.0))
    slow = np.nonzero(slowest < least)[0]
    return f"spline segment {slow[0] + 1} nearly stops (a near-cusp)" if slow.size else None


def _product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Coefficients (..., 2m - 1) of the products of polynomials a, b (..., m) (powers on the last axis)."""
    m = a.shape[-1]
    out = np.zeros(a.shape[:-1] + (2 * m - 1,))
    for i in range(m):
        out[..., i:i + m] += a[..., i:i + 1] * b
    return out


def slope_sign_changes(surface, per_part: int = 200) -> int:
    """Sign changes of the slope of curvature dC/ds along a surface (its parts sampled
    `per_part` times each), the origin left out: the nose is a singular point of dC/ds. A |dC/ds|
    within round-off of zero (bladegen.analysis.ROUND_OFF_ZERO of the largest) has no sign: on a
    trailing-edge arc dC/ds is zero, and its round-off signs (|dC/ds| <= 5e-13 1/b^2) had counted 79 of
    the 85 changes of the Kiock fit's suction surface with its rounding kept, 70-74 per surface of
    A2_round_te and B2_round_te."""
    slope = surface.geometry(surface.sample_parameters(per_part)[1:])["dcurvature_ds"]
    signs = np.sign(slope[np.abs(slope) > ROUND_OFF_ZERO * np.max(np.abs(slope))])
    return int(np.sum(signs[1:] != signs[:-1]))


_SLOPE_BASIS = np.arange(1, 5) * np.linspace(0.0, 1.0, 9)[:, None] ** np.arange(4)  # dx/du of a quartic
_BERNSTEIN = np.array([[math.comb(i, k) / math.comb(6, k) if k <= i else 0.0 for k in range(7)] for i in range(7)])
"""Power to Bernstein coefficients of a degree-6 polynomial on [0, 1], b = B c (its values lie between
the least and the largest b)."""
BOUND_MARGIN = 1.01
"""The Bernstein bound settles a segment only with this margin over MIN_SPEED_RATIO, far above the
round-off of the exact minimum that decides the others."""


@dataclass(frozen=True)
class SplineCurve:
    """The spline of a surface without its leading edge, parameter t in [0, segments]: the
    interface of bladegen.surface.Surface that bladegen.fit.projection uses."""

    spline: PiecewiseCurve

    @property
    def parts(self) -> int:
        return self.spline.segments

    def derivatives(self, tau, order: int = 3) -> list[np.ndarray]:
        return [self.spline.derivative(tau, k) for k in range(order + 1)]

    def point(self, tau) -> np.ndarray:
        return self.spline.point(tau)

    sample_parameters = Surface.sample_parameters


def build_leading_edge(name: str, leading_edge: LeadingEdgeParameters, spline: BuiltSpline) -> Surface:
    """The surface `name` ("suction" or "pressure"): its leading edge on the solved spline.
    Raises bladegen.leading_edge.LeadingEdgeError when the construction has no solution."""
    side = SURFACES.index(name)
    bound = leading_edge.e2_bound
    if bound is not None and not abs(leading_edge.e2[side]) <= bound:
        raise LeadingEdgeError(f"the {name} construction parabola's e2 = {leading_edge.e2[side]:.6g} 1/b is beyond "
                               f"the bound +-{bound:g} 1/b")
    curve = LeadingEdgeSide.build(leading_edge.construction_angle, leading_edge.construction_point(side),
                                  leading_edge.root_thickness, SIDE[name], spline.coefficients[0], name,
                                  leading_edge.nu(side), leading_edge.mu(side), leading_edge.w0(side),
                                  leading_edge.circle_width(side))
    nodes, body = spline.curve()
    return Surface(name, nodes, body, curve, spline.a_start, spline.a_end, trailing_edge=spline.arc)
