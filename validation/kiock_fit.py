"""The Kiock cascade re-expressed by `bladegen fit`, against the four wind tunnels.

    .venv/bin/python validation/kiock_fit.py [--level coarse|medium|fine] [--nodes N ...]

Runs the Kiock coordinate case of validation/kiock.py three ways and one more per node count:
the file as given (its rounded trailing edge closed by the default wedge, no smoothing), the
file smoothed by its rounding error (validation/kiock.py's case), and the blade fitted by
`bladegen fit` (from the unsmoothed file; its surfaces end where the rounding begins, so the
fitted parametric blade has a blunt trailing edge between those two points, which the case
format keeps as the surfaces' own trailing-edge points). Each is solved with the Euler solver
and compared with the measurements as validation/kiock.py does: the mean absolute deviation of
the isentropic surface Mach number, 0.05 <= x/C <= 0.95, averaged over the four tunnels. The
fitted case is in bladegen's frame (leading edge at the origin, axial chords): its points are
mapped back with the coordinate case's frame before they are compared.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import kiock

from bladegen.app.case import load_case
from bladegen.app.review.compare import read_columns
from bladegen.app.fitting import fit_case
from bladegen.app.run.pipeline import run_case
from solver.interface import FlowSummary


def solved(case_dir: Path, level: str, frame: dict) -> tuple[FlowSummary, dict]:
    """(flow summary, mean deviation per surface) of a case solved into its output folder."""
    out = case_dir / "output"
    summary, _ = run_case(load_case(case_dir), out, "euler", level, "tri")
    scale, origin = frame["axial_chord"], np.array(frame["origin"])
    computed = {name: np.column_stack([np.column_stack([c["x"], c["y"]]) * scale + origin, c["mach_is"]])
                for name, c in read_columns(out / "surface.csv").items()}
    found = kiock.deviations(computed, np.zeros(2))
    return summary.flow, {s: float(np.mean([found[(t, s)] for t in kiock.TUNNELS])) for s in ("suction", "pressure")}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--level", default="coarse", choices=("coarse", "medium", "fine"))
    parser.add_argument("--nodes", type=int, nargs="*", default=[4], help="node counts to fit (and the adaptive fit)")
    args = parser.parse_args()
    if not kiock.KIOCK.exists():
        print(f"skipped: {kiock.KIOCK} is absent (the Kiock data live in the team's shared folder)")
        return
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        kiock.write_case(tmp / "as_given", smoothing=0.0)
        kiock.write_case(tmp / "smoothed")
        frame = kiock.computed_frame(tmp / "as_given")
        rows = [("file as given", *solved(tmp / "as_given", args.level, frame)),
                ("file smoothed by its rounding error", *solved(tmp / "smoothed", args.level, frame))]
        source = load_case(tmp / "as_given")
        for nodes in [*args.nodes, None]:
            name = f"fit{nodes or ''}"
            outcome = fit_case(source, tmp / name, 1e-4, nodes)
            counts = "/".join(str(s.nodes.shape[0]) for s in (outcome.result.suction, outcome.result.pressure))
            rms = "/".join(f"{s.quality.rms_deviation:.1e}" for s in (outcome.result.suction, outcome.result.pressure))
            label = f"fitted, {'adaptive' if nodes is None else 'given'} nodes {counts} (RMS {rms} b)"
            rows.append((label, *solved(tmp / name, args.level, frame)))
    print(f"Kiock cascade, Euler {args.level}: mean |M - M_measured| over the four tunnels, 0.05 <= x/C <= 0.95")
    print(f"{'blade':58s}{'converged':>10}{'orders':>8}{'suction':>9}{'pressure':>10}")
    for label, summary, mean in rows:
        print(f"{label:58s}{str(summary.converged):>10}{summary.residual_drop:>8.1f}"
              f"{mean['suction']:>9.4f}{mean['pressure']:>10.4f}")
    print(json.dumps({label: {"converged": s.converged, **m} for label, s, m in rows}))


if __name__ == "__main__":
    main()
