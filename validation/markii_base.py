"""The Mark II vane's blunt base at exit Mach 1.04: what the surface Mach number's spike is (issue 25).

    .venv/bin/python validation/markii_base.py [--levels coarse medium fine] [--out DIR]

The Euler surface Mach number of cases/MARKII (validation/markii.py) rises to about M 1.75 on the
suction side of the trailing-edge closure and has a bump near x/b_x 0.96. This script measures,
per level, on the suction surface from x/b = START (M 1.22-1.24, already supersonic) to the closure's
shock (the largest fall of M past the corner):

- the wall's turning theta_0 - theta (theta the direction of the wall, from the face midpoints of
  surface.csv, central differences) against the Prandtl-Meyer angle nu(M) - nu(M_0)
  (solver.gas.prandtl_meyer). Along a wall in a simple wave the two are equal: where they agree the
  surface Mach number is the inviscid answer of the wall's shape, not a numerical wiggle;
- the bump and the dip before the corner (in BUMP_WINDOW: the largest fall of M below the largest M
  before it);
- M at fixed arc lengths past the corner (the base's suction-side corner, the closure's start), the
  spike (the largest M past the corner) against the Prandtl-Meyer prediction at its face, and the
  closure shock's position and jump;
- the directions of the table's chords near the corner against the wall's (the interpolant's).

It writes markii_base.png: the wall's direction against the table's chords, and the surface Mach
number along the closure on each level with the Prandtl-Meyer prediction from the wall's turning.
Measured (2026-12-21, coarse / medium / fine / finer, 9k-72k cells; docs/euler.md, Mark II, "The
spike at the blunt base"). With the table's corner facet (point 31) in the case: the wall's
direction overshot the chords by up to 2.5 deg upstream of the facet, and the flow followed it by
Prandtl-Meyer within 0.75 / 0.35 / 0.45 / 0.18 deg: the bump M 1.285-1.290 at x/b_x 0.965 and the
dip 1.164-1.151 at 0.98 on every level; M 0.06 b_x past the corner 1.661 / 1.669 / 1.670 / 1.670
(converged; the wall is smooth there, no corner singularity); the spike 1.756 / 1.732 / 1.803 /
1.732, the face before the closure shock 0.052 / 0.026 / 0.091 / 0.014 above Prandtl-Meyer (one
face, no trend with the level). With the facet left to the base (cases/MARKII now): no dip (M falls
at most 0.004), Prandtl-Meyer within 0.31 / 0.09 / 0.39 / 0.06 deg, M 0.06 b_x past the corner
1.499 / 1.4985 / 1.498 / 1.498, the spike 1.672 / 1.679 / 1.744 / 1.653 (0.046 / 0.048 / 0.092 /
0.000 above Prandtl-Meyer), the closure shock 0.099-0.102 b_x past the corner.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "validation"))
import markii  # noqa: E402 - after sys.path.insert
from solver.gas import prandtl_meyer  # noqa: E402 - after sys.path.insert

START = 0.93  # [x/b, the case's axial chord, 0.09 % under b_x] the Prandtl-Meyer comparison starts here (M 1.22-1.24)
BUMP_WINDOW = (0.94, 0.985)  # [x/b] where the bump and the dip lay (the case with the corner facet)
PAST_CORNER = (0.02, 0.04, 0.06)  # [b] arc lengths past the corner where M is reported


@dataclass(frozen=True)
class Wall:
    """The suction surface as solved: face midpoints x, y [b], arc length s [b], isentropic Mach."""

    x: np.ndarray
    y: np.ndarray
    s: np.ndarray
    mach: np.ndarray

    @property
    def direction_deg(self) -> np.ndarray:
        """theta [deg], the direction of the wall (LE -> TE), central differences of the midpoints."""
        return np.degrees(np.arctan2(np.gradient(self.y), np.gradient(self.x)))


def read_wall(out_dir: Path) -> Wall:
    """The suction surface of surface.csv in ``out_dir``."""
    from bladegen.app.review.compare import read_columns

    c = read_columns(out_dir / "surface.csv")["suction"]
    return Wall(c["x"], c["y"], c["s"], c["mach_is"])


def corner() -> np.ndarray:
    """The base's suction-side corner (the closure's start) in bladegen's frame [b]."""
    from bladegen.app.case import load_case
    from bladegen.app.run.pipeline import case_section

    section = case_section(load_case(markii.CASE))
    return section.closure.separation[0 if section.suction_is_upper else 1]


