"""Shared pieces of the Euler validation scripts: build a case's passage mesh and solve it."""

from bladegen.surfaces import load_surfaces
from meshing.passage import PassageSpec
from meshing.passage_mesh import build_passage_mesh
from solver.euler import EulerSettings, FlowConditions, solve_passage

LEVEL_POINTS = {"coarse": 100, "medium": 200, "fine": 400}


def solve_case(case_dir, level, exit_mach=0.80, settings=EulerSettings(progress=False), quads=False):
    """(surfaces, mesh, result) for a case directory at a mesh level."""
    surfaces = load_surfaces(case_dir, points_per_surface=LEVEL_POINTS[level])
    spec = PassageSpec(surfaces.suction, surfaces.pressure, surfaces.pitch, surfaces.inlet_angle,
                       surfaces.exit_angle)
    mesh = build_passage_mesh(spec, level, quads=quads)
    conditions = FlowConditions(surfaces.inlet_angle, exit_mach, exit_angle_guess_deg=surfaces.exit_angle)
    return surfaces, mesh, solve_passage(mesh, conditions, settings)
