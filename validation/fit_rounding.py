"""The fitted blade's flow against the file's, with the file's rounded trailing edge kept and left out.

    PYTHONPATH=. .venv/bin/python validation/fit_rounding.py [A2] [--level coarse]

The file is the paper blade as a drawing office would publish it (tests/helpers/real_blade.py: a
circular rounding of radius 0.01 b grafted on, 404 points in mm rounded to 0.01 mm). It is solved
three ways with the Euler solver at the case's default flow (exit Mach 0.8): the coordinate case as
given (its rounding closed by the default wedge), the fit as `bladegen fit` writes it (the rounding kept
as a [trailing_edge] circle, both surfaces fitted ending G2 on it, bladegen.fit.engine.joined_fit, and
checked by bladegen.app.fitting.rounding_that_keeps_the_fit; or refused, and the row says why), and the
fit with the rounding left out (the refusal forced: its surfaces end where the rounding begins). Per surface it prints the sum of |second differences| of the isentropic surface Mach number
interpolated on a uniform x grid (GRID points over 0.05..0.95 axial chords: the smoothness, issue 24)
and the exit flow angle.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.append(str(REPO / "tests"))  # after the packages: tests/solver would shadow solver

from helpers import CASES  # noqa: E402 - after sys.path.insert
from helpers.real_blade import write_real_case  # noqa: E402 - after sys.path.insert

import bladegen.app.fitting as fitting  # noqa: E402 - after sys.path.insert
import bladegen.fit.engine as engine  # noqa: E402 - after sys.path.insert
from bladegen.app.case import load_case  # noqa: E402 - after sys.path.insert
from bladegen.app.review.compare import read_columns  # noqa: E402 - after sys.path.insert
from bladegen.app.run.pipeline import case_section, run_case  # noqa: E402 - after sys.path.insert

GRID = np.linspace(0.05, 0.95, 181)
"""The uniform x grid of the smoothness measure [axial chords]."""


def roughness(x: np.ndarray, mach: np.ndarray) -> float:
    """sum |M_{i+1} - 2 M_i + M_{i-1}| of the Mach number interpolated linearly on GRID."""
    order = np.argsort(x)
    m = np.interp(GRID, x[order], mach[order])
    return float(np.sum(np.abs(np.diff(m, 2))))


def solved(case_dir: Path, level: str) -> tuple[object, dict[str, float]]:
    """(flow summary, roughness per surface) of a case solved into its output folder."""
    out = case_dir / "output"
    summary, _ = run_case(load_case(case_dir), out, "euler", level, "tri")
    columns = read_columns(out / "surface.csv")
    return summary.flow, {name: roughness(c["x"], c["mach_is"]) for name, c in columns.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("blade", nargs="?", default="A2", choices=("A1", "A2", "B1", "B2"))
    parser.add_argument("--level", default="coarse", choices=("coarse", "medium", "fine"))
    args = parser.parse_args()
    case = load_case(CASES / args.blade)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        source = write_real_case(tmp / "file", case_section(case), case.blade.cascade)
        kept = fitting.fit_case(load_case(source), tmp / "kept", 1e-4, None)
        refusal = engine.rounding_refusal
        engine.rounding_refusal = lambda rounding, surfaces: "left out for this comparison"
        try:
            fitting.fit_case(load_case(source), tmp / "left_out", 1e-4, None)
        finally:
            engine.rounding_refusal = refusal
        written = kept.result
        label = ("fit, rounding kept" if written.rounding is not None
                 else f"fit, rounding refused ({written.rounding_note})")
        rows = [("file (closed by default)", *solved(source, args.level)),
                (label, *solved(tmp / "kept", args.level)),
                ("fit, rounding left out", *solved(tmp / "left_out", args.level))]
    if written.rounding is not None:
        rounding = written.rounding
        print(f"fitted circle: r = {rounding.radius:.4f} b, RMS {rounding.rms:.2g} b, {rounding.points} points")
        print("the written blade's largest distance from the fitted points: " + ", ".join(
            f"{name} {getattr(written, name).quality.max_deviation:.2g} b" for name in ("suction", "pressure")))
    print("bladegen fit writes: " + ("the rounding kept" if written.rounding is not None
                                     else f"the rounding left out ({written.rounding_note})"))
    print(f"{args.blade} real file, Euler {args.level}: sum |second differences| of M on {GRID.size} x, "
          f"{GRID[0]:g}..{GRID[-1]:g}")
    file_rough, file_angle = rows[0][2], rows[0][1].exit_flow_angle_deg
    print(f"{'blade':34s}{'conv':>6}{'iter':>6}{'suction':>9}{'x':>6}{'pressure':>10}{'x':>6}{'exit deg':>10}{'diff':>7}")
    for name, flow, rough in rows:
        ratios = [file_rough[s] / rough[s] for s in ("suction", "pressure")]
        print(f"{name[:34]:34s}{str(flow.converged):>6}{flow.iterations:>6}{rough['suction']:>9.4f}{ratios[0]:>6.1f}"
              f"{rough['pressure']:>10.4f}{ratios[1]:>6.1f}{flow.exit_flow_angle_deg:>10.2f}"
              f"{flow.exit_flow_angle_deg - file_angle:>+7.2f}")


if __name__ == "__main__":
    main()
