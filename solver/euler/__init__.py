"""2D compressible Euler solver for periodic blade passages (cell-centred, implicit)."""

from .conditions import EulerSettings, FlowConditions
from .errors import EulerInputError, MeshError
from .output import write_flow_vtu
from .postprocess import WallFaces
from .solve import EulerResult, solve_passage

__all__ = ["EulerInputError", "EulerResult", "EulerSettings", "FlowConditions", "MeshError", "WallFaces",
           "solve_passage", "write_flow_vtu"]
