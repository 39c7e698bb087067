"""The pick tool: click on the source surface, then on the target, and the two nearest vertices become a pair.

A modal operator of the 3D viewport. Left click ray-casts onto the objects as they are shown (evaluated depsgraph)
and snaps to the nearest vertex of the face hit; right click takes back the half-picked source or the last pair
picked in this session; Esc or Enter ends. Navigation and everything outside the viewport's main region pass
through, so the view can be turned and the sidebar used while picking.
"""

import traceback

import bpy
from bpy_extras import view3d_utils
from mathutils.bvhtree import BVHTree

from .pairs_ops import Refusal, add_pair, check_free, pair_using, source_and_target, tag_redraw

# The half-made pair, for the markers to draw: {"object": source object name, "vertex": index}, or empty.
PENDING = {}

# Events that keep their usual meaning while picking (view navigation).
_NAVIGATION = {"MIDDLEMOUSE", "WHEELUPMOUSE", "WHEELDOWNMOUSE", "WHEELINMOUSE", "WHEELOUTMOUSE", "MOUSEMOVE",
               "INBETWEEN_MOUSEMOVE", "TRACKPADPAN", "TRACKPADZOOM", "MOUSEROTATE", "MOUSESMARTZOOM", "NDOF_MOTION",
               "TIMER", "TIMER_REPORT", "NUMPAD_0", "NUMPAD_1", "NUMPAD_2", "NUMPAD_3", "NUMPAD_4", "NUMPAD_5",
               "NUMPAD_6", "NUMPAD_7", "NUMPAD_8", "NUMPAD_9", "NUMPAD_PERIOD", "NUMPAD_PLUS", "NUMPAD_MINUS", "HOME"}


# --- Ray casting ---------------------------------------------------------------------------------------------------

def ray_from_region(region, rv3d, x, y):
    """World-space origin and direction of the view ray through region pixel (x, y)."""
    origin = view3d_utils.region_2d_to_origin_3d(region, rv3d, (x, y))
    direction = view3d_utils.region_2d_to_vector_3d(region, rv3d, (x, y))
    return origin, direction


def _keeps_indices(mesh_eval, mesh):
    # Deforming modifiers and shape keys keep vertex and face order; a subdivision surface does not.
    return len(mesh_eval.vertices) == len(mesh.vertices) and len(mesh_eval.polygons) == len(mesh.polygons)


def _base_mesh_tree(mesh):
    return BVHTree.FromPolygons([v.co for v in mesh.vertices], [tuple(p.vertices) for p in mesh.polygons])


def _nearest_corner(mesh, polygon_index, location):
    polygon = mesh.polygons[polygon_index]
    return min(polygon.vertices, key=lambda v: (mesh.vertices[v].co - location).length)


def hit_vertex(obj, depsgraph, origin, direction, base_trees=None):
    """(vertex index of obj's base mesh, world distance from origin) where the ray first hits obj, or None.

    The ray hits the object as shown (modifiers, shape keys) when its evaluated mesh keeps the base mesh's vertex
    order; otherwise the base mesh itself, since the pairs index base vertices. base_trees caches the latter's BVH
    trees by object name across clicks."""
    to_local = obj.matrix_world.inverted_safe()
    local_origin, local_direction = to_local @ origin, (to_local.to_3x3() @ direction).normalized()
    mesh_eval = obj.evaluated_get(depsgraph).data
    if _keeps_indices(mesh_eval, obj.data):
        hit, location, _normal, face = obj.ray_cast(local_origin, local_direction, depsgraph=depsgraph)
        mesh = mesh_eval
    else:
        trees = base_trees if base_trees is not None else {}
        tree = trees.get(obj.name) or trees.setdefault(obj.name, _base_mesh_tree(obj.data))
        location, _normal, face, _distance = tree.ray_cast(local_origin, local_direction)
        hit, mesh = location is not None, obj.data
    if not hit or face is None or face < 0:
        return None
    vertex = _nearest_corner(mesh, face, location)
    return vertex, (obj.matrix_world @ location - origin).length


def nearest_hit(objects, depsgraph, origin, direction, base_trees=None):
    """(object, vertex) of the nearest hit among the visible objects, or (None, None) when the ray misses all."""
    best = (None, None, float("inf"))
    for obj in objects:
        if not obj.visible_get():
            continue
        found = hit_vertex(obj, depsgraph, origin, direction, base_trees)
        if found is not None and found[1] < best[2]:
            best = (obj, found[0], found[1])
    return best[0], best[1]


# --- What a click means --------------------------------------------------------------------------------------------

