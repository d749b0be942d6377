"""The run pipeline: design -> mesh -> solve, each stage reused when its inputs are unchanged.

This is the only place (with the command line) that knows bladegen, meshing and solver together.
Every stage writes its files through a staging directory, so a failure or Ctrl-C leaves the
previous outputs as they were.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import stages
from .blade import build_blade
from .case import Case
from .design import DESIGN_OUTPUTS, write_design
from .analysis import analyse
from .points import cluster
from .staging import staged_outputs
from .writers import write_json

LEVEL_POINT_FACTOR = {"coarse": 0.5, "medium": 1.0, "fine": 2.0}
MESH_OUTPUTS = ("mesh.msh", "mesh.vtu", "mesh.su2", "mesh_quality.json", "mesh.png", "passage_mesh.npz")


@dataclass
class StageResult:
    name: str
    digest: str
    reused: bool
    seconds: float


def load_blade(case: Case):
    """The case's blade: parametric (splines) or imported from a coordinate file."""
    if case.coordinates is not None:
        from .imported import build_imported_blade

        return build_imported_blade(case)
    return build_blade(case)


def design_stage(case: Case, out_dir: Path):
    """Build the blade; write the geometry outputs unless they are current."""
    start = time.perf_counter()
    key = stages.design_digest(case)
    blade = load_blade(case)
    reused = stages.is_current(out_dir, "design", key)
    if not reused:
        if case.coordinates is not None:
            from .imported import analyse_imported, write_imported_design

            write_imported_design(blade, analyse_imported(blade), out_dir)
        else:
            write_design(blade, analyse(blade), out_dir)
        stages.record(out_dir, "design", key, DESIGN_OUTPUTS)
    return blade, StageResult("design", key, reused, time.perf_counter() - start)


def surface_points(case: Case, level: str) -> int:
    return max(20, int(round(case.mesh.surface_points * LEVEL_POINT_FACTOR[level])))


def passage_spec(case: Case, blade, level: str):
    from meshing import PassageSpec

    count = surface_points(case, level)
    return PassageSpec(
        suction=cluster(blade.suction, count).xy,
        pressure=cluster(blade.pressure, count).xy,
        pitch=blade.pitch,
        inlet_angle=blade.inlet_angle,
        exit_angle=blade.exit_angle,
        upstream=case.mesh.upstream,
        downstream=case.mesh.downstream,
    )


def save_mesh(mesh, path: Path) -> None:
    np.savez(path, points=mesh.points, triangles=mesh.triangles, quads=mesh.quads,
             periodic_pairs=mesh.periodic_pairs, pitch=mesh.pitch,
             **{f"edges_{k}": v for k, v in mesh.boundary_edges.items()})


def load_mesh(path: Path):
    from meshing import PassageMesh

    with np.load(path) as data:
        edges = {k[len("edges_"):]: data[k] for k in data.files if k.startswith("edges_")}
        return PassageMesh(data["points"], data["triangles"], data["quads"], edges,
                           data["periodic_pairs"], float(data["pitch"]))


def mesh_stage(case: Case, blade, design: StageResult, level: str, elements: str, out_dir: Path):
    """Mesh the passage; reuse the stored mesh when design and mesh settings are unchanged."""
    from meshing import build_passage_mesh, mesh_quality, plot_mesh, write_mesh

    start = time.perf_counter()
    key = stages.mesh_digest(case, design.digest, level, elements)
    if stages.is_current(out_dir, "mesh", key):
        return load_mesh(out_dir / "passage_mesh.npz"), StageResult("mesh", key, True, time.perf_counter() - start)
    mesh = build_passage_mesh(passage_spec(case, blade, level), level, quads=(elements == "quad"))
    elapsed = time.perf_counter() - start
    quality = mesh_quality(mesh, time_s=elapsed)
    quality.update({"level": level, "elements": elements})
    with staged_outputs(out_dir) as stage:
        for name in ("mesh.msh", "mesh.vtu", "mesh.su2"):
            write_mesh(mesh, stage / name)
        write_json(quality, stage / "mesh_quality.json")
        plot_mesh(mesh, stage / "mesh.png", title=f"{case.name}: {level} {elements} mesh, {quality['n_cells']} cells")
        save_mesh(mesh, stage / "passage_mesh.npz")
    stages.record(out_dir, "mesh", key, MESH_OUTPUTS)
    return mesh, StageResult("mesh", key, False, time.perf_counter() - start)
