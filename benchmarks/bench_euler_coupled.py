"""Coupled Euler + boundary-layer solution (solver.interaction.euler_coupling) of A2 on the medium
mesh, against its inviscid Euler solve (goal: the coupled solution in at most 2x the inviscid
solve, issue 21).

    .venv/bin/python benchmarks/bench_euler_coupled.py [exit_mach] [level] [--direct] [--fresh]

A2 at exit Mach 0.8 (default: the paper's, with a supersonic pocket on the suction surface) or
the given one, Re 8e5, Tu 1 %, medium mesh (200 points a surface, as the pipeline builds it). The
inviscid solve is the application's (bladegen.app.run.sequencing.solve_levels: medium by grid
sequencing from meshing.sizing.START_LEVEL, its meshing not timed), or with ``--direct`` a direct
solve of the level's mesh. The coupling's warm solves take the inviscid solve's Passage and LU
factors (solver.euler.sequencing's ``keep_passage``), or with ``--fresh`` build their own. Prints
the inviscid solve (wall and CPU time, iterations), the coupling after it (wall and CPU time; per
outer step the Newton iterations of the layers, the Euler iterations of the warm-started solve and
the interface residual), the ratios to the inviscid solve, the mass balance and the profile loss. One run: time it on an idle machine.
"""

import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))


def main(exit_mach: float = 0.8, level: str = "medium", direct: bool = False, fresh: bool = False) -> None:
    from bladegen.app.case import load_case
    from bladegen.app.run.pipeline import case_section, passage_spec
    from bladegen.app.run.sequencing import solve_levels
    from bladegen.points import MIN_CLUSTERED_POINTS, cluster
    from meshing.passage_mesh import build_passage_mesh
    from meshing.sizing import blade_points
    from solver.boundary_layer import ViscousConditions
    from solver.euler import EulerSettings, EulerFlowConditions
    from solver.euler.sequencing import seed_settings, solve_sequenced
    from solver.interaction.euler_coupling import solve_euler_coupled

    case = load_case(REPO / "cases" / "A2")
    section = case_section(case)
    meshes = []
    for name in (level,) if direct else solve_levels("euler", level):
        points = {s.name: cluster(s, max(blade_points(name, 200), MIN_CLUSTERED_POINTS)) for s in section.surfaces()}
        meshes.append(build_passage_mesh(passage_spec(case, section, points), name))
    mesh = meshes[-1]
    flow = EulerFlowConditions(section.inlet_angle, exit_mach, exit_angle_guess_deg=section.exit_angle)
    settings = EulerSettings(progress=False)
    wall, cpu = time.perf_counter(), time.process_time()
    ladder = solve_sequenced(meshes, flow, settings, first_settings=seed_settings(settings) if len(meshes) > 1
                             else None, keep_passage=not fresh)
    inviscid = ladder.result
    inv_wall, inv_cpu = time.perf_counter() - wall, time.process_time() - cpu
    conditions = ViscousConditions(reynolds=8e5, turbulence_intensity=1.0, exit_mach=exit_mach,
                                   pitch=float(mesh.pitch), exit_angle=inviscid.exit_flow_angle_deg)
    wall, cpu = time.perf_counter(), time.process_time()
    result = solve_euler_coupled(mesh, flow, conditions, inviscid=inviscid, passage=ladder.passage)
    cou_wall, cou_cpu = time.perf_counter() - wall, time.process_time() - cpu
    route = "direct" if len(meshes) == 1 else f"sequenced from {solve_levels('euler', level)[0]}"
    route += "; the coupling on a new Passage" if fresh else "; the coupling on its Passage and LU factors"
    print(f"A2 {level}, {inviscid.cells} cells, exit Mach {exit_mach:g}, Re 8e5, Tu 1 %, the inviscid solve {route}")
    print(f"inviscid Euler: {inv_wall:.2f} s wall, {inv_cpu:.2f} s CPU, {inviscid.iterations} iterations")
    for k, step in enumerate(result.steps, 1):
        print(f"  outer step {k}: Newton {step.newton_iterations} iterations, Euler {step.euler_iterations} "
              f"iterations, interface residual {step.interface_residual:.2e} V2")
    euler_its = sum(s.euler_iterations for s in result.steps)
    newton_its = sum(s.newton_iterations for s in result.steps)
    print(f"coupling after it: {cou_wall:.2f} s wall, {cou_cpu:.2f} s CPU, {euler_its} Euler iterations + "
          f"{result.polish_iterations} of the polish, {newton_its} Newton iterations; "
          f"converged {result.converged} ({result.coupled.message})")
    print(f"coupled solution in all (inviscid + coupling): {(inv_wall + cou_wall) / inv_wall:.2f} x the inviscid "
          f"solve's wall time, {(inv_cpu + cou_cpu) / inv_cpu:.2f} x its CPU time; the coupling alone "
          f"{cou_wall / inv_wall:.2f} x (wall)")
    print(f"mass balance (out - in - injected)/in {result.mass_balance_error:.1e}, injected/in "
          f"{result.injected_fraction:.4f}; profile loss Y {result.coupled.boundary_layers.profile_loss.total_pressure_loss:.5f}")


if __name__ == "__main__":
    arguments = [a for a in sys.argv[1:] if a not in ("--direct", "--fresh")]
    main(*(float(a) if i == 0 else a for i, a in enumerate(arguments)), direct="--direct" in sys.argv[1:],
         fresh="--fresh" in sys.argv[1:])
