"""Operators that edit the feature pairs stored on the source object: add from the Edit Mode selection, remove,
reorder, clear, mirror (across X, Y or Z, or each object's most symmetric axis), import and export the pairs JSON.

Every failure ends as an ERROR report naming the object and the problem, never as an exception out of an
operator. The meshes themselves are never changed: only Object.meshmorph.pairs and active_pair are.
"""

import functools
import os
import traceback

import bpy
import numpy as np
from bpy.props import EnumProperty, StringProperty
from bpy_extras.io_utils import ExportHelper, ImportHelper

from . import pairs_json
from .pairs_json import PairsError


class Refusal(Exception):
    """A request the operator cannot carry out; its message is the report the user reads."""


def reports_errors(execute):
    """Turns refusals and bad pairs into ERROR reports; a bug still ends as a report, with the traceback on the
    console, since an exception out of an operator leaves the user with a half-finished action."""

    @functools.wraps(execute)
    def wrapper(self, context):
        try:
            return execute(self, context)
        except (Refusal, PairsError) as error:
            self.report({"ERROR"}, str(error))
        except Exception as error:  # noqa: BLE001 (see the docstring)
            traceback.print_exc()
            self.report({"ERROR"}, f"meshmorph: unexpected {type(error).__name__}: {error} (details on the console)")
        return {"CANCELLED"}

    return wrapper


# --- Reading the scene ---------------------------------------------------------------------------------------------

def source_object(context):
    source = context.scene.meshmorph.source
    if source is None:
        raise Refusal("No source object: choose one in the Morph tab of the sidebar")
    return source


def source_and_target(context):
    source = source_object(context)
    target = source.meshmorph.target
    if target is None:
        raise Refusal(f"'{source.name}' has no target: choose the target object in the Morph tab")
    if target == source:
        raise Refusal(f"'{source.name}' is its own target: choose another object as the target")
    return source, target


def base_mesh(obj):
    """The object's mesh as the pairs index it; in Edit Mode obj.data lags behind the edit mesh until it is
    written back, so selection and vertex counts are read after that."""
    if obj.mode == "EDIT":
        obj.update_from_editmode()
    return obj.data


def vertex_positions(obj):
    """(N, 3) float64 vertex positions of the base mesh in object space."""
    mesh = base_mesh(obj)
    positions = np.empty(len(mesh.vertices) * 3, dtype=np.float64)
    mesh.vertices.foreach_get("co", positions)
    return positions.reshape(-1, 3)


def selected_vertex(obj):
    """The one selected vertex of obj in Edit Mode; a Refusal says what to do otherwise."""
    if obj.mode != "EDIT":
        raise Refusal(f"'{obj.name}' is not in Edit Mode: select the source and the target, press Tab, "
                      "and select one vertex on each")
    mesh = base_mesh(obj)
    selected = np.zeros(len(mesh.vertices), dtype=bool)
    mesh.vertices.foreach_get("select", selected)
    indices = np.flatnonzero(selected)
    if len(indices) != 1:
        raise Refusal(f"'{obj.name}': {len(indices)} vertices are selected; select exactly one")
    return int(indices[0])


def pairs_as_dicts(source):
    return [{"source": p.source_vertex, "target": p.target_vertex, "name": p.name} for p in source.meshmorph.pairs]


def pair_using(source, side, vertex):
    """Index of the pair that already uses vertex on side ("source" or "target"), or None."""
    attribute = "source_vertex" if side == "source" else "target_vertex"
    for k, pair in enumerate(source.meshmorph.pairs):
        if getattr(pair, attribute) == vertex:
            return k
    return None


def check_free(source, target, source_vertex, target_vertex):
    """A vertex marks one feature only (the library refuses a vertex used by two pairs)."""
    for side, obj, vertex in (("source", source, source_vertex), ("target", target, target_vertex)):
        k = pair_using(source, side, vertex)
        if k is not None:
            name = source.meshmorph.pairs[k].name
            label = f"pair {k + 1}" + (f" ({name!r})" if name else "")
            raise Refusal(f"'{obj.name}': vertex {vertex} is already in {label}")


# --- Changing the pairs --------------------------------------------------------------------------------------------

def add_pair(source, source_vertex, target_vertex, name=None):
    """Appends a pair, makes it the active one, and returns its index. name None: "Pair N"."""
    pairs = source.meshmorph.pairs
    pair = pairs.add()
    pair.source_vertex, pair.target_vertex = source_vertex, target_vertex
    pair.name = f"Pair {len(pairs)}" if name is None else name
    source.meshmorph.active_pair = len(pairs) - 1
    return len(pairs) - 1


