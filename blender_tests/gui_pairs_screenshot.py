"""The Morph tab and the pair markers in a real Blender window (under xvfb-run): the real cow and triceratops with
the demo's pairs, the sidebar on the Morph tab, screenshots with the markers off and on, and checks on the pictures:
the marker points appear only when they are drawn, and the sidebar shows the panel. The picture with the markers
is kept as $MESHMORPH_ARTIFACT_DIR/pairs_panel.png.

Blender 3.4 to 4.4 have no Python API for a sidebar's tab, so the test turns the mouse wheel over the tab strip
(Ctrl held from Blender 4) through the X server's XTest extension (xinput.py), as a user would; a newer Blender's
Region.active_panel_category is used when it exists. The script drives the window from timers and ends Blender
itself with the test's exit status (os._exit: an exception in a timer does not reach --python-exit-code).
"""

import math
import os
import sys
import tempfile
import traceback

import bpy
import numpy as np
from mathutils import Euler

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import support  # noqa: E402  (needs the path above)
from xinput import BUTTON_LEFT, WHEEL_DOWN, xtest  # noqa: E402

import meshmorph  # noqa: E402
from meshmorph import markers, panel  # noqa: E402

ARTIFACTS = os.environ.get("MESHMORPH_ARTIFACT_DIR") or tempfile.mkdtemp(prefix="meshmorph_gui_")
EXAMPLE = support.ADDON_DIR.parent / "examples" / "cow_triceratops.json"
WATCHDOG_SECONDS = 150
DRAWS = {"main": 0}


def finish(ok, message):
    print(("PASS " if ok else "FAIL ") + message, flush=True)
    os._exit(0 if ok else 1)


# --- The scene -----------------------------------------------------------------------------------------------------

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


def count_panel_draws():
    # Counting the panel's draws shows which tab the sidebar shows.
    draw = panel.MESHMORPH_PT_main.draw

    def counting_draw(self, context):
        DRAWS["main"] += 1
        draw(self, context)

    panel.MESHMORPH_PT_main.draw = counting_draw


def build_scene():
    bpy.context.preferences.view.show_splash = False
    count_panel_draws()  # before registering, so that the registered class counts from the start
    meshmorph.register()
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    # Side by side, both facing +Y (the front view's far side), so that the links run across.
    cow = import_off("cow", (0.75, 0.0, 0.0), 1.0)
    triceratops = import_off("triceratops", (-0.75, 0.0, 0.1), 0.065)
    bpy.context.scene.meshmorph.source = cow
    cow.meshmorph.target = triceratops
    bpy.context.scene.meshmorph.show_markers = True
    assert bpy.ops.meshmorph.pairs_import(filepath=str(EXAMPLE)) == {"FINISHED"}
    assert bpy.ops.meshmorph.pairs_mirror() == {"FINISHED"}
    cow.meshmorph.active_pair = 0
    # Opened now, so that its place is laid out when the first timer step reads it.
    view3d()[1].spaces.active.show_region_ui = True
    return cow, triceratops


def view3d():
    window = bpy.context.window_manager.windows[0]
    area = next(a for a in window.screen.areas if a.type == "VIEW_3D")
    regions = {r.type: r for r in area.regions}
    return window, area, regions["WINDOW"], regions["UI"]


def frame_objects():
    window, area, region, _sidebar = view3d()
    space = area.spaces.active
    space.overlay.show_floor = space.overlay.show_axis_x = space.overlay.show_axis_y = False
    space.overlay.show_cursor = False
    rv3d = space.region_3d
    rv3d.view_perspective = "PERSP"
    rv3d.view_rotation = Euler((math.radians(70), 0.0, math.radians(205))).to_quaternion()
    with bpy.context.temp_override(window=window, area=area, region=region):
        bpy.ops.view3d.view_all(center=False)


def center_between_toolbar_and_sidebar():
    """view_all centres on the whole region, part of which the sidebar covers: move the view so the objects sit
    in the middle of the uncovered part. Needs a redraw after frame_objects (the view matrices)."""
    from bpy_extras.view3d_utils import region_2d_to_location_3d

    _window, area, region, sidebar = view3d()
    toolbar = next(r for r in area.regions if r.type == "TOOLS")
    rv3d = area.spaces.active.region_3d
    left, right = toolbar.x + toolbar.width - region.x, sidebar.x - region.x
    y = region.height / 2
    here = region_2d_to_location_3d(region, rv3d, (region.width / 2, y), rv3d.view_location)
    there = region_2d_to_location_3d(region, rv3d, ((left + right) / 2, y), rv3d.view_location)
    rv3d.view_location += here - there
    rv3d.view_distance *= 0.95


