"""A "real" blade file for the fit tests and benchmark: one of the paper's blades made to look
like a published coordinate file that bladegen did not write.

What is done to the Table-1 blade (`real_blade_points`):
1. optionally a circular nose of radius `le_radius` [b], or with `le_aspect` an elliptic one of
   semi-minor axis `le_radius` and semi-major axis `le_aspect` times it along the blade's nose
   direction (the inward normal at the leading edge), grafted on: the ellipse tangent to both
   surfaces near the leading edge (found as a circle in the frame scaled by 1 / le_aspect along
   that direction), the nose between its tangent points replaced by its front arc;
2. a circular-arc rounded trailing edge of radius `te_radius` [b] is grafted on: the circle
   tangent to both surfaces inside the sharp wedge (its centre solved so that its distance to
   each surface is the radius), the surfaces cut at their tangent points and joined round the
   far side of the circle (slope continuous, curvature jumping to -1/radius, as drawn by hand);
3. the closed loop (Selig order, starting and ending at the middle of the rounding) is
   resampled to `count` points, spaced in arc length by the density 1 + 0.25 sqrt(|C|) [1/b]
   (denser at the nose and round the trailing edge, like a drawing office's points);
4. scaled to millimetres (axial chord `axial_chord_mm`), shifted by an arbitrary origin and
   rounded to `decimals` (0.01 mm: the file's own scatter, uniform, sigma = 0.01 / sqrt(12) mm).
`write_real_case` writes it as a coordinate case (pitch in mm, the blade's angles).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.optimize import fsolve

from bladegen.fit.projection import project

ORIGIN_MM = np.array([12.5, -3.75])  # where the file's frame puts the leading edge [mm]
DENSE = 4000  # samples per surface part for the resampling


def _inscribed_circle(suction, pressure, radius: float) -> tuple[np.ndarray, float, float]:
    """(centre, suction foot parameter, pressure foot parameter) of the circle of `radius`
    tangent to both surfaces near their common trailing edge."""
    te = suction.point(np.array([float(suction.parts)]))[0]
    ts = suction.geometry(np.array([float(suction.parts)]))["tangent"][0]
    tp = pressure.geometry(np.array([float(pressure.parts)]))["tangent"][0]
    inward = -(ts + tp) / np.linalg.norm(ts + tp)
    half_wedge = 0.5 * np.arccos(np.clip(np.dot(ts, tp), -1.0, 1.0))
    guess = te + inward * radius / np.sin(half_wedge)

    def gap(centre):
        return [abs(project(s, centre[None, :]).distance[0]) - radius for s in (suction, pressure)]

    centre = fsolve(gap, guess, xtol=1e-12)
    return centre, *(float(project(s, centre[None, :]).tau[0]) for s in (suction, pressure))


def _inscribed_nose(suction, pressure, radius: float, aspect: float) -> tuple[np.ndarray, np.ndarray, float, float]:
    """(ellipse points from the pressure foot round the front to the suction foot, the suction
    and pressure foot parameters) of the ellipse of semi-axes `aspect` radius along the nose
    direction and `radius` across it, tangent to both surfaces near the leading edge: a circle of
    `radius` tangent to both surfaces in the frame (x . axis / aspect, x . across)."""
    ts = suction.geometry(np.array([0.0]))["tangent"][0]
    axis = np.array([ts[1], -ts[0]])  # into the blade
    frame = np.array([axis / aspect, [-axis[1], axis[0]]])  # rows: scaled axis, across
    tau = np.linspace(0.0, 2.0, 2 * DENSE + 1)
    curves = [(s, s.point(tau) @ frame.T) for s in (suction, pressure)]

    def nearest(curve, centre):
        return int(np.argmin(np.linalg.norm(curve - centre, axis=1)))

    def gap(centre):
        out = []
        for _, curve in curves:
            i = min(max(nearest(curve, centre), 1), curve.shape[0] - 2)
            a, b = curve[i - 1], curve[i + 1]  # the distance to the chord through the neighbours
            t = np.clip(np.dot(centre - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
            out.append(np.linalg.norm(centre - (a + t * (b - a))) - radius)
        return out

    centre = fsolve(gap, np.array([radius, 0.0]) + (suction.point(np.array([0.0]))[0] @ frame.T), xtol=1e-13)
    feet = [float(tau[nearest(curve, centre)]) for _, curve in curves]
    foot_points = [s.point(np.array([t]))[0] @ frame.T for (s, _), t in zip(curves, feet)]
    arc = _arc(centre, radius, foot_points[1], foot_points[0], clockwise=True)
    return arc @ np.linalg.inv(frame).T, *feet


def grafted_nose(blade, radius: float, aspect: float = 1.0) -> tuple[np.ndarray, float, float]:
    """The nose `real_blade_points` grafts on with `le_radius` = `radius` [b] (elliptic with `le_aspect` =
    `aspect`): (its dense points [b], from the pressure foot round the front to the suction foot; the
    suction and pressure surface parameters of its feet, where the file's curvature jumps from the
    nose's to the blade's)."""
    return _inscribed_nose(blade.suction, blade.pressure, radius, aspect)


def _arc(centre: np.ndarray, radius: float, start: np.ndarray, end: np.ndarray, clockwise: bool) -> np.ndarray:
    """Dense points of the circle from `start` to `end` (both on it), the way round asked."""
    a, b = (np.arctan2(*(p - centre)[::-1]) for p in (start, end))
    if clockwise and a < b:
        a += 2.0 * np.pi
    if not clockwise and b < a:
        b += 2.0 * np.pi
    angles = np.linspace(a, b, 2 * DENSE)
    return centre + radius * np.column_stack([np.cos(angles), np.sin(angles)])


def _dense_loop(blade, te_radius: float, le_radius: float | None, le_aspect: float = 1.0) -> np.ndarray:
    """The closed loop with the rounded trailing edge (and, with `le_radius`, a circular nose
    of that radius [b], elliptic with `le_aspect`, instead of the blade's), densely sampled, Selig order from the middle of
    the rounding."""
    suction, pressure = blade.suction, blade.pressure
    centre, tau_s, tau_p = _inscribed_circle(suction, pressure, te_radius)
    start_s = start_p = 0.0
    if le_radius is not None:
        nose, start_s, start_p = _inscribed_nose(suction, pressure, le_radius, le_aspect)
    tau_u, tau_l = suction.sample_parameters(DENSE), pressure.sample_parameters(DENSE)
    upper = suction.point(np.concatenate([[start_s], tau_u[(tau_u > start_s) & (tau_u < tau_s)], [tau_s]]))
    lower = pressure.point(np.concatenate([[start_p], tau_l[(tau_l > start_p) & (tau_l < tau_p)], [tau_p]]))
    if le_radius is not None:  # the nose arc, from the pressure foot round the front to the suction foot
        upper = np.vstack([nose[nose.shape[0] // 2:-1], upper])
        lower = np.vstack([nose[:nose.shape[0] // 2 + 1][::-1], lower[1:]])
    a_s = np.arctan2(*(upper[-1] - centre)[::-1])
    a_p = np.arctan2(*(lower[-1] - centre)[::-1])
    if a_s < a_p:  # the arc runs clockwise from the suction foot round the back to the pressure foot
        a_s += 2.0 * np.pi
    arc_angles = np.linspace(a_s, a_p, 2 * DENSE)
    arc = centre + te_radius * np.column_stack([np.cos(arc_angles), np.sin(arc_angles)])
    half = arc.shape[0] // 2  # arc[0] the suction foot, arc[-1] the pressure foot
    return np.vstack([arc[:half + 1][::-1], upper[::-1][1:], lower[1:], arc[half:][::-1][1:]])


def _resample(loop: np.ndarray, count: int, keep_origin: bool) -> np.ndarray:
    """`count` points of the closed dense loop (first = last), spaced by 1 + 0.25 sqrt(|C|)."""
    step = np.linalg.norm(np.diff(loop, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(step)])
    d1 = np.gradient(loop, s, axis=0)
    d2 = np.gradient(d1, s, axis=0)
    curvature = np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])
    density = 1.0 + 0.25 * np.sqrt(curvature)
    m = np.concatenate([[0.0], np.cumsum(0.5 * (density[1:] + density[:-1]) * step)])
    targets = np.interp(np.linspace(0.0, m[-1], count), m, s)
    points = np.column_stack([np.interp(targets, s, loop[:, k]) for k in range(2)])
    if keep_origin:  # the blade's leading edge (the origin) listed as a point, as drawings list it
        points[int(np.argmin(np.linalg.norm(points, axis=1)))] = 0.0
    return points


def real_blade_points(blade, te_radius: float = 0.01, count: int = 404, axial_chord_mm: float = 50.0,
                      decimals: int = 2, le_radius: float | None = None, le_aspect: float = 1.0) -> np.ndarray:
    """The file's points [mm], Selig order, closed (first = last), rounded to `decimals`."""
    loop = _resample(_dense_loop(blade, te_radius, le_radius, le_aspect), count, keep_origin=le_radius is None)
    return np.round(loop * axial_chord_mm + ORIGIN_MM, decimals)


def write_real_case(directory: Path, blade, cascade, **options) -> Path:
    """A coordinate case (blade.dat in mm, pitch in mm) of `real_blade_points(blade, **options)`."""
    chord = options.get("axial_chord_mm", 50.0)
    points = real_blade_points(blade, **options)
    directory.mkdir(parents=True, exist_ok=True)
    decimals = options.get("decimals", 2)
    body = "\n".join(f"{x:.{decimals}f} {y:.{decimals}f}" for x, y in points)
    (directory / "blade.dat").write_text(f"{blade.name} with a rounded trailing edge, mm\n{body}\n")
    (directory / "case.toml").write_text(
        f'name = "{blade.name}_real"\n[blade]\ncoordinates = "blade.dat"\n[cascade]\n'
        f"pitch = {cascade.resolved_pitch * chord!r}\ninlet_angle = {cascade.inlet_angle!r}\n"
        f"exit_angle = {cascade.exit_angle!r}\n")
    return directory
