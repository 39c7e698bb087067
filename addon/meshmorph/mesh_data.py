"""Blender meshes to numpy arrays: the one place where bpy data becomes library input."""

import numpy as np


def mesh_arrays(obj):
    """(vertices (N, 3) float64 in object space, triangles (M, 3) int32, notes) of a mesh object's
    base mesh. Vertex indices are Blender's, so pairs picked in the viewport stay valid; n-gons are
    split by Blender's own loop triangulation. The object is not changed."""
    mesh = obj.data
    vertices = np.empty(len(mesh.vertices) * 3, dtype=np.float64)
    mesh.vertices.foreach_get("co", vertices)
    mesh.calc_loop_triangles()
    triangles = np.empty(len(mesh.loop_triangles) * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("vertices", triangles)
    sides = np.empty(len(mesh.polygons), dtype=np.int32)
    mesh.polygons.foreach_get("loop_total", sides)
    notes = []
    polygons = int(np.count_nonzero(sides > 3))
    if polygons:
        notes.append(f"{polygons} polygon{'s' if polygons != 1 else ''} with more than three corners "
                     "were split into triangles")
    return vertices.reshape(-1, 3), triangles.reshape(-1, 3), notes
