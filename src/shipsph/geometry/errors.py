"""The error users see for bad geometry (a file, a mesh, a hull placement)."""


class GeometryError(ValueError):
    """Bad geometry input; the message names the file or mesh and what is wrong."""
