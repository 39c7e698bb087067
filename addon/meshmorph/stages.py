"""Stage previews (thesis §VI.4, Figure VI.21): for each input its simplified mesh, its sphere or disk
map, and then, by the bake's method, the map after the feature pairs are aligned (thesis) or the common
triangulation in that input's domain (common), side by side with the pairs marked.

The stages are the morph's own (api.morph(..., stages=True)). Everything made here has role "PREVIEW"
and lives in one collection per source and target, replaced on each run.
"""

import bpy
import numpy as np
from mathutils import Vector

from . import bake, bake_result

SPACING = 3.0  # between previews, each fitted into a box of size 2
MARKER_RADIUS = 0.05
COLORS = {"source": (0.80, 0.55, 0.35, 1.0), "target": (0.40, 0.65, 0.45, 1.0)}
MARKER_COLOR = (0.9, 0.1, 0.1, 1.0)


def collection_name(source_name, target_name):
    return f"meshmorph stages: {source_name} to {target_name}"


def prepare(context):
    """The scene's source and target, validated and copied (a bake.BakeJob; the frame range plays no part)."""
    return bake.prepare(context, check_frames=False)


def cancelled_message(job):
    return f"{job.source_name}: stage previews cancelled; nothing was created"


def compute_stages(job, progress=None):
    """{'source_simplified', 'source_map', 'target_...', and 'source_aligned', 'target_aligned' (thesis) or
    'common_source_domain', 'common_target_domain' (common)}; each {'vertices', 'faces'} (simplified also
    'original_index'); *_simplified absent for disk inputs. map and aligned use the input's vertex
    indexing. They are the stages of the morph by the bake's method (job.method). Touches no Blender
    data, so it may run on the worker; progress(fraction, stage) returning False cancels."""
    api = bake._load_api()
    try:
        stages = api.morph(job.source_vertices, job.source_faces, job.target_vertices, job.target_faces, job.pairs,
                           stages=True, progress=progress, repair=job.repair, method=job.method,
                           tolerance_percent=job.tolerance_percent)["stages"]
    except api.CancelledError as error:
        raise bake.BakeCancelled(cancelled_message(job)) from error
    except (api.Error, ValueError) as error:
        raise bake.BakeError(bake.explained(error, job)) from error
    bake.warn_inside_out(job)
    return stages


def _fitting(vertices):
    """The map that centres vertices and scales them into a box of size 2, for showing shapes of any
    size side by side."""
    low, high = vertices.min(0), vertices.max(0)
    size = float(np.max(high - low)) or 1.0
    return lambda points: (points - 0.5 * (low + high)) * (2.0 / size)


def _octahedra(points, radius):
    corners = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=np.float64)
    faces = np.array([[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]])
    vertices = (points[:, None, :] + radius * corners[None]).reshape(-1, 3)
    return vertices, (faces[None] + 6 * np.arange(len(points))[:, None, None]).reshape(-1, 3)


def _preview(collection, name, vertices, faces, location, color, source, target):
    obj = bpy.data.objects.new(name, bake_result.new_mesh(name, vertices, faces))
    obj.location = location
    obj.color = color
    obj.meshmorph.role = "PREVIEW"
    obj.meshmorph.made_from_source = source
    obj.meshmorph.made_from_target = target
    collection.objects.link(obj)
    return obj


def make_previews(context):
    """Builds (or rebuilds) the stage collection of the scene's source and target on this thread:
    (collection, messages)."""
    job = prepare(context)
    collection = build_previews(context, job, compute_stages(job, bake._print_progress if bpy.app.background
                                                              else None))
    return collection, job.messages


def build_previews(context, job, stages):
    """The stage collection from compute_stages()'s arrays, replacing the one of an earlier run; its
    message goes to job.messages."""
    source, target = bpy.data.objects.get(job.source_name), bpy.data.objects.get(job.target_name)
    if source is None or target is None:
        raise bake.BakeError(f"{job.source_name if source is None else job.target_name}: the object was removed "
                             "while the stages were computed")

    name = collection_name(source.name, target.name)
    old = bpy.data.collections.get(name)
    if old is not None:
        bake_result.remove_objects([obj for obj in old.all_objects if obj.meshmorph.role == "PREVIEW"])
        if not old.all_objects:  # never drop objects of the user's that were moved in
            bpy.data.collections.remove(old)
        else:
            old.name = name + " (old)"
    collection = bpy.data.collections.new(name)
    context.scene.collection.children.link(collection)

    # Beside the inputs, one row per input: simplified, map, then the aligned map (thesis) or the common
    # triangulation in that input's domain (common; its landmarks sit where the pairs are on the map).
    right = max(max((obj.matrix_world @ Vector(corner)).x for corner in obj.bound_box)
                for obj in (source, target))
    inputs = {"source": job.source_vertices, "target": job.target_vertices}
    for row, (side, obj, column) in enumerate((("source", source, 0), ("target", target, 1))):
        features = np.array([pair[column] for pair in job.pairs])
        for k, stage in enumerate(("simplified", "map", "aligned", "triangulation")):
            data = stages.get(f"common_{side}_domain" if stage == "triangulation" else f"{side}_{stage}")
            if data is None:
                continue
            vertices = np.asarray(data["vertices"], dtype=np.float64)
            # The input vertex of each stage vertex: on the simplified mesh, and on the maps of a repaired input.
            where = {int(i): n for n, i in enumerate(data["original_index"])} if "original_index" in data else None
            if stage == "triangulation":
                # T has no input vertices; its landmark vertices are at the pairs' points of the map.
                on_map = stages[f"{side}_map"]
                map_where = ({int(i): n for n, i in enumerate(on_map["original_index"])}
                             if "original_index" in on_map else None)
                map_vertices = np.asarray(on_map["vertices"], dtype=np.float64)
                marked = map_vertices[features if map_where is None else [map_where[i] for i in features if i in map_where]]
            elif stage == "simplified":
                # Its vertices sit at input positions, so the pairs are marked where they are on the input
                # (the library's simplification need not keep the pair vertices).
                fit = _fitting(vertices)
                vertices, marked = fit(vertices), fit(inputs[side][features])
            else:
                marked = vertices[features if where is None else [where[i] for i in features if i in where]]
            location = (right + SPACING * (k + 1), 0.0, -SPACING * row)
            title = f"{obj.name} {stage}"
            preview = _preview(collection, title, vertices, data["faces"], location, COLORS[side], source, target)
            markers = _preview(collection, f"{title} pairs", *_octahedra(marked, MARKER_RADIUS), location,
                               MARKER_COLOR, source, target)
            markers.parent = preview
            markers.location = (0.0, 0.0, 0.0)
            if stage == "triangulation":
                continue  # no vertex of T is an input vertex: the markers show the pairs
            group = preview.vertex_groups.new(name="meshmorph pairs")
            if where is not None:
                group.add([where[i] for i in features if i in where], 1.0, "REPLACE")
            else:
                group.add(features.tolist(), 1.0, "REPLACE")
    job.messages.append(("INFO", f"{name}: {len(collection.objects) // 2} previews"))
    return collection
