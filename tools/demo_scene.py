"""Headless Blender part of the demo: cow into triceratops (or any two meshes of one kind), baked by the
add-on itself, as an animator would in the Morph tab.

The meshes are imported as objects (Y-up files to Z-up, as batch.py does) and scaled to one size by
object scale, since in world space the add-on morphs what the scene shows; the pairs go on the
source object; meshmorph.bake makes the result (shape keys Basis, 8 in-betweens and Target driven by its keyframed
"morph" property, frames 1-61) and meshmorph.stage_previews the stages. The .blend is saved with the
inputs hidden, so that opening it and pressing play shows the morph.

The picture is a contact sheet of renders (Workbench): top row the source, both aligned sphere maps
with the pairs marked, the target; bottom row the baked result itself at frames 1, 16, 31, 46, 61,
labelled with the morph control's value Blender evaluates at that frame (t = 0, .25, .5, .75, 1:
the demo asks for linear keys through Blender's keyframe preference); the in-between shape keys it
drives give the as-rigid-as-possible path.

blender -b --factory-startup --python tools/demo_scene.py -- --meshes A.off B.off --pairs P.json --out DIR
"""

import argparse
import math
import pathlib
import sys
import tempfile

import bpy
import numpy as np
from mathutils import Euler, Vector

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "addon"))

import meshmorph  # noqa: E402  (needs the path above)
from meshmorph import batch, pairs_json  # noqa: E402

FRAMES = (1, 61)
TILE = 360
SOURCE_COLOR, TARGET_COLOR, RESULT_COLOR = (0.80, 0.55, 0.35, 1.0), (0.40, 0.65, 0.45, 1.0), (0.62, 0.62, 0.70, 1.0)
VIEW = Euler((math.radians(78), 0.0, math.radians(35)))  # a three-quarter view from the front left


def arguments():
    parser = argparse.ArgumentParser(prog="demo_scene.py")
    parser.add_argument("--meshes", nargs=2, required=True, help="source and target mesh files")
    parser.add_argument("--pairs", required=True, help="pairs JSON (source = first mesh)")
    parser.add_argument("--out", required=True)
    return parser.parse_args(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])


def scale_to_one_size(obj, size=2.0):
    """Object scale and location only, so that the mesh's vertices (and the pairs' indices) stay."""
    corners = np.array([tuple(c) for c in obj.bound_box])
    low, high = corners.min(0), corners.max(0)
    factor = size / float(np.linalg.norm(high - low))
    obj.scale = (factor, factor, factor)
    obj.location = tuple(-factor * 0.5 * (low + high))


def world_bounds(objects):
    points = np.array([tuple(o.matrix_world @ Vector(c)) for o in objects for c in o.bound_box])
    return points.min(0), points.max(0)


def frame_camera(camera, objects):
    """Points the orthographic camera along VIEW at the objects and fits them in."""
    low, high = world_bounds(objects)
    centre = Vector(0.5 * (low + high))
    rotation = VIEW.to_matrix()
    camera.rotation_euler = VIEW
    camera.location = centre + rotation @ Vector((0.0, 0.0, 20.0))
    corners = [Vector((x, y, z)) for x in (low[0], high[0]) for y in (low[1], high[1]) for z in (low[2], high[2])]
    in_view = [rotation.transposed() @ (c - centre) for c in corners]
    extent = max(max(abs(p.x), abs(p.y)) for p in in_view)
    camera.data.ortho_scale = 2.3 * extent


def render_tile(scene, camera, shown, path):
    for obj in scene.objects:
        obj.hide_render = obj not in shown and obj.type != "CAMERA"
    frame_camera(camera, [o for o in shown if o.type == "MESH" and o.parent is None] or shown)
    scene.render.filepath = str(path)
    bpy.ops.render.render(write_still=True)
    image = bpy.data.images.load(str(path))
    pixels = np.empty(image.size[0] * image.size[1] * 4, dtype=np.float32)
    image.pixels.foreach_get(pixels)
    width, height = image.size
    bpy.data.images.remove(image)
    return pixels.reshape(height, width, 4)


def set_frame(scene, frame):
    scene.frame_set(int(math.floor(frame)), subframe=frame - math.floor(frame))


def frame_where(scene, value, t):
    """The frame (with subframe) where the keyframed morph control, value(), reaches t; leaves the scene there."""
    low, high = float(FRAMES[0]), float(FRAMES[1])
    for _ in range(30):  # bisection: the keyed curve rises monotonically from 0 to 1
        middle = 0.5 * (low + high)
        set_frame(scene, middle)
        low, high = (middle, high) if value() < t else (low, middle)
    frame = FRAMES[0] if t <= 0 else FRAMES[1] if t >= 1 else 0.5 * (low + high)
    set_frame(scene, frame)
    return frame


