"""The Mark II turbine vane at exit Mach 1.04 against its measured surface pressures (issue 25).

    .venv/bin/python validation/markii.py [--level coarse|medium|fine] [--levels coarse medium fine] [--case DIR]

Data (validation/markii/README.md): NASA CR-168015 (Hylton, Mihelc, Turner, Nealy & York 1983),
the Mark II vane of the Allison cascade tests: its profile (Table II) and run 42 (code 5411),
exit Mach number M2 = 1.04, inlet Mach 0.19, axial inlet flow, vane spacing 12.974 cm, the vane's
static pressures Ps/PT1 at 9 pressure-side and 15 suction-side taps (Appendix A). The measured
isentropic Mach number is M = sqrt(2/(g-1) ((Ps/PT1)^(-(g-1)/g) - 1)), g = 1.4.

The blade: the table's 60 points with the leading-edge circle of the table's heading (R_LE = 1.280
cm; three table points lie on it, within 2.2e-3 cm) filled in between points 60, 1 and 2, where the
table jumps 1.3 and 1.6 cm; the blunt trailing edge (R_TE = 0) closed by bladegen's wedge (2.5
base thicknesses, the default) from points 30 and 32, the corner's facet (point 31) left to the base
region (without_corner_facet): the coordinate case cases/MARKII, written by write_coordinate_case.
`bladegen fit` re-expresses this blade (a thick vane, its nose a circle of 0.187 axial chords, its
trailing edge blunt and cut obliquely) with the nose held to the points' circle (docs/fitting.md, "A big
nose"), missing the tolerance 1e-4 b at the circle's curvature jumps; `--case` solves that fitted case
against the taps. Before, with the circle's points filled in it failed inside its start (the nose fit
placed P1 at x = 6.6 axial chords).

Reported, per surface: the RMS and the largest |M_model - M_measured| at the taps (the model
interpolated in x/b_x, the taps' axial position), and the suction-surface shock: the position of
the steepest fall of the surface Mach number, the model's (largest -dM/d(x/b_x) on the surface
spline) against the data's (the largest fall between neighbouring taps, placed half-way between
them, +- half their spacing). The tap positions are checked against the profile first: each tap's
s/S, walked along the surface from the leading-edge point, must land at its printed x/b_x.

Euler against a viscous experiment (Re2 = 2.0e6, Tu 6.5 %): the suction surface's shock at
x/b_x ~ 0.5 sits on a boundary layer that the shock thickens or separates; the measured
recompression is spread over two taps and the inviscid shock is a jump, so the largest
differences are at the taps on either side of it. Downstream of it the measured suction Mach
number stays the viscous flow's (displacement thickness, the base pressure of the blunt edge).

Measured (2026-12-21, default settings; coarse / medium / fine, 9,342 / 18,266 / 35,686 cells;
medium and fine by the application's grid sequencing): converged on every level, 8.5 / 8.3 / 8.6
orders (60 iterations on coarse; the last level's 37 / 25 on medium / fine). It used to stall at
1.8 orders from iteration ~60 on (200 iterations, flagged): full Newton steps at CFL 1e6-1e8 while
the Venkatakrishnan limiter switched in 90-190 cells a step (at iteration 100: 91 cells, 65 of them
at x = 1.0-1.25 b_x behind the closure, 26 at the suction shock), a limit cycle of the discrete
problem with a switching limiter, not of the stepping (the update cap did not bind, no update was
scaled for positivity, the outlet's mass-averaged axial Mach number is 0.307). The solver now
freezes the limiter once the residual has stalled under full steps (solver/euler/solve.py
``_stalled``: coarse at iteration 56, 1.6 orders); frozen there the problem has a steady solution
and Newton converges in a few steps. The freeze point fixes the answer: on coarse, freezing 2
iterations later (a stall window of 12) moved the surface Mach number by 8.2e-5 RMS (max 9.6e-4);
with the facet, freezing at 1.2 orders (iteration 50) moved it by 1.8e-3 RMS (max 0.015, at the
shock; the tap figures below by at most 0.0008). Frozen at 1.5 orders, while the shock was still
walking, it did not converge (1.2 orders after 120 iterations).
- exit angle -72.098 / -72.101 / -72.103 deg, loss Y 0.0755 / 0.0761 / 0.0759, mass error
  -7.2e-12 / 1.2e-12 / 4.2e-12, mass-averaged exit Mach 1.008 on all three (isentropic 1.04 imposed);
- pressure surface RMS 0.021 / 0.020 / 0.021, largest 0.035 / 0.034 / 0.035;
- suction surface, all 15 taps, RMS 0.129 / 0.153 / 0.142, largest 0.41 / 0.51 / 0.47 (the tap
  at x/b_x 0.514, inside the measured recompression, where the model is already past its shock);
  away from the shock and the trailing edge (13 taps) RMS 0.053 / 0.054 / 0.054, largest 0.128 /
  0.132 / 0.131 (the tap at 0.552 just after the shock: the model's post-shock Mach 0.13 lower);
- suction shock: model x/b_x 0.495 / 0.507 / 0.507 (M 1.45 -> 0.87, 1.39 -> 0.82, 1.39 -> 0.83),
  data 0.533 +- 0.019 (M 1.29 -> 0.99 between the taps at 0.514 and 0.552; the fall starts after
  the tap at 0.434, M 1.54): the inviscid shock stands 0.026-0.038 b_x upstream of the measured
  steepest fall, inside the measured recompression.
With the facet kept (the case before 2026-12-21, 9,212 / 18,256 / 35,670 cells): exit angle -72.198
/ -72.229 / -72.191 deg, loss 0.0814 / 0.0819 / 0.0811, pressure RMS 0.029 / 0.032 / 0.029, suction
15 taps 0.187 / 0.209 / 0.216, 12 taps away from the shock 0.044 / 0.043 / 0.045 (the same 12 taps
now: 0.055 / 0.056 / 0.056, the taps at 0.434 and 0.552 either side of a stronger shock), the shock
at 0.465 / 0.465 / 0.471 (validation/markii_base.py and docs/euler.md: why).
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import tomlkit

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
from solver.gas import isentropic_mach  # noqa: E402 - after sys.path.insert

DATA = REPO / "validation" / "markii"
PROFILE = DATA / "vane_table2.csv"
PRESSURES = DATA / "run42_surface_pressure.csv"
CASE = REPO / "cases" / "MARKII"
R_LE = 1.280  # [cm] leading-edge radius, Table II's heading
PITCH = 12.974  # [cm] vane spacing (NASA CR-168015)
EXIT_MACH = 1.04  # run 42 (code 5411), Table VIII
TOTAL_PRESSURE = 337.1e3  # [Pa] PT1, 48.89 psia
TOTAL_TEMPERATURE = 788.0  # [K] TT1
GAMMA = 1.4
ARC_STEP_DEG = 4.0  # spacing of the points filled in on the leading-edge circle
TAP_TOLERANCE = 2e-3  # [b_x]: the taps' printed x/b_x against the profile walked by s/S (4 decimals printed)


def read_profile(path: Path = PROFILE) -> np.ndarray:
    """(60, 2) Table II points [cm], in the table's order."""
    rows = [line for line in path.read_text().splitlines() if line and not line.startswith("#")]
    return np.array([[float(v) for v in row.split(",")[1:]] for row in rows[1:]])


