"""Meshes as the module takes them: a path, a (V, F) pair, or an object with
.vertices and .faces (trimesh) or .vertices and .triangles (Open3D), found by
duck typing (neither package is a dependency)."""

import os

import numpy as np

from . import _tpdm
from ._errors import InputError


def as_mesh(mesh, name="<arrays>", format=None, stream_limit=4 << 30):
    """The library's mesh for any of the accepted forms (arrays are copied once)."""
    if isinstance(mesh, _tpdm.Mesh):
        return mesh
    if isinstance(mesh, (str, os.PathLike)):
        return _tpdm.Mesh.read(os.fspath(mesh), format, stream_limit)
    if isinstance(mesh, tuple) and len(mesh) == 2:
        vertices, faces = mesh
    elif hasattr(mesh, "vertices") and hasattr(mesh, "faces"):  # trimesh.Trimesh
        vertices, faces = mesh.vertices, mesh.faces
    elif hasattr(mesh, "vertices") and hasattr(mesh, "triangles"):  # open3d.geometry.TriangleMesh
        vertices, faces = mesh.vertices, mesh.triangles
    else:
        raise TypeError(
            "a mesh is a path, a (vertices, faces) pair, or an object with .vertices and .faces (trimesh) "
            "or .vertices and .triangles (Open3D); got %s" % type(mesh).__name__)
    # np.asarray: no copy for arrays (trimesh's are); Open3D's vectors become arrays here.
    v = vertices if isinstance(vertices, np.ndarray) else np.asarray(vertices)
    f = faces if isinstance(faces, np.ndarray) else np.asarray(faces)
    if not isinstance(v, np.ndarray) or not isinstance(f, np.ndarray):
        raise InputError("vertices and faces must be arrays")
    return _tpdm.Mesh.from_arrays(np.asarray(v), np.asarray(f), name)
