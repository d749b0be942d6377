"""The one error type of the meshing package."""


class MeshingError(ValueError):
    """Bad passage geometry or meshing input; the message names the field, the value and the fix."""
