"""bladegen: turbine blade cascades by the quartic-spline direct-design method (Korakianitis &
Pantazopoulos 1993), with periodic passage meshes and cascade flow solvers."""

__version__ = "0.1.0"
