"""The result of a fit: the parameters of the fitted blade, its quality, and the case it makes.

`FitResult.case_toml` writes a parametric case in the format of cases/A1/case.toml
([cascade] with inlet_angle, exit_angle, pitch, throat and stagger; [leading_edge];
[suction] with throat_node; [pressure]) through tomlkit, every number by repr (which reads
back to the same float) so that the case builds the fitted blade to round-off, and the fit
quality in its comments;
`FitResult.report` (and `to_json`) is the content of fit.json.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass

import numpy as np

from bladegen.tables import toml_value

from .fair import Fairing
from .model import CONSTRUCTION_X, SURFACES
from .refine import Attempt
from .trailing_edge import RoundingFit


@dataclass(frozen=True)
class SurfaceQuality:
    """How well one fitted surface follows its points (distances normal to the fitted surface)."""

    points: int
    """Points fitted (leading edge to the start of the trailing-edge region)."""
    excluded: int
    """Points of the trailing-edge region, not fitted."""
    max_deviation: float
    """Largest |distance| of a fitted point from the fitted surface [b]."""
    rms_deviation: float
    """RMS distance [b]."""
    max_at: tuple[float, float, float]
    """(x, y, s) of the point with the largest deviation, s the arc length of its foot along
    the fitted surface from the leading edge [b]."""
    tolerance_met: bool
    """max_deviation <= the tolerance."""
    reason: str
    """Why the node count stopped where it did (the floor, when the tolerance is not met)."""
    attempts: tuple[Attempt, ...]
    """The node counts tried, in order."""
    fairing: Fairing
    """The balance of distance and unfairness (bladegen.fit.fair)."""
    slope_sign_changes: dict
    """Sign changes of the slope of curvature downstream of P1, the paper's range (bladegen
    .analysis, at most one per surface): {"points": of the points' quintic interpolant,
    "plain_fit": of the least-squares fit before the fairing, "fit": of the fitted blade}."""


@dataclass(frozen=True, eq=False)
class FittedSurface:
    """The quartic-spline inputs of one fitted surface (paper eqs. 9-12, 20-21)."""

    name: str
    """"suction" or "pressure"."""
    nodes: np.ndarray
    """(n, 2) nodes P1..Pn [b], the trailing-edge point Pn last, the throat node as placed."""
    start_angle: float
    """beta_1 [deg]."""
    start_curvature: float
    """C(P1) [1/b]."""
    end_angle: float
    """beta_r [deg]."""
    throat_node: int | None
    """1-based node on the throat circle (suction surface), else None."""
    construction_point: tuple[float, float]
    """(Xc, Yc) of the construction parabola at Xc = CONSTRUCTION_X [b]."""
    quality: SurfaceQuality
    three_halves_thickness: float | None = None
    """nu [b^(-1/2)] of w^(3/2) in the leading-edge thickness, fitted for a round nose; None: the
    paper's thickness (nu = 0; the case then has no such key)."""
    shoulder: tuple[float, float] | None = None
    """(mu [b^(1/2)], w0 [b]) of the leading-edge shoulder mu w^(5/2) / (w0 + w)^2, fitted for a nose
    joined with a jump of curvature; None: none (the case then has no such keys)."""
    circle_width: float | None = None
    """wc [b] of the held nose circle's run along this side (bladegen.leading_edge); None: none (no key)."""

    @property
    def trailing_edge(self) -> tuple[float, float]:
        """The last node Pn [b]."""
        return float(self.nodes[-1, 0]), float(self.nodes[-1, 1])


