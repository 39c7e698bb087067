"""The pick tool in a real Blender window (under xvfb-run), driven by real clicks (xinput.py): a click on the cow
then on the triceratops makes a pair of the vertices under the pointer, a click on empty space changes nothing,
right clicks take back the half-picked source and then the pair, Esc ends the tool, the session is one undo step,
and later clicks pick nothing.

Ends Blender itself with the test's exit status (os._exit: an exception in a timer does not reach
--python-exit-code)."""

import math
import os
import sys
import traceback

import bpy
import numpy as np
from bpy_extras.view3d_utils import location_3d_to_region_2d, region_2d_to_origin_3d
from mathutils import Euler

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import support  # noqa: E402  (needs the path above)
from xinput import BUTTON_RIGHT, xtest  # noqa: E402

import meshmorph  # noqa: E402
from meshmorph import pick  # noqa: E402

EXAMPLE_VERTICES = {"cow": (1156, 2334, 2125, 771, 2255, 901, 1294),
                    "triceratops": (409, 2148, 1366, 1239, 1342, 1263, 1181)}
WATCHDOG_SECONDS = 150


def finish(ok, message):
    print(("PASS " if ok else "FAIL ") + message, flush=True)
    os._exit(0 if ok else 1)


def import_off(name, location, scale):
    """A real mesh in Blender's axes (the files are Y up with the symmetry plane z = 0: (x, y, z) -> (z, x, y))."""
    from meshmorph import api

    mesh = api.read_mesh(support.DATA_DIR / f"{name}.off")
    data = bpy.data.meshes.new(name)
    data.from_pydata(mesh.vertices[:, [2, 0, 1]].tolist(), [], mesh.faces.tolist())
    obj = bpy.data.objects.new(name, data)
    bpy.context.scene.collection.objects.link(obj)
    obj.location, obj.scale = location, (scale, scale, scale)
    return obj


def build_scene():
    bpy.context.preferences.view.show_splash = False
    meshmorph.register()
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    cow = import_off("cow", (0.75, 0.0, 0.0), 1.0)
    triceratops = import_off("triceratops", (-0.75, 0.0, 0.1), 0.065)
    bpy.context.scene.meshmorph.source = cow
    cow.meshmorph.target = triceratops


def view3d():
    window = bpy.context.window_manager.windows[0]
    area = next(a for a in window.screen.areas if a.type == "VIEW_3D")
    region = next(r for r in area.regions if r.type == "WINDOW")
    return window, area, region


def frame_objects():
    window, area, region = view3d()
    rv3d = area.spaces.active.region_3d
    rv3d.view_perspective = "PERSP"
    rv3d.view_rotation = Euler((math.radians(70), 0.0, math.radians(205))).to_quaternion()
    with bpy.context.temp_override(window=window, screen=window.screen, area=area, region=region):
        bpy.ops.view3d.view_all(center=False)


def pairs():
    source = bpy.context.scene.meshmorph.source
    return [(p.source_vertex, p.target_vertex) for p in source.meshmorph.pairs]


def visible_pixel(obj, index):
    """Where vertex index of obj shows in the viewport, if no surface hides it there; else None."""
    _window, area, region = view3d()
    rv3d = area.spaces.active.region_3d
    point = obj.matrix_world @ obj.data.vertices[index].co
    pixel = location_3d_to_region_2d(region, rv3d, point)
    if pixel is None or not (20 < pixel.x < region.width - 300 and 20 < pixel.y < region.height - 80):
        return None  # off screen, or under the header, gizmos or sidebar
    eye = region_2d_to_origin_3d(region, rv3d, pixel)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    hit, location, _normal, _face, hit_object, _matrix = bpy.context.scene.ray_cast(depsgraph, eye, point - eye)
    if not hit or hit_object.name != obj.name or (location - point).length > 1e-3 * max(obj.dimensions):
        return None
    return pixel


def projected_pixels(obj):
    """(N, 2) region pixels of all of obj's vertices (perspective view in front of the eye)."""
    _window, area, region = view3d()
    rv3d = area.spaces.active.region_3d
    count = len(obj.data.vertices)
    local = np.empty(count * 3)
    obj.data.vertices.foreach_get("co", local)
    homogeneous = np.hstack([local.reshape(-1, 3), np.ones((count, 1))])
    clip = homogeneous @ (np.array(rv3d.perspective_matrix) @ np.array(obj.matrix_world)).T
    ndc = clip[:, :2] / clip[:, 3:4]
    return (ndc + 1) / 2 * (region.width, region.height)


def choose_vertices(name, count, spacing=30.0):
    """count vertices of object name that the view shows unhidden, spacing pixels apart: the demo's pair vertices
    first, then others."""
    obj = bpy.data.objects[name]
    found = []
    for i in list(EXAMPLE_VERTICES[name]) + list(range(0, len(obj.data.vertices), 5)):
        pixel = visible_pixel(obj, i)
        if pixel is not None and all((pixel - other).length > spacing for _j, other in found):
            found.append((i, pixel))
        if len(found) == count:
            return found
    raise AssertionError(f"only {len(found)} clickable vertices of {name} in view")


