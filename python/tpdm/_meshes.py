"""Meshes as the module takes them: a path, a (V, F) pair, or an object with
.vertices and .faces (trimesh), .vertices and .triangles (Open3D), .points and
a flat .faces (PyVista) or .points and .cells_dict (meshio), found by duck
typing (none of these packages is a dependency)."""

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
    elif hasattr(mesh, "points") and hasattr(mesh, "cells_dict"):  # meshio.Mesh
        vertices, faces = mesh.points, _meshio_triangles(mesh.cells_dict)
    elif hasattr(mesh, "points") and hasattr(mesh, "faces"):  # pyvista.PolyData
        vertices, faces = mesh.points, _pyvista_triangles(np.asarray(mesh.faces))
    elif hasattr(mesh, "geometry") and hasattr(mesh, "dump"):  # trimesh.Scene: several meshes, or one in a scene
        raise TypeError("a trimesh.Scene is not a mesh: trimesh.load(path, force='mesh') or scene.dump(concatenate=True) "
                        "gives one")
    else:
        raise TypeError(
            "a mesh is a path, a (vertices, faces) pair, or an object with .vertices and .faces (trimesh), "
            ".vertices and .triangles (Open3D), .points and .faces (PyVista) or .points and .cells_dict "
            "(meshio); got %s" % type(mesh).__name__)
    # np.asarray: no copy for arrays (trimesh's are); Open3D's vectors become arrays here.
    v = vertices if isinstance(vertices, np.ndarray) else np.asarray(vertices)
    f = faces if isinstance(faces, np.ndarray) else np.asarray(faces)
    if not isinstance(v, np.ndarray) or not isinstance(f, np.ndarray):
        raise InputError("vertices and faces must be arrays")
    return _tpdm.Mesh.from_arrays(np.asarray(v), np.asarray(f), name)


def _pyvista_triangles(faces):
    """PyVista's faces, [3, a, b, c, 3, ...] in one array, as (m, 3)."""
    if faces.ndim == 2:  # already (m, 3), as PolyData.regular_faces
        return faces
    if faces.size == 0:
        return faces.reshape(0, 3)
    if faces.size % 4 == 0 and np.all(faces[::4] == 3):  # read in order, each face is then a triangle
        return faces.reshape(-1, 4)[:, 1:]
    raise InputError("faces: the PyVista mesh has faces that are not triangles (mesh.triangulate() makes them so)")


def _meshio_triangles(cells):
    """meshio's triangle cells; other surface cells are an error, lines and points are not used."""
    polygons = sorted(k for k in cells if k.startswith(("quad", "polygon")))
    if polygons:
        raise InputError("faces: the meshio mesh has %s cells; only triangles are taken (triangulate it first)"
                         % ", ".join(polygons))
    if "triangle" not in cells:
        raise InputError("faces: the meshio mesh has no triangle cells")
    return cells["triangle"]
