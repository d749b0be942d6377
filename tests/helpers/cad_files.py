"""CAD files read back by gmsh (OpenCASCADE): every curve sampled at equally spaced parameters."""

from __future__ import annotations

import numpy as np

from meshing.session import gmsh_session


def read_curves(path, samples: int, unit: str = "MM"):
    """Every curve of a STEP/IGES file: (tag, (lo, hi), parameters, points, curvature magnitude)
    at ``samples`` parameters in [lo, hi], lengths in ``unit``; and the number of faces."""
    with gmsh_session("read") as gmsh:
        gmsh.option.setString("Geometry.OCCTargetUnit", unit)
        gmsh.model.occ.importShapes(str(path))
        gmsh.model.occ.synchronize()
        curves = []
        for _, tag in gmsh.model.getEntities(1):
            lo, hi = (float(b[0]) for b in gmsh.model.getParametrizationBounds(1, tag))
            t = np.linspace(lo, hi, samples)
            points = np.reshape(gmsh.model.getValue(1, tag, t), (-1, 3))[:, :2]
            curves.append((tag, (lo, hi), t, points, np.asarray(gmsh.model.getCurvature(1, tag, t))))
        faces = len(gmsh.model.getEntities(2))
    return curves, faces
