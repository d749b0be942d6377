"""Writers chosen by file extension: each format module registers one `write(mesh, path)`."""

from pathlib import Path

from meshing.errors import MeshingError

_WRITERS = {}  # extension (".msh") -> write function


def register_writer(extensions, write):
    """Make `write(mesh, path)` the writer of every extension in `extensions` (".vtu", ...)."""
    for extension in extensions:
        _WRITERS[extension.lower()] = write


def extensions():
    """Registered extensions, sorted."""
    return sorted(_WRITERS)


def write_mesh(mesh, path):
    """Write the PassageMesh `mesh` to `path` in the format its extension names; return the Path."""
    path = Path(path)
    try:
        write = _WRITERS[path.suffix.lower()]
    except KeyError:
        raise MeshingError(f"path = {str(path)!r}: unknown mesh format {path.suffix!r}; "
                           f"use one of {', '.join(extensions())}") from None
    write(mesh, path)
    return path