def remove_pair(source, index):
    pairs = source.meshmorph.pairs
    pairs.remove(index)
    source.meshmorph.active_pair = min(index, max(len(pairs) - 1, 0))


def replace_pairs(source, pairs):
    collection = source.meshmorph.pairs
    collection.clear()
    for pair in pairs:
        add_pair(source, pair["source"], pair["target"], pair["name"])
    source.meshmorph.active_pair = 0


def tag_redraw(context):
    # The markers and the list are drawn from the pairs; views do not know the pairs changed.
    for area in context.screen.areas if context.screen else ():
        if area.type == "VIEW_3D":
            area.tag_redraw()


def active_index(source):
    """The active pair's index; a Refusal if there is no pair."""
    pairs = source.meshmorph.pairs
    if not pairs:
        raise Refusal(f"'{source.name}' has no feature pairs")
    return min(source.meshmorph.active_pair, len(pairs) - 1)


# --- Operators -----------------------------------------------------------------------------------------------------

class MESHMORPH_OT_pair_add_selected(bpy.types.Operator):
    """Pair the vertex selected on the source with the vertex selected on the target (both objects in Edit Mode)"""

    bl_idname = "meshmorph.pair_add_selected"
    bl_label = "Add Pair from Selection"
    bl_options = {"REGISTER", "UNDO"}

    @reports_errors
    def execute(self, context):
        source, target = source_and_target(context)
        source_vertex, target_vertex = selected_vertex(source), selected_vertex(target)
        check_free(source, target, source_vertex, target_vertex)
        k = add_pair(source, source_vertex, target_vertex)
        tag_redraw(context)
        self.report({"INFO"}, f"Pair {k + 1}: '{source.name}' vertex {source_vertex} -> "
                              f"'{target.name}' vertex {target_vertex}")
        return {"FINISHED"}


class MESHMORPH_OT_pair_remove(bpy.types.Operator):
    """Remove the active feature pair"""

    bl_idname = "meshmorph.pair_remove"
    bl_label = "Remove Pair"
    bl_options = {"REGISTER", "UNDO"}

    @reports_errors
    def execute(self, context):
        source = source_object(context)
        remove_pair(source, active_index(source))
        tag_redraw(context)
        return {"FINISHED"}


class MESHMORPH_OT_pair_move(bpy.types.Operator):
    """Move the active feature pair up or down the list"""

    bl_idname = "meshmorph.pair_move"
    bl_label = "Move Pair"
    bl_options = {"REGISTER", "UNDO"}

    direction: EnumProperty(items=(("UP", "Up", "Move the pair up"), ("DOWN", "Down", "Move the pair down")))

    @reports_errors
    def execute(self, context):
        source = source_object(context)
        index = active_index(source)
        other = index - 1 if self.direction == "UP" else index + 1
        if not 0 <= other < len(source.meshmorph.pairs):
            return {"CANCELLED"}  # already at that end: nothing to report
        source.meshmorph.pairs.move(index, other)
        source.meshmorph.active_pair = other
        tag_redraw(context)
        return {"FINISHED"}


class MESHMORPH_OT_pairs_clear(bpy.types.Operator):
    """Remove every feature pair of the source object"""

    bl_idname = "meshmorph.pairs_clear"
    bl_label = "Clear Pairs"
    bl_options = {"REGISTER", "UNDO"}

    def invoke(self, context, event):
        return context.window_manager.invoke_confirm(self, event)

    @reports_errors
    def execute(self, context):
        source = source_object(context)
        count = len(source.meshmorph.pairs)
        replace_pairs(source, [])
        tag_redraw(context)
        self.report({"INFO"}, f"'{source.name}': removed {count} pair{'s' if count != 1 else ''}")
        return {"FINISHED"}


