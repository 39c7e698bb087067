"""Blender meshes to numpy arrays: the one place where bpy data becomes library input."""

import numpy as np


def loop_triangles(mesh):
    """(vertices (M, 3), loops (M, 3), polygon (M,)) int32 of Blender's loop triangulation of mesh, in
    an order that depends only on the triangles: each triangle's vertices turned to start at its
    smallest (its orientation kept), then sorted. Blender's mesh operators (the UV sphere primitive,
    edit-mode round trips) can give the same polygons in another order from one run to the next, and
    the morph, which depends on the order of its input's faces, would differ with it."""
    mesh.calc_loop_triangles()
    count = len(mesh.loop_triangles)
    vertices = np.empty(count * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("vertices", vertices)
    loops = np.empty(count * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("loops", loops)
    polygon = np.empty(count, dtype=np.int32)
    mesh.loop_triangles.foreach_get("polygon_index", polygon)
    vertices, loops = vertices.reshape(-1, 3), loops.reshape(-1, 3)
    turn = (np.argmin(vertices, axis=1)[:, None] + np.arange(3)) % 3
    vertices = np.take_along_axis(vertices, turn, axis=1)
    loops = np.take_along_axis(loops, turn, axis=1)
    order = np.lexsort((vertices[:, 2], vertices[:, 1], vertices[:, 0]))
    return vertices[order], loops[order], polygon[order]


def mesh_arrays(obj):
    """(vertices (N, 3) float64 in object space, triangles (M, 3) int32, notes) of a mesh object's
    base mesh. Vertex indices are Blender's, so pairs picked in the viewport stay valid; n-gons are
    split by Blender's own loop triangulation (in loop_triangles' order). The object is not changed."""
    mesh = obj.data
    vertices = np.empty(len(mesh.vertices) * 3, dtype=np.float64)
    mesh.vertices.foreach_get("co", vertices)
    triangles, _, _ = loop_triangles(mesh)
    sides = np.empty(len(mesh.polygons), dtype=np.int32)
    mesh.polygons.foreach_get("loop_total", sides)
    notes = []
    polygons = int(np.count_nonzero(sides > 3))
    if polygons:
        notes.append(f"{polygons} polygon{'s' if polygons != 1 else ''} with more than three corners "
                     "were split into triangles")
    return vertices.reshape(-1, 3), triangles, notes
