"""A gmsh session as a context manager: initialise, configure, always finalise.

gmsh keeps one global state per process, so sessions cannot nest; each `with` block starts a
clean model, single-threaded with a fixed random seed so equal inputs give equal meshes.
"""

from contextlib import contextmanager

import gmsh

from meshing.errors import MeshingError

_DETERMINISTIC = {
    "General.NumThreads": 1,
    "Mesh.MaxNumThreads1D": 1,
    "Mesh.MaxNumThreads2D": 1,
    "Mesh.RandomSeed": 1,
}


@contextmanager
def gmsh_session(name="passage", verbose=False):
    """Yield the `gmsh` module with a fresh model `name`; finalise gmsh on exit.

    verbose: print gmsh's log to the terminal (General.Terminal = 1).
    Raises MeshingError if a session is already open in this process.
    """
    if gmsh.isInitialized():
        raise MeshingError("a gmsh session is already open; sessions cannot be nested")
    gmsh.initialize(readConfigFiles=False, interruptible=False)
    try:
        gmsh.option.setNumber("General.Terminal", 1 if verbose else 0)
        gmsh.option.setNumber("General.Verbosity", 5 if verbose else 2)
        for option, value in _DETERMINISTIC.items():
            gmsh.option.setNumber(option, value)
        gmsh.model.add(name)
        yield gmsh
    finally:
        gmsh.finalize()