@dataclass(frozen=True)
class BaseFigures:
    """One level's figures (module text); Mach numbers isentropic, angles in degrees."""

    bump: tuple[float, float]
    """(x/b_x, M) of the bump: the largest M before the dip."""
    dip: tuple[float, float]
    """(x/b_x, M) of the dip: where M has fallen most below the largest M before it, in BUMP_WINDOW
    before the corner (the bump itself when M does not fall there)."""
    past_corner: tuple[float, ...]
    """M at PAST_CORNER arc lengths past the corner."""
    peak: tuple[float, float]
    """(arc length past the corner [b], M) of the largest M past the corner: the spike."""
    peak_excess: float
    """The spike's M above the Prandtl-Meyer prediction from the wall's turning at its face."""
    shock_s: float
    """The closure shock's position: arc length past the corner, half-way between the two faces of
    the largest fall of M [b]."""
    shock_jump: tuple[float, float]
    """M at the faces either side of that fall."""
    turning: float
    """The wall's turning from START to the face before the spike (theta_0 - theta)."""
    largest_pm_difference: float
    """max |(theta_0 - theta) - (nu(M) - nu(M_0))| from START to the face before the spike."""


def _mach_of_nu(nu: np.ndarray) -> np.ndarray:
    """Supersonic M with prandtl_meyer(M) = nu [rad] (a monotone table, M 1..4, step 1e-5)."""
    table = np.linspace(1.0, 4.0, 300_001)
    return np.interp(nu, prandtl_meyer(table), table)


def figures(wall: Wall, s_corner: float) -> BaseFigures:
    """The figures of one solved wall; ``s_corner`` the corner's arc length [b]."""
    i0 = int(np.argmin(np.abs(wall.x - START)))
    past = np.nonzero(wall.s > s_corner)[0]
    k = past[int(np.argmax(wall.mach[past]))]
    j = past[int(np.argmin(np.diff(wall.mach[past])))]
    theta, nu = wall.direction_deg, np.degrees(prandtl_meyer(wall.mach))
    turn = theta[i0] - theta
    difference = np.abs(turn[i0:k] - (nu[i0:k] - nu[i0]))
    window = np.nonzero((wall.x >= BUMP_WINDOW[0]) & (wall.x <= BUMP_WINDOW[1]) & (wall.s < s_corner))[0]
    fall = np.maximum.accumulate(wall.mach[window]) - wall.mach[window]
    d = window[int(np.argmax(fall))]
    b = window[int(np.argmax(wall.mach[window[window <= d]]))]
    return BaseFigures((float(wall.x[b]), float(wall.mach[b])), (float(wall.x[d]), float(wall.mach[d])),
                       tuple(float(np.interp(s_corner + a, wall.s, wall.mach)) for a in PAST_CORNER),
                       (float(wall.s[k] - s_corner), float(wall.mach[k])),
                       float(wall.mach[k] - _mach_of_nu(np.radians(nu[i0] + turn[k]))),
                       float(0.5 * (wall.s[j] + wall.s[j + 1]) - s_corner),
                       (float(wall.mach[j]), float(wall.mach[j + 1])), float(turn[k - 1]), float(difference.max()))


def corner_arc_length(wall: Wall, point: np.ndarray) -> float:
    """Arc length of the wall at the face midpoint nearest ``point``, corrected along the wall [b]."""
    k = int(np.argmin(np.hypot(wall.x - point[0], wall.y - point[1])))
    tangent = np.array([wall.x[min(k + 1, wall.x.size - 1)] - wall.x[k - 1], wall.y[min(k + 1, wall.y.size - 1)]
                        - wall.y[k - 1]])
    tangent /= np.linalg.norm(tangent)
    return float(wall.s[k] + np.dot(point - np.array([wall.x[k], wall.y[k]]), tangent))


def table_chords(s_of, count: int = 4) -> list[tuple[float, float]]:
    """(arc length of the chord's middle [b], direction [deg]) of the table's last ``count`` suction
    chords, in bladegen's frame; ``s_of(point)`` gives a point's arc length on the wall."""
    from bladegen.app.case import load_case
    from bladegen.app.run.pipeline import case_section

    section = case_section(load_case(markii.CASE))
    loop = markii.selig_loop(markii.surfaces(markii.read_profile()))  # the table's, point 31 first
    points = (loop - section.frame.origin) / section.frame.axial_chord
    chords = []
    for a, b in zip(points[1:count + 1], points[:count]):  # upstream point a, downstream b
        d = b - a
        chords.append((0.5 * (s_of(a) + s_of(b)), float(np.degrees(np.arctan2(d[1], d[0])))))
    return chords