def check_under_pointer(name, vertex, pixel, tolerance=3.0):
    """The picked vertex shows at the clicked pixel (a vertex a pixel or two away is as right: on the horn tip many
    vertices share a pixel, and the click lands on a rounded pixel)."""
    obj = bpy.data.objects[name]
    picked = projected_pixels(obj)[vertex]
    gap = float(np.linalg.norm(picked - np.array(pixel)))
    assert gap <= tolerance, f"{name} vertex {vertex} shows {gap:.1f} pixels from the click at {tuple(pixel)}"


class Run:
    """One step per timer tick: each sends input, the next one checks what Blender made of it."""

    def __init__(self):
        self.steps = [self.frame, self.choose, self.start, self.click_source, self.check_pending, self.click_miss,
                      self.check_miss, self.click_target, self.check_pair, self.click_second_source,
                      self.check_second_pending, self.right_click, self.check_dropped, self.right_click,
                      self.check_removed, self.click_source, self.check_pending, self.click_target, self.check_pair,
                      self.escape, self.undo, self.check_undone, self.redo, self.check_redone,
                      self.click_second_source, self.check_ended]

    def tick(self):
        step = self.steps.pop(0)
        try:
            step()
        except Exception:  # noqa: BLE001 (any failure ends the test with its traceback and status 1)
            traceback.print_exc()
            finish(False, f"step {step.__name__} failed")
        if not self.steps:
            finish(True, f"pick tool: pairs {pairs()} from real clicks")
        return 0.4

    def click_at(self, pixel, button=1):
        window, _area, region = view3d()
        xtest().move(window, region.x + pixel.x, region.y + pixel.y)
        xtest().click(button)

    def frame(self):
        frame_objects()

    def choose(self):
        (self.source_vertex, self.source_pixel), (self.second_vertex, self.second_pixel) = choose_vertices("cow", 2)
        ((self.target_vertex, self.target_pixel),) = choose_vertices("triceratops", 1)
        print(f"clicking cow vertices {self.source_vertex}, {self.second_vertex} at {tuple(self.source_pixel)}, "
              f"{tuple(self.second_pixel)}; triceratops vertex {self.target_vertex} at {tuple(self.target_pixel)}",
              flush=True)

    def start(self):
        window, area, region = view3d()
        with bpy.context.temp_override(window=window, screen=window.screen, area=area, region=region):
            bpy.ops.ed.undo_push(message="Scene made by the test")  # else undo would go back to the empty file
            result = bpy.ops.meshmorph.pick_pairs("INVOKE_DEFAULT")
        assert result == {"RUNNING_MODAL"}, result

    def click_source(self):
        self.click_at(self.source_pixel)

    def check_pending(self):
        assert pick.PENDING.get("object") == "cow", pick.PENDING
        check_under_pointer("cow", pick.PENDING["vertex"], self.source_pixel)
        self.picked_source = pick.PENDING["vertex"]

    def click_miss(self):
        _window, _area, region = view3d()
        self.click_at(type(self.source_pixel)((60.0, region.height - 120.0)))  # empty space above the objects

    def check_miss(self):
        assert pick.PENDING == {"object": "cow", "vertex": self.picked_source}, pick.PENDING
        assert pairs() == [], pairs()

    def click_target(self):
        self.click_at(self.target_pixel)

    def check_pair(self):
        assert len(pairs()) == 1 and pairs()[0][0] == self.picked_source and pick.PENDING == {}, (pairs(), pick.PENDING)
        check_under_pointer("triceratops", pairs()[0][1], self.target_pixel)
        self.picked_pair = pairs()[0]

    def click_second_source(self):
        self.click_at(self.second_pixel)

    def check_second_pending(self):
        assert pick.PENDING.get("object") == "cow", pick.PENDING
        check_under_pointer("cow", pick.PENDING["vertex"], self.second_pixel)

    def right_click(self):
        self.click_at(self.second_pixel, BUTTON_RIGHT)

    def check_dropped(self):
        assert pick.PENDING == {} and pairs() == [self.picked_pair], (pick.PENDING, pairs())

    def check_removed(self):
        assert pairs() == [], pairs()

    def escape(self):
        xtest().key("Escape")

    def undo(self):
        self.history("undo")

    def redo(self):
        self.history("redo")

    def history(self, step):
        window, area, region = view3d()
        with bpy.context.temp_override(window=window, screen=window.screen, area=area, region=region):
            result = getattr(bpy.ops.ed, step)()
        assert result == {"FINISHED"}, (step, result)

    def check_undone(self):
        # The whole pick session is one undo step.
        assert pairs() == [], f"undo after the pick tool left {pairs()}"

    def check_redone(self):
        assert pairs() == [self.picked_pair], pairs()

    def check_ended(self):
        assert pick.PENDING == {}, f"a click after Esc still picked: {pick.PENDING}"
        assert pairs() == [self.picked_pair], pairs()


def watchdog():
    finish(False, f"no result after {WATCHDOG_SECONDS} s")


def main():
    if bpy.app.background:
        finish(False, "this test needs a window: run it under xvfb-run without -b")
    try:
        build_scene()
    except Exception:  # noqa: BLE001
        traceback.print_exc()
        finish(False, "setting up the scene failed")
    bpy.app.timers.register(Run().tick, first_interval=1.0)
    bpy.app.timers.register(watchdog, first_interval=WATCHDOG_SECONDS)


main()