class PickSession:
    """The pick tool's state: a half-picked source vertex and the pairs picked so far, without any event handling
    so that it can be tested headless."""

    def __init__(self, source, target):
        self.source, self.target = source, target
        self.pending = None
        self.picked = []  # (source vertex, target vertex) of the pairs this session added, in order

    def prompt(self):
        if self.pending is None:
            return f"Pick: click a point on the source '{self.source.name}'"
        return f"Pick: source vertex {self.pending}; now click the matching point on the target '{self.target.name}'"

    def miss(self):
        expected = self.source if self.pending is None else self.target
        return f"Missed: click on the surface of '{expected.name}'. " + self.prompt()

    def click(self, obj, vertex):
        """Takes a snapped click; returns the message for the header."""
        try:
            if obj == self.source:
                check_free(self.source, self.target, vertex, -1)
                self.pending = vertex
                PENDING.update({"object": self.source.name, "vertex": vertex})
                return self.prompt()
            if self.pending is None:
                return f"That is the target; click the source '{self.source.name}' first"
            check_free(self.source, self.target, self.pending, vertex)
        except Refusal as refusal:
            return f"{refusal}: pick another point. " + self.prompt()
        k = add_pair(self.source, self.pending, vertex)
        self.picked.append((self.pending, vertex))
        self.pending = None
        PENDING.clear()
        return f"Pair {k + 1} added. " + self.prompt()

    def undo(self):
        """Right click: drop the half-picked source, else remove the last pair this session added."""
        if self.pending is not None:
            self.pending = None
            PENDING.clear()
            return "Source pick dropped. " + self.prompt()
        while self.picked:
            source_vertex, target_vertex = self.picked.pop()
            k = pair_using(self.source, "source", source_vertex)
            if k is not None and self.source.meshmorph.pairs[k].target_vertex == target_vertex:
                pairs = self.source.meshmorph.pairs
                pairs.remove(k)
                self.source.meshmorph.active_pair = max(min(k, len(pairs) - 1), 0)
                return f"Pair {k + 1} removed. " + self.prompt()
        return "No pair picked in this session to remove. " + self.prompt()


# --- The modal operator --------------------------------------------------------------------------------------------

def _inside(region, x, y):
    return region.x <= x < region.x + region.width and region.y <= y < region.y + region.height


def view_region_under_mouse(area, event):
    """The area's main region under the mouse, or None over the header, toolbar or sidebar (which overlap the
    main region) and outside the area."""
    x, y = event.mouse_x, event.mouse_y
    for region in area.regions:
        if region.type != "WINDOW" and region.width > 1 and region.height > 1 and _inside(region, x, y):
            return None
    for region in area.regions:
        if region.type == "WINDOW" and _inside(region, x, y):
            return region
    return None


class MESHMORPH_OT_pick_pairs(bpy.types.Operator):
    """Pick feature pairs by clicking on the source surface, then on the target (right click: undo, Esc: done)"""

    bl_idname = "meshmorph.pick_pairs"
    bl_label = "Pick Pairs"
    bl_options = {"REGISTER", "UNDO", "BLOCKING"}

    def invoke(self, context, event):
        try:
            self.start(context)
        except Refusal as refusal:
            self.report({"ERROR"}, str(refusal))
            return {"CANCELLED"}
        context.window_manager.modal_handler_add(self)
        return {"RUNNING_MODAL"}

    def execute(self, context):
        self.report({"ERROR"}, "The pick tool is interactive: start it from the Morph tab of a 3D Viewport")
        return {"CANCELLED"}

    def start(self, context):
        if context.area is None or context.area.type != "VIEW_3D":
            raise Refusal("Start the pick tool from a 3D Viewport")
        source, target = source_and_target(context)
        for obj in (source, target):
            if obj.mode != "OBJECT":
                raise Refusal(f"'{obj.name}' is in {obj.mode.replace('_', ' ').title()} Mode: go back to Object Mode "
                              "to pick, or use Add Pair from Selection in Edit Mode")
            if not obj.visible_get():
                raise Refusal(f"'{obj.name}' is hidden: show it to pick on it")
        self.session = PickSession(source, target)
        self.base_trees = {}
        self.show(context, self.session.prompt())
        context.workspace.status_text_set("Left click: pick on the surface    Right click: take back    "
                                          "Esc / Enter: done    Middle mouse, wheel: navigate")

    def show(self, context, text):
        context.area.header_text_set(text)
        tag_redraw(context)

    def finish(self, context):
        PENDING.clear()
        context.area.header_text_set(None)
        context.workspace.status_text_set(None)
        tag_redraw(context)

    def modal(self, context, event):
        try:
            return self.handle(context, event)
        except Exception as error:  # noqa: BLE001 (a failing tool must still give the viewport back)
            traceback.print_exc()
            self.finish(context)
            self.report({"ERROR"}, f"Pick tool stopped: {type(error).__name__}: {error}")
            return {"CANCELLED"}

    def handle(self, context, event):
        if event.type in {"ESC", "RET", "NUMPAD_ENTER"} and event.value == "PRESS":
            self.finish(context)
            return {"FINISHED"} if self.session.picked else {"CANCELLED"}
        if event.type in _NAVIGATION:
            return {"PASS_THROUGH"}
        region = view_region_under_mouse(context.area, event)
        if region is None:
            return {"PASS_THROUGH"}  # the sidebar, header and other editors stay usable
        if event.value != "PRESS":
            return {"RUNNING_MODAL"}
        if event.type == "LEFTMOUSE":
            self.show(context, self.pick(context, region, event))
        elif event.type == "RIGHTMOUSE":
            self.show(context, self.session.undo())
        return {"RUNNING_MODAL"}

    def pick(self, context, region, event):
        x, y = event.mouse_x - region.x, event.mouse_y - region.y
        origin, direction = ray_from_region(region, region.data, x, y)
        objects = (self.session.source, self.session.target)
        obj, vertex = nearest_hit(objects, context.evaluated_depsgraph_get(), origin, direction, self.base_trees)
        if obj is None:
            return self.session.miss()
        return self.session.click(obj, vertex)


CLASSES = (MESHMORPH_OT_pick_pairs,)


_register_classes, _unregister_classes = bpy.utils.register_classes_factory(CLASSES)
register = _register_classes


def unregister():
    PENDING.clear()
    _unregister_classes()
