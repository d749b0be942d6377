"""Boundary layer: time for both surfaces of one A2 solution (goal <= 50 ms), median of repeats.

    .venv/bin/python benchmarks/bench_boundary_layer.py [euler|panel] [coarse|medium|fine]

The inviscid solution comes from the run pipeline (bladegen.app.run.pipeline.evaluate, solved once,
not timed). Two calls are timed: solve_boundary_layers (stagnation split, both marches and the
profile loss) and the application's bladegen.app.viscous.inputs.boundary_layers, which adds the inputs
from the flow solution (scaling to axial chords, the checks), the trailing-edge region and the
warnings: what `bladegen run` and `bladegen bl` spend on the boundary layers besides the files.
"""

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "validation"))

from boundary_layer_common import boundary_layer, boundary_layer_inputs

from solver.boundary_layer import BoundaryLayerSettings, solve_boundary_layers

REPEATS = 30


def median_ms(call) -> tuple[float, float]:
    call()  # warm-up (imports, registries)
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return 1e3 * float(np.median(times)), 1e3 * min(times)


def main() -> None:
    solver = sys.argv[1] if len(sys.argv) > 1 else "euler"
    level = sys.argv[2] if len(sys.argv) > 2 else "coarse"
    surfaces, conditions = boundary_layer_inputs("A2", 8e5, 1.0, solver, level)
    n = {k: v.s.size for k, v in surfaces.items()}
    for transition in ("abu_ghannam_shaw", "mayle", "en"):
        settings = BoundaryLayerSettings(transition=transition)
        for label, call in (("solve_boundary_layers", lambda settings=settings: solve_boundary_layers(surfaces, conditions, settings)),
                            ("app boundary_layers", lambda settings=settings: boundary_layer("A2", 8e5, 1.0, solver, level,
                                                                           settings=settings))):
            median, best = median_ms(call)
            print(f"A2 {solver} {level} ({n['suction']}+{n['pressure']} points), Re 8e5, Tu 1 %, {transition:16s} "
                  f"{label:22s}: median {median:6.1f} ms, min {best:6.1f} ms over {REPEATS} repeats")


if __name__ == "__main__":
    main()