@dataclass(frozen=True, eq=False)
class FitResult:
    """A fitted blade: cascade, leading edge, both surfaces and the fit quality."""

    suction: FittedSurface
    pressure: FittedSurface
    construction_angle: float
    """beta_c [deg], both construction parabolas."""
    root_thickness: float
    """delta [b^(1/2)], both sides."""
    inlet_angle: float
    """alpha1 [deg]."""
    exit_angle: float
    """alpha2 [deg]."""
    pitch: float
    """S/b [-]."""
    throat: float
    """o/b [-], the data's, kept by the throat node."""
    throat_centre: tuple[float, float]
    """P_TE,p + (0, S) [b]."""
    stagger: float
    """lambda [deg]: direction of the pressure surface's last input point (the blade's
    trailing-edge point) from the leading edge; (1, tan(lambda)) for a sharp trailing edge."""
    tolerance: float
    """The tolerance asked for [b]."""
    surfaces: dict
    """{name: bladegen.surface.Surface} the fitted surfaces."""
    points: dict
    """{name: (N, 2)} the points fitted."""
    feet: dict
    """{name: bladegen.fit.projection.Feet} their feet on the fitted surfaces."""
    excluded: dict
    """{name: (K, 2)} the trailing-edge region points, not fitted."""
    rounding: RoundingFit | None = None
    """The circle fitted to a rounded trailing edge, kept as the case's [trailing_edge]; None: none."""
    rounding_throat: float | None = None
    """o/b [-] from the blade above's fitted rounding (the shortest distance to its circle) to the suction points."""
    rounding_note: str | None = None
    """Why a rounded trailing edge of the points is not kept (engine.rounding_refusal); None otherwise."""
    held_nose: tuple[float, float] | None = None
    """(R [b], beta_c [deg]) of the points' nose circle the leading edge is held to (bladegen.fit.nose,
    engine step 5a); None: beta_c and delta fitted."""

    def surface(self, name: str) -> FittedSurface:
        return self.suction if name == "suction" else self.pressure

    @property
    def tolerance_met(self) -> bool:
        return self.suction.quality.tolerance_met and self.pressure.quality.tolerance_met

    def _trailing_edge_key(self, surface: FittedSurface) -> bool:
        """Whether the surface's trailing edge differs from the case default (1, tan(stagger))."""
        default = np.array([1.0, math.tan(math.radians(self.stagger))])
        return bool(np.max(np.abs(surface.nodes[-1] - default)) > 1e-12)

    def case_document(self, name: str, description: str = ""):
        """The parametric case of the fitted blade as a tomlkit document (validated by bladegen.case)."""
        import tomlkit

        doc = tomlkit.document()
        comments = [f"{name}: fitted by bladegen fit, quartic-spline parameters (Korakianitis & Pantazopoulos 1993)",
                    f"reproducing the points to the tolerance {self.tolerance:g} b (largest normal distance):"]
        for surface in (self.suction, self.pressure):
            q = surface.quality
            comments.append(f"  {surface.name}: {surface.nodes.shape[0]} nodes, {q.points} points, max deviation "
                            f"{q.max_deviation:.3g} at (x, y) = ({q.max_at[0]:.4f}, {q.max_at[1]:.4f}), "
                            f"s = {q.max_at[2]:.4f}, RMS {q.rms_deviation:.3g}; "
                            f"{'met' if q.tolerance_met else 'NOT met: ' + q.reason}")
            signs = q.slope_sign_changes
            comments.append(f"    slope-of-curvature sign changes after P1: points {signs['points']}, least-squares fit "
                            f"{signs['plain_fit']}, this fair fit {signs['fit']} (the paper asks at most 1)")
            if q.excluded:
                comments.append(f"    {q.excluded} points of the trailing-edge region not fitted; the surface ends "
                                f"at ({surface.trailing_edge[0]:.6f}, {surface.trailing_edge[1]:.6f})")
        if self.rounding_note is not None:
            comments.append(f"rounded trailing edge not kept: {self.rounding_note}")
        comments.append(f"construction points at Xc = {CONSTRUCTION_X:g} (only the parabola's curvature is determined).")
        for comment in comments:
            doc.add(tomlkit.comment(comment))
        doc["name"], doc["description"] = name, description
        cascade = tomlkit.table()
        cascade["inlet_angle"], cascade["exit_angle"], cascade["pitch"] = self.inlet_angle, self.exit_angle, self.pitch
        cascade["throat"] = toml_value(self.throat).comment("the data's, kept: the throat node lies on this circle")
        cascade["stagger"] = self.stagger
        doc["cascade"] = cascade
        leading_edge = tomlkit.table()
        leading_edge["construction_angle"] = self.construction_angle
        for surface in (self.suction, self.pressure):
            side = {"construction_point": toml_value(surface.construction_point), "root_thickness": self.root_thickness}
            if surface.three_halves_thickness is not None:
                side["three_halves_thickness"] = surface.three_halves_thickness
            if surface.shoulder is not None:
                side["shoulder_thickness"], side["shoulder_width"] = surface.shoulder
            if surface.circle_width is not None:
                side["circle_width"] = surface.circle_width
            leading_edge[surface.name] = side
        doc["leading_edge"] = leading_edge
        for surface in (self.suction, self.pressure):
            table = tomlkit.table()
            table["nodes"] = toml_value(surface.nodes[:-1].tolist())
            table["start_angle"], table["end_angle"] = surface.start_angle, surface.end_angle
            table["start_curvature"] = surface.start_curvature
            if surface.throat_node is not None:
                table["throat_node"] = int(surface.throat_node)
            if self.rounding is not None:
                table["trailing_edge"] = toml_value(self.rounding_tip.tolist()).comment(
                    "the tip of the fitted rounding: [trailing_edge] lays the circle inside it")
            elif self._trailing_edge_key(surface):
                table["trailing_edge"] = toml_value(surface.trailing_edge)
            doc[surface.name] = table
        if self.rounding is not None:  # the file's rounded trailing edge, kept (bladegen.fit.trailing_edge)
            cascade["throat"] = toml_value(self.rounding_throat).comment(
                "the data's, from the rounding of the blade above: the throat node lies at o from its arc")
            te = tomlkit.table()
            te.add(tomlkit.comment(f"the file's rounding: circle fitted to {self.rounding.points} points, RMS "
                                   f"{self.rounding.rms:.3g} b, largest {self.rounding.max_deviation:.3g} b"))
            te["shape"], te["thickness"] = "circle", self.rounding.thickness
            doc["trailing_edge"] = te
        return doc

    @property
    def rounding_tip(self) -> np.ndarray:
        """The fitted case's trailing-edge point P with a kept rounding (RoundingFit.tip)."""
        return self.rounding.tip(self.suction.end_angle, self.pressure.end_angle)

    def case_toml(self, name: str, description: str = "") -> str:
        """The parametric case.toml text of the fitted blade (:meth:`case_document`)."""
        import tomlkit

        return tomlkit.dumps(self.case_document(name, description))

    def report(self) -> dict:
        """The fit.json content (JSON-serialisable)."""
        def surface_report(surface: FittedSurface) -> dict:
            q = surface.quality
            return {
                "nodes_used": int(surface.nodes.shape[0]),
                "points_fitted": q.points,
                "points_excluded_trailing_edge": q.excluded,
                "max_deviation": q.max_deviation,
                "max_deviation_at": dict(zip(("x", "y", "s"), q.max_at)),
                "rms_deviation": q.rms_deviation,
                "tolerance_met": q.tolerance_met,
                "reason": q.reason,
                "attempts": [{"nodes": a.nodes, "max_deviation": a.max_deviation, "rms_deviation": a.rms_deviation,
                              "kept": a.kept} for a in q.attempts],
                "fairing": q.fairing.to_json(),
                "slope_of_curvature_sign_changes": {**q.slope_sign_changes,
                                                    "paper_check_at_most_one": q.slope_sign_changes["fit"] <= 1},
                "nodes": surface.nodes.tolist(),
                "start_angle": surface.start_angle,
                "start_curvature": surface.start_curvature,
                "end_angle": surface.end_angle,
                "trailing_edge": list(surface.trailing_edge),
                "throat_node": surface.throat_node,
                "construction_point": list(surface.construction_point),
                "three_halves_thickness": surface.three_halves_thickness,
                "shoulder": None if surface.shoulder is None else {"thickness": surface.shoulder[0],
                                                                   "width": surface.shoulder[1]},
                "circle_width": surface.circle_width,
            }

        return {
            "tolerance": self.tolerance,
            "tolerance_met": self.tolerance_met,
            "distance": "normal distance of each point from the fitted surface [axial chords]",
            "cascade": {"inlet_angle": self.inlet_angle, "exit_angle": self.exit_angle, "pitch": self.pitch,
                        "throat": self.throat, "throat_centre": list(self.throat_centre), "stagger": self.stagger},
            "leading_edge": {"construction_angle": self.construction_angle, "root_thickness": self.root_thickness,
                             "construction_x": CONSTRUCTION_X,
                             "held_nose": None if self.held_nose is None else {
                                 "radius": self.held_nose[0], "centre_direction": self.held_nose[1],
                                 "note": "the nose held to the points' nose circle: construction line through its "
                                         "centre, delta from its radius"}},
            "surfaces": {name: surface_report(self.surface(name)) for name in SURFACES},
            "trailing_edge": {"kept": False, "note": self.rounding_note} if self.rounding is None else {
                "kept": True, **self.rounding.report(), "tip": self.rounding_tip.tolist(), "throat": self.rounding_throat},
        }

    def to_json(self) -> str:
        """fit.json text."""
        return json.dumps(self.report(), indent=2) + "\n"
