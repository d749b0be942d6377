"""Time to mesh a blade passage at each level, with cell counts and quality.

    .venv/bin/python benchmarks/bench_mesh.py [case_dir ...]    (default: cases/A2)

Blade points per surface follow the level (the case's surface_points scaled by the level's
points factor: 100 / 200 / 400 for the paper's cases), as in `bladegen mesh`. Each level is meshed REPEATS
times in this process; the best wall time of the build (validation + gmsh + assembly) is
printed, and the medium level is checked against the 3 s floor.
"""

import sys
import time

from bladegen.app.case import load_case
from bladegen.app.run.pipeline import case_section, passage_spec, surface_points
from meshing.passage_mesh import build_passage_mesh
from meshing.quality import mesh_quality
from meshing.sizing import LEVELS

REPEATS = 3
MEDIUM_FLOOR_S = 3.0


def bench(case_dir, quads=False):
    previous = None
    case = load_case(case_dir)
    section = case_section(case)
    for level in LEVELS:
        points = surface_points(case, section, level)
        spec = passage_spec(case, section, points)
        points = len(spec.suction)
        times = []
        for _ in range(REPEATS):
            start = time.perf_counter()
            mesh = build_passage_mesh(spec, level, quads=quads)
            times.append(time.perf_counter() - start)
        q = mesh_quality(mesh, min(times))
        ratio = f"{q.n_cells / previous:.2f}" if previous else "-"
        previous = q.n_cells
        print(f"{case_dir} {level:6s} quads={quads!s:5s} points/surface={points:3d} "
              f"cells={q.n_cells:6d} (tri {q.n_triangles}, quad {q.n_quads}) "
              f"ratio={ratio:>4s} nodes={q.n_nodes:6d} min_angle={q.min_angle_deg:.1f} "
              f"max_angle={q.max_angle_deg:.1f} max_aspect={q.max_aspect_ratio:.2f} "
              f"max_size_ratio={q.max_size_ratio:.2f} time={q.time_s:.2f} s")
        if level == "medium" and q.time_s > MEDIUM_FLOOR_S:
            print(f"  SLOW: medium took {q.time_s:.2f} s > {MEDIUM_FLOOR_S} s")


if __name__ == "__main__":
    for case in sys.argv[1:] or ["cases/A2"]:
        bench(case)
        bench(case, quads=True)