class MESHMORPH_OT_pairs_mirror(bpy.types.Operator):
    """Add the mirror image of every pair across each object's symmetry plane (in its own coordinates), for
    symmetric models"""

    bl_idname = "meshmorph.pairs_mirror"
    bl_label = "Mirror Pairs"
    bl_options = {"REGISTER", "UNDO"}

    axis: EnumProperty(
        name="Axis", default="AUTO",
        items=(("AUTO", "Auto", "Each object across the axis it is most symmetric across (they may differ)"),
               ("X", "X", "Both objects across their own X axis"),
               ("Y", "Y", "Both objects across their own Y axis"),
               ("Z", "Z", "Both objects across their own Z axis")))

    @reports_errors
    def execute(self, context):
        source, target = source_and_target(context)
        pairs = pairs_as_dicts(source)
        if not pairs:
            raise Refusal(f"'{source.name}' has no feature pairs to mirror")
        source_positions, target_positions = vertex_positions(source), vertex_positions(target)
        result = pairs_json.mirror_pairs(pairs, source_positions, target_positions, axis=self.axis,
                                         source_name=source.name, target_name=target.name)
        for k in result.added:
            add_pair(source, result.pairs[k]["source"], result.pairs[k]["target"], result.pairs[k]["name"])
        tag_redraw(context)
        for k, reason in result.skipped:
            print(f"meshmorph: mirror: pair {k + 1} ({pairs[k]['name']}): {reason}")
        added = len(result.added)
        # Which plane each object was mirrored across, since Auto may choose a different one per object.
        planes = ", ".join(f"'{obj.name}' across {pairs_json.describe_plane(result.planes[side])}"
                           for side, obj in (("source", source), ("target", target)))
        self.report({"INFO"}, f"'{source.name}': {added} mirrored pair{'s' if added != 1 else ''} added, "
                              f"{len(result.skipped)} skipped" + self.skip_summary(result.skipped) + f"; {planes}")
        return {"FINISHED"}

    @staticmethod
    def skip_summary(skipped):
        if not skipped:
            return ""
        labels = {"on the symmetry plane": "on the symmetry plane", "its mirror is already paired": "already mirrored"}
        counts = {}
        for _k, reason in skipped:
            key = labels.get(reason, "without a symmetric vertex (see the console)")
            counts[key] = counts.get(key, 0) + 1
        return " (" + ", ".join(f"{n} {why}" for why, n in counts.items()) + ")"


class MESHMORPH_OT_pairs_import(bpy.types.Operator, ImportHelper):
    """Read feature pairs from a pairs JSON file ({"pairs": [{"source": i, "target": j, "name": ...}]})"""

    bl_idname = "meshmorph.pairs_import"
    bl_label = "Import Pairs"
    bl_options = {"REGISTER", "UNDO"}

    filename_ext = ".json"
    filter_glob: StringProperty(default="*.json", options={"HIDDEN"})
    mode: EnumProperty(name="Mode", default="REPLACE",
                       items=(("REPLACE", "Replace", "The file's pairs replace the current ones"),
                              ("APPEND", "Append", "The file's pairs are added after the current ones")))

    @reports_errors
    def execute(self, context):
        source, target = source_and_target(context)
        pairs = pairs_json.read_pairs(self.filepath)
        name = os.path.basename(self.filepath)
        try:
            pairs_json.check_indices(pairs, len(base_mesh(source).vertices), len(base_mesh(target).vertices),
                                     source.name, target.name)
            if self.mode == "APPEND":
                pairs = pairs_as_dicts(source) + pairs
                pairs_json.check_unique(pairs, "with the current pairs")
        except PairsError as error:
            raise PairsError(f"{name}: {error}") from error
        replace_pairs(source, pairs)
        tag_redraw(context)
        self.report({"INFO"}, f"'{source.name}': {len(pairs)} pairs after reading {name}")
        return {"FINISHED"}


class MESHMORPH_OT_pairs_export(bpy.types.Operator, ExportHelper):
    """Write the feature pairs to a pairs JSON file, for the meshmorph command line or another scene"""

    bl_idname = "meshmorph.pairs_export"
    bl_label = "Export Pairs"
    bl_options = {"REGISTER"}

    filename_ext = ".json"
    filter_glob: StringProperty(default="*.json", options={"HIDDEN"})

    def invoke(self, context, event):
        source = context.scene.meshmorph.source
        if source is not None and not self.filepath:
            self.filepath = bpy.path.clean_name(source.name) + "_pairs.json"
        return ExportHelper.invoke(self, context, event)

    @reports_errors
    def execute(self, context):
        source = source_object(context)
        target = source.meshmorph.target
        pairs = pairs_as_dicts(source)
        pairs_json.write_pairs(self.filepath, pairs, source.name, target.name if target else None)
        self.report({"INFO"}, f"'{source.name}': {len(pairs)} pairs written to {os.path.basename(self.filepath)}")
        return {"FINISHED"}


CLASSES = (MESHMORPH_OT_pair_add_selected, MESHMORPH_OT_pair_remove, MESHMORPH_OT_pair_move, MESHMORPH_OT_pairs_clear,
           MESHMORPH_OT_pairs_mirror, MESHMORPH_OT_pairs_import, MESHMORPH_OT_pairs_export)


register, unregister = bpy.utils.register_classes_factory(CLASSES)