@dataclass(frozen=True)
class Taps:
    """One surface's measured taps: s/S, x/b_x, Ps/PT1 and the isentropic Mach number."""

    s_over_S: np.ndarray
    x_over_bx: np.ndarray
    ps_over_pt: np.ndarray

    @property
    def mach(self) -> np.ndarray:
        """The isentropic Mach number of Ps/PT (solver.gas.isentropic_mach)."""
        return isentropic_mach(self.ps_over_pt, GAMMA)


def read_taps(path: Path = PRESSURES) -> dict[str, Taps]:
    """{'suction': Taps, 'pressure': Taps} of run 42."""
    with open(path, newline="") as handle:
        rows = list(csv.DictReader(line for line in handle if not line.startswith("#")))
    return {name: Taps(*(np.array([float(r[k]) for r in rows if r["surface"] == name])
                         for k in ("s_over_S", "x_over_bx", "ps_over_pt")))
            for name in ("suction", "pressure")}


def _circle_arc(start: np.ndarray, end: np.ndarray, centre: np.ndarray) -> np.ndarray:
    """Points from ``start`` to ``end`` (both excluded) on the short way round ``centre``, every
    ARC_STEP_DEG; the radius goes linearly from |start - centre| to |end - centre| (the table's
    points lie on the circle to 2.2e-3 cm), so the arc meets both points."""
    a0, a1 = (np.arctan2(*(p - centre)[::-1]) for p in (start, end))
    sweep = (a1 - a0 + np.pi) % (2.0 * np.pi) - np.pi
    n = max(2, int(np.ceil(abs(np.degrees(sweep)) / ARC_STEP_DEG)))
    u = np.linspace(0.0, 1.0, n + 1)[1:-1]
    r = (1.0 - u) * np.hypot(*(start - centre)) + u * np.hypot(*(end - centre))
    return centre + np.column_stack([r * np.cos(a0 + u * sweep), r * np.sin(a0 + u * sweep)])


