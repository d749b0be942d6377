"""Shared piece of the Euler validation scripts: a case's blade, mesh and solution through the
same pipeline functions as `bladegen solve` (clustered points per level, passage mesh, exact
split of the wall faces into the two surfaces)."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import dataclasses

from bladegen.app.case import load_case
from bladegen.app.run.pipeline import evaluate
from solver.euler import EulerSettings


def solve_case(case_dir, level, exit_mach=0.80, settings=EulerSettings(progress=False), quads=False):
    """(blade, mesh, result, surfaces) for a case directory at a mesh level.

    surfaces: {'suction'|'pressure': (x, mach_is, p/p01)} sorted by x, for plots and stations.
    """
    case = load_case(case_dir)
    case = dataclasses.replace(case, flow=dataclasses.replace(case.flow, exit_mach=exit_mach),
                               solver=dataclasses.replace(case.solver, settings={"euler": settings}))
    run = evaluate(case, "euler", level, "quad" if quads else "tri")
    surfaces = {}
    for name, flow in run.solution.surfaces.items():
        order = flow.x.argsort()
        surfaces[name] = (flow.x[order], flow.mach_is[order], flow.p_over_p01[order])
    return run.section, run.mesh, run.solution.result, surfaces
