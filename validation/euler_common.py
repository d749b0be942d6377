"""Shared piece of the Euler validation scripts: a case's blade, mesh and solution through the
same pipeline functions as `bladegen solve` (clustered points per level, passage mesh, exact
split of the wall faces into the two surfaces)."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bladegen.case import load_case  # noqa: E402
from bladegen.flow import euler_surfaces  # noqa: E402
from bladegen.pipeline import load_blade, passage_spec, surface_points  # noqa: E402
from bladegen.points import cluster  # noqa: E402
from meshing import build_passage_mesh  # noqa: E402
from solver.euler import EulerSettings, FlowConditions, solve_passage  # noqa: E402


def solve_case(case_dir, level, exit_mach=0.80, settings=EulerSettings(progress=False), quads=False):
    """(blade, mesh, result, surfaces) for a case directory at a mesh level.

    surfaces: {'suction'|'pressure': (x, mach_is, p/p01)} sorted by x, for plots and stations.
    """
    case = load_case(case_dir)
    blade = load_blade(case)
    mesh = build_passage_mesh(passage_spec(case, blade, level), level, quads=quads)
    conditions = FlowConditions(blade.inlet_angle, exit_mach, exit_angle_guess_deg=blade.exit_angle)
    result = solve_passage(mesh, conditions, settings)
    points = {s.name: cluster(s, surface_points(case, level)) for s in blade.surfaces()}
    split = euler_surfaces(mesh, result, points)
    surfaces = {}
    for name, data in split.items():
        order = data["x"].argsort()
        surfaces[name] = (data["x"][order], data["mach_is"][order], data["p_over_p01"][order])
    return blade, mesh, result, surfaces