# --- Real input to the sidebar's tab strip -------------------------------------------------------------------------

class SidebarDrag:
    """Drags the sidebar's left edge outwards by pixels, over several timer ticks, as a user widens it to read
    the pair list's vertex columns."""

    def __init__(self, pixels, moves=4):
        self.pixels, self.moves = pixels, moves

    def edge(self):
        window, _area, _region, sidebar = view3d()
        # The region's edge zone starts a few pixels inside it, where its panels begin; low down, below the
        # panels, since a button under the pointer takes the press.
        return window, sidebar.x + 10, sidebar.y + 12

    def steps(self):
        window, x, y = self.edge()
        yield lambda: xtest().move(window, x, y)
        yield lambda: xtest().button(BUTTON_LEFT, True)
        for k in range(1, self.moves + 1):
            yield lambda k=k: xtest().move(window, x - self.pixels * k // self.moves, y)
        yield lambda: xtest().button(BUTTON_LEFT, False)


def show_morph_tab(attempt):
    window, _area, _region, sidebar = view3d()
    if hasattr(sidebar, "active_panel_category"):  # Blender 4.5+
        sidebar.active_panel_category = "Morph"
        return
    # Tabs stand at the sidebar's right edge; the wheel over them steps to the next tab, Morph is the last one.
    # Blender 4 takes the plain wheel there for scrolling: it steps tabs with Ctrl held, as over the whole sidebar.
    scale = bpy.context.preferences.system.ui_scale
    x = sidebar.x + sidebar.width - round(8 * scale)
    y = sidebar.y + sidebar.height - round((60 + 25 * attempt) * scale)
    xtest().move(window, x, y)
    control = bpy.app.version >= (4, 0, 0)
    if control:
        xtest().key("Control_L", True)
    for _ in range(8):
        xtest().click(WHEEL_DOWN)
    if control:
        xtest().key("Control_L", False)


# --- Screenshots and what they must show ---------------------------------------------------------------------------

def redraw_and_screenshot(path):
    """Blender 3.x saves its own screenshot; from Blender 4 (4.3 under Xvfb with Mesa's llvmpipe) that one is all
    black, its front buffer read back empty, so the picture is read from the X server, which holds what was drawn."""
    window, area, _region, _sidebar = view3d()
    with bpy.context.temp_override(window=window, area=area):
        bpy.ops.wm.redraw_timer(type="DRAW_WIN_SWAP", iterations=1)
        if bpy.app.version >= (4, 0, 0):
            xtest().screenshot(window, path)
            result = {"FINISHED"}
        else:
            result = bpy.ops.screen.screenshot(filepath=path)
    assert result == {"FINISHED"} and os.path.isfile(path), (result, path)



def load_pixels(path):
    """(height, width, 3) floats 0..1 of a PNG, rows from the bottom as Blender's region coordinates."""
    image = bpy.data.images.load(path)
    try:
        width, height = image.size
        pixels = np.empty(width * height * image.channels, dtype=np.float32)
        image.pixels.foreach_get(pixels)
        return pixels.reshape(height, width, image.channels)[:, :, :3]
    finally:
        bpy.data.images.remove(image)


def crop(pixels, region, inset=0):
    return pixels[region.y + inset:region.y + region.height - inset, region.x + inset:region.x + region.width - inset]


def color_mask(pixels, color, tolerance=0.12):
    return np.all(np.abs(pixels - np.asarray(color[:3])) <= tolerance, axis=-1)


def solid_cores(mask, radius=1):
    """Pixels whose whole (2 radius + 1)-square neighbourhood is in mask: a marker's square point leaves a core, the
    thin strokes of a label of the same colour do not."""
    height, width = mask.shape
    core = np.ones((height - 2 * radius, width - 2 * radius), dtype=bool)
    for dy in range(2 * radius + 1):
        for dx in range(2 * radius + 1):
            core &= mask[dy:dy + height - 2 * radius, dx:dx + width - 2 * radius]
    return int(np.count_nonzero(core))


def marker_counts(pixels, view, sidebar):
    """Core pixels of square points in the source and target marker colours, in the viewport left of the sidebar."""
    viewport = crop(pixels, view)[:, :max(sidebar.x - view.x, 1)]
    return tuple(solid_cores(color_mask(viewport, color)) for color in (markers.SOURCE_COLOR, markers.TARGET_COLOR))


def check_pictures(without_path, with_path):
    _window, _area, view, sidebar = view3d()
    without, with_markers = load_pixels(without_path), load_pixels(with_path)
    failures = []
    off, on = marker_counts(without, view, sidebar), marker_counts(with_markers, view, sidebar)
    print(f"marker point pixels (source, target): markers off {off}, on {on}", flush=True)
    for side, before, after in zip(("source", "target"), off, on):
        # A visible 9-pixel point leaves 49 core pixels; labels in the same colour leave none.
        if after < 60 or after < 10 * max(before, 1):
            failures.append(f"the {side} markers are not in the picture ({before} pixels of their colour without "
                            f"markers, {after} with)")
    bar = crop(with_markers, sidebar, inset=4)
    distinct = len(np.unique((bar * 255).astype(np.uint8).reshape(-1, 3), axis=0))
    print(f"sidebar {sidebar.width}x{sidebar.height}: brightness spread {bar.std():.3f}, {distinct} colours",
          flush=True)
    if bar.std() < 0.03 or distinct < 20:
        failures.append("the sidebar is blank")
    return failures


# --- The steps, one timer tick each --------------------------------------------------------------------------------

class Run:
    def __init__(self):
        # The sidebar is widened once the window has settled (a drag in the first second does nothing), then the
        # view is framed for the space left.
        self.steps = [self.settle, self.switch_tab, self.wait_for_tab, self.widen, self.frame, self.center,
                      self.markers_off, self.shot_without, self.markers_on, self.shot_with, self.check]
        self.attempt = 0
        self.draws_before = 0
        self.without = os.path.join(ARTIFACTS, "pairs_panel_no_markers.png")
        self.with_markers = os.path.join(ARTIFACTS, "pairs_panel.png")

    def tick(self):
        try:
            delay = self.steps[0]()
        except Exception:  # noqa: BLE001 (any failure ends the test with its traceback and status 1)
            traceback.print_exc()
            finish(False, f"step {self.steps[0].__name__} raised")
        if delay is None:
            self.steps.pop(0)
            delay = 0.3
        return delay

    def settle(self):
        # Blender 4.3 on Mesa's llvmpipe can keep its main thread busy for seconds after the window opens (seen
        # by a probe: timers late by 9 s); the tab strip is driven once the loop keeps time, as gui_cancel does.
        if not hasattr(self, "settling"):
            self.settling = support.settled()
        return next(self.settling, None)

    def frame(self):
        frame_objects()

    def widen(self):
        # Runs the drag's steps one per tick in place of this one.
        width = view3d()[3].width
        self.steps[1:1] = list(SidebarDrag(130).steps()) + [lambda: print(
            f"sidebar widened from {width} to {view3d()[3].width} pixels", flush=True)]

    def center(self):
        center_between_toolbar_and_sidebar()

    def switch_tab(self):
        self.draws_before = DRAWS["main"]
        show_morph_tab(self.attempt)

    def wait_for_tab(self):
        # Blender 4.3 switches the tab on the wheel but may leave the sidebar undrawn until something asks for a
        # redraw; asking does not change which tab is active.
        view3d()[1].tag_redraw()
        if DRAWS["main"] > self.draws_before:
            print(f"Morph tab shown (panel drawn {DRAWS['main']} times)", flush=True)
            return None
        self.attempt += 1
        if self.attempt > 6:
            failed = os.path.join(ARTIFACTS, "pairs_panel_failed.png")
            redraw_and_screenshot(failed)
            finish(False, f"the sidebar does not show the Morph tab (MESHMORPH_PT_main never drawn): see {failed}")
        show_morph_tab(self.attempt)
        return 0.5

    def markers_off(self):
        bpy.context.scene.meshmorph.show_markers = False
        view3d()[1].tag_redraw()

    def shot_without(self):
        redraw_and_screenshot(self.without)

    def markers_on(self):
        bpy.context.scene.meshmorph.show_markers = True
        view3d()[1].tag_redraw()

    def shot_with(self):
        redraw_and_screenshot(self.with_markers)

    def check(self):
        failures = check_pictures(self.without, self.with_markers)
        if DRAWS["main"] == 0:
            failures.append("the Morph panel was never drawn")
        if markers.handler_count() != 2:
            failures.append(f"{markers.handler_count()} marker draw handlers, expected 2")
        finish(not failures,
               "; ".join(failures) or f"screenshot with pair markers and the Morph tab: {self.with_markers}")


def watchdog():
    finish(False, f"no result after {WATCHDOG_SECONDS} s")


def main():
    os.makedirs(ARTIFACTS, exist_ok=True)
    if bpy.app.background:
        finish(False, "this test needs a window: run it under xvfb-run without -b")
    try:
        build_scene()
    except Exception:  # noqa: BLE001
        traceback.print_exc()
        finish(False, "setting up the scene failed")
    run = Run()
    bpy.app.timers.register(run.tick, first_interval=1.0)
    bpy.app.timers.register(watchdog, first_interval=WATCHDOG_SECONDS)


main()
