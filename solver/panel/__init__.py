"""Linear-vorticity panel method for linear cascades and isolated airfoils.

    from solver.panel import solve_cascade
    result = solve_cascade(suction_xy, pressure_xy, inlet_angle=0.0, pitch=0.8, exit_mach=0.7)

Modules: geometry (input checks, contour), kernel (panel influence coefficients, periodic
kernel), solve (linear system, PanelResult), compressible (Karman-Tsien estimate), exact
(conformal-mapping exact solutions used by the tests).
"""

from .geometry import PanelInputError
from .solve import PanelResult, SurfaceSolution, solve_cascade

__all__ = ["PanelInputError", "PanelResult", "SurfaceSolution", "solve_cascade"]
