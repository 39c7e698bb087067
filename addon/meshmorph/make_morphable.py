"""Make Morphable: the library's repairs (api.repair_mesh) applied to a copy of the active object, so the
user sees what the bake would morph. The original is never changed; the copy is a new object
"<name> (morphable)" beside it, with the filled faces in a face attribute and each vertex's original
index in a point attribute, and the original's feature pairs carried over through the index map."""

import bpy
import numpy as np

from . import bake_result
from .mesh_data import mesh_arrays

SUFFIX = " (morphable)"
FILLED = "meshmorph_filled"              # face attribute: True on faces that fill a hole
ORIGINAL_INDEX = "meshmorph_original_index"  # point attribute: the original's vertex, -1 for fill vertices

LEVELS = {"SAFE": "safe", "FILL_HOLES": "fill-holes"}
HOLES = {"ALL": "all", "ALL_BUT_LARGEST": "all-but-largest"}


class MorphableError(Exception):
    """One line naming the object."""


def make_morphable(context, obj, level="FILL_HOLES", holes="ALL"):
    """The repaired copy of obj (a new object linked beside it) and the repair's notes."""
    try:
        from . import api
    except ImportError as error:
        raise MorphableError(f"meshmorph's compiled module is missing or does not load ({error})") from error
    if obj is None or obj.type != "MESH":
        raise MorphableError(f"{obj.name if obj else context.scene.name}: choose a mesh object to make morphable")
    vertices, faces, notes = mesh_arrays(obj)
    try:
        repaired = api.repair_mesh(vertices, faces, LEVELS[level], HOLES[holes])
    except (api.Error, ValueError) as error:
        raise MorphableError(f"{obj.name}: {error}") from error
    notes = notes + list(repaired["report"]["notes"])
    mesh = bake_result.new_mesh(obj.name + SUFFIX, repaired["vertices"], repaired["faces"])
    filled = mesh.attributes.new(FILLED, "BOOLEAN", "FACE")
    filled.data.foreach_set("value", np.asarray(repaired["filled"], dtype=bool))
    original = mesh.attributes.new(ORIGINAL_INDEX, "INT", "POINT")
    original.data.foreach_set("value", np.asarray(repaired["input_vertex"], dtype=np.int32))
    copy = bpy.data.objects.new(obj.name + SUFFIX, mesh)
    copy.matrix_world = obj.matrix_world.copy()
    bake_result.collection_for(context, obj).objects.link(copy)
    notes += _carry_pairs(obj, copy, repaired["output_vertex"])
    if not repaired["changed"]:
        notes.append("needed no repair; the copy is the same mesh")
    return copy, notes


def _carry_pairs(obj, copy, output_vertex):
    """The original's pairs on the copy, in the copy's vertex numbers; pairs whose vertex was left out
    are dropped with a note."""
    data = obj.meshmorph
    if not data.pairs:
        return []
    copy.meshmorph.target = data.target
    dropped = []
    for pair in data.pairs:
        vertex = int(output_vertex[pair.source_vertex]) if pair.source_vertex < len(output_vertex) else -1
        if vertex < 0:
            dropped.append(pair.name or str(pair.source_vertex))
            continue
        item = copy.meshmorph.pairs.add()
        item.name, item.source_vertex, item.target_vertex = pair.name, vertex, pair.target_vertex
    notes = [f"{len(copy.meshmorph.pairs)} feature pairs carried over to the copy"]
    if dropped:
        notes.append(f"pairs on left-out vertices not carried over: {', '.join(dropped)}")
    return notes


class MESHMORPH_OT_make_morphable(bpy.types.Operator):
    """Repair a copy of the active mesh as the bake would (weld seams, remove zero-area faces, split
    non-manifold vertices, keep the largest piece, orient outward, optionally fill holes); the original
    stays as it is"""

    bl_idname = "meshmorph.make_morphable"
    bl_label = "Make Morphable"
    bl_options = {"REGISTER", "UNDO"}

    level: bpy.props.EnumProperty(
        name="Repair",
        items=(("SAFE", "Safe", "Only the lossless repairs; holes stay"),
               ("FILL_HOLES", "Fill Holes", "The safe repairs, and holes filled (the filled faces are marked)")),
        default="FILL_HOLES")
    holes: bpy.props.EnumProperty(
        name="Holes",
        items=(("ALL", "All", "Fill every hole: a closed mesh"),
               ("ALL_BUT_LARGEST", "All but the Largest", "Keep the longest rim: a disk-like mesh")),
        default="ALL")

    @classmethod
    def poll(cls, context):
        return context.active_object is not None and context.active_object.type == "MESH"

    def execute(self, context):
        obj = context.active_object
        try:
            copy, notes = make_morphable(context, obj, self.level, self.holes)
        except MorphableError as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        for note in notes:
            self.report({"INFO"}, f"{copy.name}: {note}")
        return {"FINISHED"}


CLASSES = (MESHMORPH_OT_make_morphable,)


register, unregister = bpy.utils.register_classes_factory(CLASSES)
