"""flow.vtu output (read back with meshio) and the three plots (written, non-blank PNGs)."""

import matplotlib.image as mpimg
import meshio
import numpy as np
import pytest
from helpers.synthetic_passages import plate_cascade

from solver.euler import EulerSettings, EulerFlowConditions, solve_passage
from solver.euler.output import cell_mach, write_flow_vtu
from solver.flow_pictures import (
    plot_convergence,
    plot_mach_contours,
    plot_surface_mach,
)


@pytest.fixture(scope="module", params=["triangle", "quad"])
def solved(request):
    mesh = plate_cascade(n_up=4, n_blade=8, n_down=4, ny=4, cell=request.param)
    result = solve_passage(mesh, EulerFlowConditions(0.0, 0.6), EulerSettings(max_iterations=10, progress=False))
    return mesh, result


def test_vtu_round_trip(solved, tmp_path):
    mesh, result = solved
    path = tmp_path / "flow.vtu"
    write_flow_vtu(mesh, result, path)
    back = meshio.read(path)
    assert sum(len(block.data) for block in back.cells) == result.cells
    for name, expected in (("density", result.rho), ("pressure", result.p), ("entropy", result.entropy),
                           ("mach", cell_mach(result))):
        assert np.array_equal(np.concatenate(back.cell_data[name]), expected)
    velocity = np.concatenate(back.cell_data["velocity"])
    assert np.array_equal(velocity[:, 0], result.u) and np.array_equal(velocity[:, 1], result.v)


def test_plots_are_written(solved, tmp_path):
    mesh, result = solved
    paths = [tmp_path / name for name in ("surface.png", "mach.png", "convergence.png")]
    wall = result.wall
    order = np.argsort(wall.midpoints[:, 0])
    plot_surface_mach({"wall": (wall.midpoints[order, 0], wall.mach_is[order], wall.p_over_p01[order])}, paths[0],
                      "plates")
    plot_mach_contours(mesh, result, paths[1])
    plot_convergence(result, paths[2])
    for path in paths:
        image = mpimg.imread(path)
        assert image.shape[0] > 300 and image[..., :3].std() > 0.05