def surfaces(points: np.ndarray) -> dict[str, np.ndarray]:
    """{'suction', 'pressure'}: (n, 2) points [cm] from the leading-edge point (point 1, the most
    upstream) to each surface's trailing-edge end (points 31 and 32), the leading-edge circle of
    radius R_LE, centred R_LE downstream of point 1, filled in to points 2 and 60."""
    le = points[0]
    centre = le + np.array([R_LE, 0.0])
    suction = np.vstack([le, _circle_arc(le, points[1], centre), points[1:31]])
    pressure = np.vstack([le, _circle_arc(le, points[59], centre), points[59:30:-1]])
    return {"suction": suction, "pressure": pressure}


def tap_position_errors(side: dict[str, np.ndarray], taps: dict[str, Taps]) -> dict[str, float]:
    """{surface: max |x/b_x(s/S) - printed x/b_x|}: each tap walked s/S of the surface's length
    along the polyline from the leading-edge point, its axial position over b_x (the polyline's
    chords are at most 0.5 cm, where the surface's radius of curvature is above 7 cm)."""
    bx = max(p[:, 0].max() for p in side.values()) - side["suction"][0, 0]
    result = {}
    for name, pts in side.items():
        s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
        x = np.interp(taps[name].s_over_S * s[-1], s, pts[:, 0]) - pts[0, 0]
        result[name] = float(np.max(np.abs(x / bx - taps[name].x_over_bx)))
    return result


def selig_loop(side: dict[str, np.ndarray]) -> np.ndarray:
    """Trailing edge (suction end) -> suction -> leading edge -> pressure -> pressure end: an open
    loop, the blunt base between its first and last point."""
    return np.vstack([side["suction"][::-1], side["pressure"][1:]])


def without_corner_facet(loop: np.ndarray) -> np.ndarray:
    """The loop without its first point, point 31: the table's suction surface ends in a facet,
    point 30 -> 31, 0.047 cm long (0.0069 b_x) and 0.006 cm deep, turned 7.1 deg from the surface's
    last chord (-75.4 deg -> -82.6 deg in the cascade frame), a chamfer of the base's corner. Kept,
    the quintic loop spline overshoots the chords upstream of it by up to 2.5 deg of direction (the
    wall turns towards the flow at x/b_x 0.97-0.985 where the chords do not) and the closure starts
    along the facet; the inviscid flow follows the wall (Prandtl-Meyer to 0.2-0.7 deg, validation/
    markii_base.py): a bump to M 1.29 at x/b_x 0.966 and a dip to 1.15 at 0.984 before the corner.
    The facet lies inside the boundary layer's displacement thickness at the trailing edge
    (an estimate: the 1/7-power turbulent flat plate over the suction surface's 2.32 b_x at Re2 2.0e6
    on b_x or on a chord twice as long gives delta* = 0.005-0.006 b_x, 5-6 times its depth), so the
    outer flow does not see it: the case leaves it to the base region, closed from point 30."""
    return loop[1:]


