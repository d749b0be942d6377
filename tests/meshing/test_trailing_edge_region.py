"""The fixed trailing-edge refinement region (meshing.sizing.TrailingEdgeRegion): smaller cells
inside the band x_te - TRAILING_EDGE_UPSTREAM .. x_te + TRAILING_EDGE_DOWNSTREAM, the mesh
unchanged far from it, and a bad factor refused by name."""

import dataclasses

import numpy as np
import pytest
from helpers.synthetic_blade import a1_like_spec

from meshing.errors import MeshingError
from meshing.passage_mesh import build_passage_mesh, signed_areas
from meshing.quality import mesh_quality
from meshing.sizing import (
    TRAILING_EDGE_BLEND,
    TRAILING_EDGE_DOWNSTREAM,
    TRAILING_EDGE_UPSTREAM,
    TrailingEdgeRegion,
    sizing,
)


def _cells(mesh):
    """Cell centres' x and the side of the equilateral triangle of each cell's area."""
    tri = np.asarray(mesh.triangles).reshape(-1, 3)
    centres = np.asarray(mesh.points)[tri].mean(axis=1)
    return centres[:, 0], np.sqrt(4.0 / np.sqrt(3.0) * np.abs(signed_areas(np.asarray(mesh.points), tri)))


def test_the_region_refines_behind_the_trailing_edge_only():
    """Coarse A1-like passage, factor 0.4: behind the trailing edge (0.1..0.6 b, off the blade's own
    fine field) no cell is larger than 1.25 x 0.4 h_max (measured 0.46; without the region 1.10);
    beyond the band and its blend the median cell is the plain mesh's (within 15 %)."""
    spec = a1_like_spec(100)
    h_max = sizing("coarse").cap(spec.pitch)
    plain = build_passage_mesh(spec, "coarse")
    refined = build_passage_mesh(dataclasses.replace(spec, trailing_edge=TrailingEdgeRegion(0.4)), "coarse")
    x_te = max(spec.suction[:, 0].max(), spec.pressure[:, 0].max())
    inside = lambda x: (x > x_te + 0.1) & (x < x_te + TRAILING_EDGE_DOWNSTREAM - 0.05)
    far = lambda x: x > x_te + TRAILING_EDGE_DOWNSTREAM + TRAILING_EDGE_BLEND + 0.2
    (x0, h0), (x1, h1) = _cells(plain), _cells(refined)
    assert h1[inside(x1)].max() < 1.25 * 0.4 * h_max < 0.5 * h0[inside(x0)].max()
    assert np.median(h1[far(x1)]) == pytest.approx(np.median(h0[far(x0)]), rel=0.15)
    assert len(x1) > len(x0)
    assert mesh_quality(refined).min_angle_deg > 20.0
    assert x_te - TRAILING_EDGE_UPSTREAM > 0.0  # the band starts inside the blade row


@pytest.mark.parametrize("factor", [0.0, -0.5, 1.5, float("nan")])
def test_a_bad_factor_is_refused_by_name(factor):
    with pytest.raises(MeshingError, match="trailing-edge refinement factor"):
        TrailingEdgeRegion(factor)
