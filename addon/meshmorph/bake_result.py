"""The baked morph as Blender data: a new object holding the metamesh, shape keys Basis (t = 0), the
in-betweens and Target (t = 1), and a 0-1 "morph" control.

The control is a custom property "morph" on the result object, keyframed 0 -> 1 over the scene's
frame range with keyframe_insert (so the keys follow the user's interpolation preference and work
with Blender 4.4+ slotted actions). The shape keys follow it through simple-expression drivers and
are also keyed as an action for exporters; shape_keys.py says how and why.

Only objects this module made (Object.meshmorph.role == "RESULT") are ever removed or replaced.
"""

import bpy
import numpy as np

from . import shape_keys

CONTROL = shape_keys.CONTROL
CONTROL_PATH = f'["{CONTROL}"]'


def result_name(source_name, target_name):
    return f"{source_name} to {target_name} morph"


BAKED_AS = "meshmorph_baked_as"  # the result's name when baked: copies (Shift D) and renamed ones differ


def find_results(source, target):
    """The results baked earlier from this source and target. A copy of a result (its properties copied
    with it) or a result the user renamed is the user's own now, and is never replaced."""
    return [obj for obj in bpy.data.objects
            if obj.meshmorph.role == "RESULT" and obj.meshmorph.made_from_source == source
            and obj.meshmorph.made_from_target == target and obj.get(BAKED_AS) == obj.name]


def remove_objects(objects):
    """Removes objects the add-on made, with their mesh, shape-key action and action when nothing
    else uses them."""
    for obj in objects:
        assert obj.meshmorph.role in {"RESULT", "PREVIEW"}, obj.name  # never the user's own objects
        mesh = obj.data
        action = obj.animation_data.action if obj.animation_data else None
        bpy.data.objects.remove(obj)
        if mesh is not None and mesh.users == 0:
            key = mesh.shape_keys
            key_action = key.animation_data.action if key and key.animation_data else None
            bpy.data.meshes.remove(mesh)
            if key_action is not None and key_action.users == 0:
                bpy.data.actions.remove(key_action)
        if action is not None and action.users == 0:
            bpy.data.actions.remove(action)


def new_mesh(name, vertices, faces):
    """A triangle mesh from (N, 3) positions and (M, 3) faces, smooth shaded, without materials."""
    vertices = np.ascontiguousarray(vertices, dtype=np.float32)
    faces = np.ascontiguousarray(faces, dtype=np.int32)
    mesh = bpy.data.meshes.new(name)
    mesh.vertices.add(len(vertices))
    mesh.vertices.foreach_set("co", vertices.ravel())
    mesh.loops.add(faces.size)
    mesh.loops.foreach_set("vertex_index", faces.ravel())
    mesh.polygons.add(len(faces))
    mesh.polygons.foreach_set("loop_start", np.arange(0, faces.size, 3, dtype=np.int32))
    mesh.polygons.foreach_set("loop_total", np.full(len(faces), 3, dtype=np.int32))
    mesh.update(calc_edges=True)
    if hasattr(mesh, "shade_smooth"):  # Blender 4.1+
        mesh.shade_smooth()
    else:
        mesh.polygons.foreach_set("use_smooth", np.ones(len(faces), dtype=bool))
    return mesh


def collection_for(context, obj):
    """The first collection of obj that the scene shows and that can be edited, else the scene's."""
    scene_collections = set(context.scene.collection.children_recursive)
    for collection in obj.users_collection:
        if collection in scene_collections and collection.library is None:
            return collection
    return context.scene.collection


def _add_control(obj, frame_start, frame_end):
    obj[CONTROL] = 0.0
    obj.id_properties_ui(CONTROL).update(
        min=0.0, max=1.0, soft_min=0.0, soft_max=1.0, default=0.0,
        description="Morph from the source (0) to the target (1); drives the shape keys")
    for frame, value in ((frame_start, 0.0), (frame_end, 1.0)):
        obj[CONTROL] = value
        obj.keyframe_insert(data_path=CONTROL_PATH, frame=frame, group="meshmorph")
    obj[CONTROL] = 0.0
    obj.property_overridable_library_set(CONTROL_PATH, True)  # animatable where the result is linked


def build_result(context, source, target, faces, at_start, at_end, matrix, frame_start, frame_end, in_betweens=()):
    """Makes the result object and replaces earlier results of the same source and target.

    at_start / at_end are the metamesh positions at t = 0 and t = 1 in the result's own coordinates
    and matrix its matrix_world (identity for world space, the source's for object space);
    in_betweens the shapes at t = i / (K + 1), i = 1..K, in order."""
    name = result_name(source.name, target.name)
    mesh = new_mesh(name, at_start, faces)
    remove_objects(find_results(source, target))

    obj = bpy.data.objects.new(name, mesh)
    obj.matrix_world = matrix
    collection_for(context, source).objects.link(obj)
    obj.meshmorph.role = "RESULT"
    obj.meshmorph.made_from_source = source
    obj.meshmorph.made_from_target = target
    obj[BAKED_AS] = obj.name

    blocks = shape_keys.add_keys(obj, list(in_betweens) + [at_end])
    mesh.shape_keys.name = name
    mesh.update()
    _add_control(obj, frame_start, frame_end)
    shape_keys.key_action(obj, blocks, frame_start, frame_end)
    shape_keys.drive(obj, blocks)
    return obj