def write_coordinate_case(directory: Path) -> None:
    """cases/MARKII: blade.dat (cm, cascade frame) and case.toml."""
    points = read_profile()
    side = surfaces(points)
    loop = without_corner_facet(selig_loop(side))
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "blade.dat").write_text(
        "Mark II vane, NASA CR-168015 Table II with its leading-edge circle, point 31 (the base's corner facet) "
        "left to the base (cm, cascade frame)\n"
        + "\n".join(f"{x:.6f} {y:.6f}" for x, y in loop) + "\n")
    (directory / "case.toml").write_text(tomlkit.dumps(_case_document()))


def _case_document() -> tomlkit.TOMLDocument:
    """case.toml of cases/MARKII, with its comments."""
    document = tomlkit.document()
    for line in ("The Mark II turbine vane of NASA CR-168015 (Hylton et al. 1983) at run 42 (code 5411).",
                 "Written by validation/markii.py (write_coordinate_case) from validation/markii/vane_table2.csv:",
                 f"Table II's points in cm (all 60 but point 31, below), cascade frame, the leading-edge circle R_LE = {R_LE} cm filled in",
                 f"every {ARC_STEP_DEG:g} deg between points 60, 1 and 2. The blunt trailing edge is closed by the",
                 "default wedge from points 30 and 32: point 31, the corner's 0.047 cm facet, is left to the base",
                 "(markii.without_corner_facet). Conditions: Table VIII, run 42; spacing 12.974 cm."):
        document.add(tomlkit.comment(line))
    document.add("name", "MARKII")
    document.add("description", "Mark II vane (NASA CR-168015), run 42: exit Mach 1.04, axial inlet")
    tables = {
        "blade": [("coordinates", "blade.dat", "cm, cascade frame: x axial, y tangential")],
        "cascade": [("pitch", PITCH, "vane spacing [cm]"), ("inlet_angle", 0.0, "axial inlet flow [deg]")],
        "flow": [("exit_mach", EXIT_MACH, "M2 of run 42 (isentropic, from PT1 and the exit static pressure)"),
                 ("gamma", GAMMA, None), ("total_pressure", TOTAL_PRESSURE, "PT1 [Pa] (48.89 psia)"),
                 ("total_temperature", TOTAL_TEMPERATURE, "TT1 [K]"), ("gas_constant", 287.0, "J/(kg K)")],
    }
    for name, keys in tables.items():
        table = tomlkit.table()
        for key, value, comment in keys:
            table.add(key, value)
            if comment:
                table[key].comment(comment)
        document.add(tomlkit.nl())
        document.add(name, table)
    return document


@dataclass(frozen=True)
class SurfaceAgreement:
    """Model against data on one surface: RMS and largest |dM| at the taps, at all of them and at
    those away from the shock and the trailing edge (``away``)."""

    rms: float
    largest: float
    taps: int
    away_rms: float
    away_largest: float
    away_taps: int


@dataclass(frozen=True)
class Shock:
    """Suction-surface shock position [x/b_x]: the model's and the data's (half the tap spacing)."""

    model: float
    data: float
    data_half_width: float
    model_jump: tuple[float, float]
    data_jump: tuple[float, float]


TRAILING_EDGE_ZONE = 0.98  # [x/b_x] taps downstream of it sit at the blunt base's corner (the wedge closure's)


def computed_surfaces(out_dir: Path) -> dict[str, np.ndarray]:
    """{surface: (n, 2) x/b_x, isentropic Mach} from surface.csv (bladegen's frame: leading edge at
    the origin, lengths in axial chords of the blade as solved, trailing-edge wedge included), x
    over the table's b_x (the case's axial chord ends at point 30: chord_ratio)."""
    from bladegen.app.review.compare import read_columns

    return {name: np.column_stack([c["x"] * chord_ratio(), c["mach_is"]])
            for name, c in read_columns(out_dir / "surface.csv").items()}


def chord_ratio() -> float:
    """The case's axial chord over the table's b_x (point 30's x over point 31's: 0.99911)."""
    points = read_profile()
    return float(np.ptp(without_corner_facet(selig_loop(surfaces(points)))[:, 0]) / np.ptp(points[:, 0]))