def plot(walls: dict[str, Wall], s_corner: dict[str, float], chords, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 8), sharex=True)
    for level, wall in walls.items():
        s = wall.s - s_corner[level]
        keep = (s > -0.2) & (s < 0.14)
        top.plot(s[keep], wall.direction_deg[keep], "-", lw=1.2, label=f"wall (interpolant), {level}")
        i0 = int(np.argmin(np.abs(wall.x - START)))
        turn = wall.direction_deg[i0] - wall.direction_deg
        predicted = _mach_of_nu(prandtl_meyer(wall.mach[i0]) + np.radians(turn))
        line, = bottom.plot(s[keep], wall.mach[keep], "-", lw=1.2, label=f"Euler surface Mach, {level}")
        bottom.plot(s[keep], predicted[keep], ":", color=line.get_color(), lw=1.5,
                    label=f"Prandtl-Meyer from the wall's turning, {level}")
    for k, (sc, angle) in enumerate(chords):
        sc -= next(iter(s_corner.values()))
        top.plot([sc], [angle], "ks", ms=6, label="the table's chords (Table II)" if k == 0 else None)
    for ax in (top, bottom):
        ax.axvline(0.0, color="0.4", lw=0.8, ls="--")
        ax.grid(alpha=0.3)
    top.text(0.002, top.get_ylim()[0] + 1.0, "corner: the closure starts", fontsize=8)
    top.set_ylabel("wall direction theta [deg]")
    top.set_title("Mark II suction surface at its blunt base: the wall's direction and the surface Mach number\n"
                  "(arc length past the base's suction corner; the closure wedge starts at 0)", fontsize=9)
    bottom.set_ylabel("isentropic surface Mach number")
    bottom.set_xlabel("arc length past the suction corner [b_x]")
    top.legend(fontsize=7.5, loc="lower left")
    bottom.legend(fontsize=7.5, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--levels", nargs="*", default=["coarse", "medium", "fine"])
    parser.add_argument("--out", default=str(REPO / "validation" / "output"))
    args = parser.parse_args()
    point = corner()
    walls, s_corner = {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        for level in args.levels:
            summary, _ = markii.solve(markii.CASE, level, Path(tmp) / level)
            walls[level] = read_wall(Path(tmp) / level)
            s_corner[level] = corner_arc_length(walls[level], point)
            f = figures(walls[level], s_corner[level])
            s = summary.flow
            print(f"{level}: {s.cells} cells, converged {s.converged}, exit angle {s.exit_flow_angle_deg:.3f} deg, "
                  f"loss Y {s.loss:.4f}")
            print(f"  bump M {f.bump[1]:.3f} at x/b_x {f.bump[0]:.4f}, dip M {f.dip[1]:.3f} at {f.dip[0]:.4f}")
            print("  past the corner: " + ", ".join(f"{a:.2f} b: M {m:.4f}" for a, m in zip(PAST_CORNER, f.past_corner))
                  + f"; spike M {f.peak[1]:.3f} at {f.peak[0]:.4f} b ({f.peak_excess:+.3f} above Prandtl-Meyer); "
                  f"closure shock at {f.shock_s:.4f} b, M {f.shock_jump[0]:.3f} -> {f.shock_jump[1]:.3f}")
            print(f"  wall turning from x/b_x {START} to the face before the spike {f.turning:.2f} deg; largest "
                  f"|turning - (nu - nu_0)| there {f.largest_pm_difference:.2f} deg")
    finest = list(walls)[-1]
    chords = table_chords(lambda p: corner_arc_length(walls[finest], p))
    print("the table's last suction chords (arc length past the corner [b], direction [deg]): "
          + ", ".join(f"({sc - s_corner[finest]:+.4f}, {a:.2f})" for sc, a in chords))
    Path(args.out).mkdir(parents=True, exist_ok=True)
    png = Path(args.out) / "markii_base.png"
    plot(walls, s_corner, chords, png)
    print(f"plot: {png}")


if __name__ == "__main__":
    main()