def add_label(scene, text, location):
    curve = bpy.data.curves.new(text, "FONT")
    curve.body = text
    curve.align_x = "CENTER"
    curve.size = 0.17
    label = bpy.data.objects.new(f"label {text}", curve)
    label.location = location
    label.rotation_euler = VIEW
    label.color = (0.1, 0.1, 0.1, 1.0)
    scene.collection.objects.link(label)
    return label


def save_png(rows, path):
    height = sum(r.shape[0] for r in rows)
    width = max(r.shape[1] for r in rows)
    sheet = np.empty((height, width, 4), dtype=np.float32)
    sheet[:] = rows[0][0, 0]  # the renders' background
    y = 0
    for row in reversed(rows):  # Blender's pixel rows start at the bottom
        x = (width - row.shape[1]) // 2
        sheet[y:y + row.shape[0], x:x + row.shape[1]] = row
        y += row.shape[0]
    image = bpy.data.images.new("contact sheet", width, height, alpha=False)
    image.pixels.foreach_set(sheet.ravel())
    image.filepath_raw = str(path)
    image.file_format = "PNG"
    image.save()


def main():
    args = arguments()
    out = pathlib.Path(args.out).resolve()  # Blender saves to absolute paths only
    out.mkdir(parents=True, exist_ok=True)
    bpy.ops.wm.read_homefile(use_empty=True)
    meshmorph.register()
    scene = bpy.context.scene

    source, target = (batch.mesh_object_from_file(bpy.context, path, "y") for path in args.meshes)
    for obj, color in ((source, SOURCE_COLOR), (target, TARGET_COLOR)):
        scale_to_one_size(obj)
        obj.color = color
    bpy.context.view_layer.update()

    # What the Morph tab stores: the source, its target and pairs, the frame range.
    settings = scene.meshmorph
    settings.source, source.meshmorph.target = source, target
    for pair in pairs_json.read_pairs(args.pairs):
        item = source.meshmorph.pairs.add()
        item.source_vertex, item.target_vertex, item.name = pair["source"], pair["target"], pair.get("name", "")
    settings.frame_start, settings.frame_end = FRAMES
    settings.space = "WORLD"
    scene.frame_start, scene.frame_end = FRAMES

    for operator in (bpy.ops.meshmorph.bake, bpy.ops.meshmorph.stage_previews):
        if operator() != {"FINISHED"}:
            raise SystemExit(f"demo: {operator.idname_py()} failed")
    morph = next(o for o in bpy.data.objects if o.meshmorph.role == "RESULT")
    morph.color = RESULT_COLOR
    stages = bpy.data.collections[f"meshmorph stages: {source.name} to {target.name}"]

    camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    camera.data.type = "ORTHO"
    scene.collection.objects.link(camera)
    scene.camera = camera
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.display.shading.light = "STUDIO"
    scene.display.shading.color_type = "OBJECT"
    scene.display.shading.show_cavity = True
    scene.render.resolution_x = scene.render.resolution_y = TILE
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = False

    # The saved file plays the morph: inputs hidden, the camera on the result.
    for obj in (source, target):
        obj.hide_set(True)
        obj.hide_render = True
    frame_camera(camera, [morph])
    scene.frame_set(FRAMES[0])
    bpy.ops.wm.save_as_mainfile(filepath=str(out / "demo.blend"))

    with tempfile.TemporaryDirectory() as folder:
        tiles = pathlib.Path(folder)
        top = [render_tile(scene, camera, [source], tiles / "source.png")]
        for name in (f"{source.name} aligned", f"{target.name} aligned"):
            preview = stages.objects[name]
            top.append(render_tile(scene, camera, [preview, stages.objects[f"{name} pairs"]], tiles / f"{name}.png"))
        top.append(render_tile(scene, camera, [target], tiles / "target.png"))

        bottom = []
        # The morph control (the object's "morph" property) is t; the shape keys it drives (Target and
        # the in-betweens) follow the interpolation's path.
        control = lambda: float(morph["morph"])
        low, high = world_bounds([morph])
        for t in (0.0, 0.25, 0.5, 0.75, 1.0):
            frame = frame_where(scene, control, t)
            label = add_label(scene, f"t = {control():.2f}   frame {frame:.1f}",
                              (0.5 * (low[0] + high[0]), 0.5 * (low[1] + high[1]), low[2] - 0.3))
            bottom.append(render_tile(scene, camera, [morph, label], tiles / f"frame_{frame}.png"))
            print(f"demo: frame {frame:.2f}: morph = {control():.3f}")
            bpy.data.objects.remove(label)
        save_png([np.concatenate(top, axis=1), np.concatenate(bottom, axis=1)], out / "demo.png")

    metamesh = len(morph.data.vertices)
    print(f"demo: {morph.name}: {metamesh} vertices from {len(source.data.vertices)} + {len(target.data.vertices)}; "
          f"saved {out / 'demo.blend'} and {out / 'demo.png'}")


main()