def _on_taps(curve: np.ndarray, x: np.ndarray) -> np.ndarray:
    """The curve's Mach number at axial positions x, along the part downstream of its most upstream point."""
    start = int(np.argmin(curve[:, 0]))
    part = curve[start:]
    keep = np.concatenate([[True], np.diff(part[:, 0]) > 0.0])
    return np.interp(x, part[keep, 0], part[keep, 1])


def agreement(computed: dict[str, np.ndarray], taps: dict[str, Taps], found: Shock) -> dict[str, SurfaceAgreement]:
    """Per surface, at the taps: all of them, and away from the shock and the trailing edge: leaving
    out the taps strictly between the model's shock and the data's (the suction surface's
    shock-boundary-layer interaction, which spreads the measured recompression over the taps the
    inviscid jump has already passed) and those downstream of TRAILING_EDGE_ZONE."""
    lo, hi = sorted((found.model, found.data + found.data_half_width))
    result = {}
    for name, t in taps.items():
        error = _on_taps(computed[name], t.x_over_bx) - t.mach
        keep = t.x_over_bx <= TRAILING_EDGE_ZONE
        if name == "suction":
            keep &= ~((t.x_over_bx > lo) & (t.x_over_bx < hi))
        result[name] = SurfaceAgreement(float(np.sqrt(np.mean(error**2))), float(np.max(np.abs(error))), len(error),
                                        float(np.sqrt(np.mean(error[keep] ** 2))), float(np.max(np.abs(error[keep]))),
                                        int(keep.sum()))
    return result


def shock(computed: dict[str, np.ndarray], taps: Taps, window: tuple[float, float] = (0.2, 0.9)) -> Shock:
    """The steepest fall of the suction surface's Mach number within ``window`` [x/b_x]: the model's
    on its surface points, the data's between neighbouring taps."""
    c = computed["suction"]
    start = int(np.argmin(c[:, 0]))
    x, m = c[start:, 0], c[start:, 1]
    slope = np.diff(m) / np.maximum(np.diff(x), 1e-12)
    mid = 0.5 * (x[1:] + x[:-1])
    inside = (mid >= window[0]) & (mid <= window[1])
    k = int(np.argmin(np.where(inside, slope, np.inf)))
    # the jump across the model's shock: the Mach number 0.02 b_x either side of the steepest point
    before, after = np.interp([mid[k] - 0.02, mid[k] + 0.02], x, m)
    fall = np.diff(taps.mach)
    j = int(np.argmin(fall))
    xd = 0.5 * (taps.x_over_bx[j] + taps.x_over_bx[j + 1])
    return Shock(float(mid[k]), float(xd), float(0.5 * (taps.x_over_bx[j + 1] - taps.x_over_bx[j])),
                 (float(before), float(after)), (float(taps.mach[j]), float(taps.mach[j + 1])))


def solve(case_dir: Path, level: str, out: Path):
    """Solve the case with the Euler solver into ``out``; (summary, computed surfaces)."""
    from bladegen.app.case import load_case
    from bladegen.app.run.pipeline import run_case

    summary, _ = run_case(load_case(case_dir), out, "euler", level, "tri")
    return summary, computed_surfaces(out)


