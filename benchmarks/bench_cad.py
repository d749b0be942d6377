"""CAD export benchmarks: what blade.step + blade.iges add to `bladegen design` (issue 22: at most
0.1 s), and the stacked blade to STEP and STL (at most 5 s for three sections).

Run: .venv/bin/python benchmarks/bench_cad.py   (prints its figures; median of 5 runs each)
"""

from __future__ import annotations

import statistics
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from bladegen.app.case import load_case  # noqa: E402 - after sys.path.insert
from bladegen.section_builder import build_section  # noqa: E402 - after sys.path.insert
from meshing.cad import write_profile  # noqa: E402 - after sys.path.insert

RUNS = 5


def median_time(fn) -> float:
    times = []
    for _ in range(RUNS):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def bench_design(name: str) -> None:
    """What `design` adds: the B-spline conversion and the gmsh session writing both files."""
    case = load_case(REPO / "cases" / name)
    section = build_section(case.blade, case.name, case.source)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        cad = median_time(lambda: write_profile([c.curve for c in section.cad_curves()],
                                                [out / "blade.step", out / "blade.iges"]))
    print(f"{name}: blade.step + blade.iges add {cad * 1e3:.1f} ms to design")




def bench_stack(name: str) -> None:
    """The three-section stack to blade3d.step and blade3d.stl (sections built, checked, placed,
    lofted and meshed; sections.csv and stack.json included, pictures not)."""
    from bladegen.app.stack.command import run_stack
    from bladegen.app.stack.case import load_stack

    spec = load_stack(REPO / "cases" / name)
    with tempfile.TemporaryDirectory() as tmp:
        seconds = median_time(lambda: run_stack(spec, Path(tmp), plots=False))
        result = run_stack(spec, Path(tmp), plots=False)
    print(f"{name}: {len(result.sections)} sections to STEP + STL in {seconds:.2f} s "
          f"({result.loft.triangles} STL triangles)")


if __name__ == "__main__":
    for case_name in ("A2", "A2_coordinates"):
        bench_design(case_name)
    bench_stack("A2_stacked")
