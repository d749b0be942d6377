"""2D compressible Euler solver for periodic blade passages (cell-centred, implicit).

The names below are imported on first use, so that a registry module of the package
(``solver.euler.registry``) can be read without loading scipy.sparse, meshio and MKL.
"""

from bladegen.lazy import lazy_exports

EXPORTS = {"EulerInputError": "errors", "EulerResult": "solve", "EulerSettings": "conditions",
           "EulerFlowConditions": "conditions", "MeshError": "errors", "WallFaces": "postprocess",
           "solve_passage": "solve", "solve_sequenced": "sequencing", "write_flow_vtu": "output"}
__all__ = sorted(EXPORTS)
__getattr__ = lazy_exports(__name__, EXPORTS)