def plot(computed: dict[str, np.ndarray], taps: dict[str, Taps], path: Path, title: str, found: Shock) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 5.5))
    for name, colour in (("suction", "tab:red"), ("pressure", "tab:blue")):
        c = computed[name]
        ax.plot(c[:, 0], c[:, 1], "-", color=colour, lw=1.6, label=f"bladegen Euler, {name}")
        ax.plot(taps[name].x_over_bx, taps[name].mach, "o", mfc="none", ms=7, mew=1.5, color=colour,
                label=f"measured, {name} (run 42)")
    ax.axvline(found.model, color="tab:red", ls=":", lw=1)
    ax.axvspan(found.data - found.data_half_width, found.data + found.data_half_width, color="tab:red", alpha=0.1,
               label="suction shock: between the taps (data), dotted: model")
    ax.axhline(1.0, color="0.6", lw=0.8)
    ax.set_xlim(-0.02, 1.05)
    ax.set_ylim(0.0, 2.0)
    ax.set_xlabel("x / b_x (axial, leading edge 0, trailing edge 1)")
    ax.set_ylabel("isentropic surface Mach number")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7.5, loc="upper right", ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--level", default="medium", choices=("coarse", "medium", "fine"))
    parser.add_argument("--levels", nargs="*", default=None, help="also the grid convergence over these levels")
    parser.add_argument("--out", default=str(REPO / "validation" / "output"))
    parser.add_argument("--case", default=str(CASE), help="the case to solve (default cases/MARKII; e.g. the case "
                        "`bladegen fit cases/MARKII` writes, whose frame and axial chord are the file's)")
    args = parser.parse_args()
    taps = read_taps()
    errors = tap_position_errors(surfaces(read_profile()), taps)
    print("tap positions against the profile, max |x/b_x(s/S) - printed x/b_x|: "
          + ", ".join(f"{k} {v:.1e}" for k, v in errors.items()))
    assert max(errors.values()) <= TAP_TOLERANCE, "the taps' s/S and x/b_x disagree with the profile"
    levels = [args.level] + [lv for lv in (args.levels or []) if lv != args.level]
    rows = {}
    with tempfile.TemporaryDirectory() as tmp:
        for level in levels:
            summary, computed = solve(Path(args.case), level, Path(tmp) / level)
            found = shock(computed, taps["suction"])
            rows[level] = (summary.flow, agreement(computed, taps, found), found, computed)
    Path(args.out).mkdir(parents=True, exist_ok=True)
    for level in levels:
        s, found, sh, computed = rows[level]
        print(f"Mark II, run 42 (M2 1.04), {level} mesh: {s.cells} cells, converged {s.converged} "
              f"({s.iterations} iterations, {s.residual_drop:.1f} orders, mass error {s.mass_flow_error:.1e}), "
              f"exit Mach {s.exit_mach:.4f}, exit angle {s.exit_flow_angle_deg:.3f} deg, loss Y {s.loss:.4f}")
        if not s.converged:
            print(f"  NOT converged ({s.reason}): the figures below are of the flagged solution")
        for name, a in found.items():
            print(f"  {name:9s} RMS dM {a.rms:.4f}, largest {a.largest:.4f} ({a.taps} taps); away from the shock "
                  f"and the trailing edge RMS {a.away_rms:.4f}, largest {a.away_largest:.4f} ({a.away_taps} taps)")
        print(f"  suction shock (steepest fall): model x/b_x {sh.model:.3f} (M {sh.model_jump[0]:.3f} -> "
              f"{sh.model_jump[1]:.3f}), data {sh.data:.3f} +- {sh.data_half_width:.3f} "
              f"(M {sh.data_jump[0]:.3f} -> {sh.data_jump[1]:.3f})")
    s, found, sh, computed = rows[args.level]
    png = Path(args.out) / f"markii_run42_{args.level}{'' if Path(args.case) == CASE else '_' + Path(args.case).name}.png"
    plot(computed, taps, png, f"Mark II vane (NASA CR-168015), run 42: exit Mach 1.04, axial inlet\nbladegen Euler "
         f"({args.level}, {s.cells} cells) against the measured Ps/PT1 (Re2 2.0e6, Tu 6.5 %)\n"
         f"RMS dM suction {found['suction'].rms:.3f} ({found['suction'].away_rms:.3f} away from the shock), pressure "
         f"{found['pressure'].rms:.3f}" + ("" if s.converged else f"; NOT converged ({s.residual_drop:.1f} orders)"), sh)
    print(f"plot: {png}")
    print(json.dumps({lv: {"converged": r[0].converged, "exit_angle_deg": r[0].exit_flow_angle_deg, "loss": r[0].loss,
                           **{f"{k}_rms": v.rms for k, v in r[1].items()},
                           **{f"{k}_max": v.largest for k, v in r[1].items()},
                           **{f"{k}_away_rms": v.away_rms for k, v in r[1].items()},
                           "shock_model": r[2].model, "shock_data": r[2].data} for lv, r in rows.items()}))


if __name__ == "__main__":
    main()
