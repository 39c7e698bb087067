"""Headless Blender part of the demo: cow into triceratops (or any two meshes of one kind), baked by the
add-on itself, as an animator would in the Morph tab.

The meshes are imported as objects (Y-up files to Z-up, as batch.py does) and scaled to one size by
object scale, since in world space the add-on morphs what the scene shows. Each gets UVs (Smart UV
Project) and an image-texture material whose image the script paints (a checker on the cow, scales
on the triceratops) and packs into the .blend. The pairs go on the source object; meshmorph.bake
makes the result (shape keys Basis, 8 ARAP in-betweens and Target driven by its keyframed "morph"
property, frames 1-61; the inputs' UVs and a material that cross-fades their textures by that
property) and meshmorph.stage_previews the stages. The .blend is saved with the inputs hidden and
EEVEE as the render engine, so that opening it and pressing play or render shows the morph.

The picture is a contact sheet of renders: top row the textured source (EEVEE), the bake method's third
stage of both sphere maps (the common triangulation; the aligned maps for the thesis) with the pairs marked (Workbench, object colours), the textured target (EEVEE); bottom row the
baked result itself (EEVEE) where the morph control Blender evaluates is t = 0, .25, .5, .75, 1
(found by bisection over the frames, since the keys ease in and out), labelled with t and the frame.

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


def smart_unwrap(obj):
    """UVs by Smart UV Project, which needs obj active and in Edit Mode with everything selected."""
    for other in bpy.context.view_layer.objects:
        other.select_set(other == obj)
    bpy.context.view_layer.objects.active = obj
    if not obj.data.uv_layers:
        obj.data.uv_layers.new(name="UVMap")
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    bpy.ops.uv.smart_project(island_margin=0.02)
    bpy.ops.object.mode_set(mode="OBJECT")


def checker_pixels(size=512, cells=16, light=(0.93, 0.87, 0.72), dark=(0.30, 0.17, 0.09)):
    u, v = np.meshgrid(np.arange(size), np.arange(size))
    odd = ((u * cells // size + v * cells // size) % 2).astype(bool)
    return np.where(odd[..., None], np.array(dark), np.array(light))


def scale_pixels(size=512, cells=12, seed=5):
    """Reptile scales: the cells of jittered seeds on a torus (so the image tiles), each a shade of green
    darkening towards its border."""
    rng = np.random.default_rng(seed)
    seeds = (np.stack(np.meshgrid(np.arange(cells), np.arange(cells)), -1).reshape(-1, 2)
             + rng.uniform(0.15, 0.85, (cells * cells, 2))) / cells
    shade = rng.uniform(0.0, 1.0, len(seeds))
    u, v = np.meshgrid((np.arange(size) + 0.5) / size, (np.arange(size) + 0.5) / size)
    pixels = np.stack([u.ravel(), v.ravel()], -1)
    nearest = np.full(len(pixels), np.inf)
    second = np.full(len(pixels), np.inf)
    owner = np.zeros(len(pixels), dtype=int)
    for k, point in enumerate(seeds):
        delta = np.abs(pixels - point)
        d = np.linalg.norm(np.minimum(delta, 1.0 - delta), axis=1)
        closer = d < nearest
        second = np.where(closer, nearest, np.minimum(second, d))
        owner = np.where(closer, k, owner)
        nearest = np.minimum(nearest, d)
    edge = np.clip((second - nearest) * cells * 2.5, 0.0, 1.0) ** 0.5  # 0 on a cell border
    base = np.array([0.20, 0.42, 0.16]) + shade[owner, None] * np.array([0.25, 0.25, 0.05])
    colour = base * (0.25 + 0.75 * edge[:, None])
    return colour.reshape(size, size, 3)


def image_material(name, rgb):
    """A material showing a painted image (packed into the .blend) through the mesh's UVs."""
    height, width, _ = rgb.shape
    image = bpy.data.images.new(f"{name} texture", width, height, alpha=False)
    rgba = np.concatenate([rgb, np.ones((height, width, 1))], axis=2).astype(np.float32)
    image.pixels.foreach_set(rgba.ravel())
    image.pack()  # the image has no file: the .blend carries it
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    nodes = material.node_tree.nodes
    texture = nodes.new("ShaderNodeTexImage")
    texture.image = image
    bsdf = nodes["Principled BSDF"]
    material.node_tree.links.new(texture.outputs["Color"], bsdf.inputs["Base Color"])
    bsdf.inputs["Roughness"].default_value = 0.6
    nodes.active = texture  # what Workbench's Texture colour and texture painting show
    return material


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


def render_tile(scene, camera, shown, path, engine="BLENDER_WORKBENCH"):
    scene.render.engine = engine
    for obj in scene.objects:
        obj.hide_render = obj not in shown and obj.type not in {"CAMERA", "LIGHT"}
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


def add_label(scene, text, location, material):
    curve = bpy.data.curves.new(text, "FONT")
    curve.body = text
    curve.align_x = "CENTER"
    curve.size = 0.17
    label = bpy.data.objects.new(f"label {text}", curve)
    label.location = location
    label.rotation_euler = VIEW
    label.color = (0.1, 0.1, 0.1, 1.0)
    curve.materials.append(material)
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
    for obj, color, name, pixels in ((source, SOURCE_COLOR, "hide", checker_pixels),
                                     (target, TARGET_COLOR, "scales", scale_pixels)):
        scale_to_one_size(obj)
        obj.color = color
        smart_unwrap(obj)
        obj.data.materials.append(image_material(f"{obj.name} {name}", pixels()))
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
    # EEVEE for the textured tiles (Blender 4.2+ calls it EEVEE Next); Workbench for the sphere maps.
    eevee = "BLENDER_EEVEE_NEXT" if bpy.app.version >= (4, 2, 0) else "BLENDER_EEVEE"
    scene.render.engine = eevee
    scene.eevee.taa_render_samples = 16
    scene.world = bpy.data.worlds.new("demo world")
    scene.world.use_nodes = False
    scene.world.color = (0.55, 0.56, 0.60)  # EEVEE's ambient light and both engines' background
    sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", "SUN"))
    sun.data.energy = 3.0
    sun.rotation_euler = Euler((math.radians(40), 0.0, math.radians(-20)))
    scene.collection.objects.link(sun)
    scene.view_settings.view_transform = "Standard"  # the painted colours as painted, not Filmic's
    label_material = bpy.data.materials.new("label")
    label_material.diffuse_color = (0.05, 0.05, 0.05, 1.0)
    label_material.use_nodes = True
    label_material.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (0.02, 0.02, 0.02, 1.0)
    scene.display.shading.light = "STUDIO"
    scene.display.shading.color_type = "OBJECT"
    scene.display.shading.show_cavity = True
    scene.render.resolution_x = scene.render.resolution_y = TILE
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = False

    # The saved file plays and renders the morph: inputs hidden, the stage previews out of renders, the
    # camera on the result. The tiles below show them again, one by one.
    for obj in (source, target):
        obj.hide_set(True)
        obj.hide_render = True
    stages.hide_render = True
    frame_camera(camera, [morph])
    scene.frame_set(FRAMES[0])
    bpy.ops.wm.save_as_mainfile(filepath=str(out / "demo.blend"))
    stages.hide_render = False

    with tempfile.TemporaryDirectory() as folder:
        tiles = pathlib.Path(folder)
        top = [render_tile(scene, camera, [source], tiles / "source.png", eevee)]
        # The third stage of each input by the bake's method: the aligned map (thesis) or the common
        # triangulation in that input's domain (common, the default).
        third = "triangulation" if f"{source.name} triangulation" in stages.objects else "aligned"
        for name in (f"{source.name} {third}", f"{target.name} {third}"):
            preview = stages.objects[name]
            top.append(render_tile(scene, camera, [preview, stages.objects[f"{name} pairs"]], tiles / f"{name}.png"))
        top.append(render_tile(scene, camera, [target], tiles / "target.png", eevee))

        bottom = []
        # The morph control (the object's "morph" property) is t; the shape keys it drives (Target and
        # the in-betweens) follow the interpolation's path.
        control = lambda: float(morph["morph"])
        low, high = world_bounds([morph])
        for t in (0.0, 0.25, 0.5, 0.75, 1.0):
            frame = frame_where(scene, control, t)
            label = add_label(scene, f"t = {control():.2f}   frame {frame:.1f}",
                              (0.5 * (low[0] + high[0]), 0.5 * (low[1] + high[1]), low[2] - 0.3), label_material)
            bottom.append(render_tile(scene, camera, [morph, label], tiles / f"frame_{frame}.png", eevee))
            print(f"demo: frame {frame:.2f}: morph = {control():.3f}")
            bpy.data.objects.remove(label)
        save_png([np.concatenate(top, axis=1), np.concatenate(bottom, axis=1)], out / "demo.png")

    metamesh = len(morph.data.vertices)
    print(f"demo: {morph.name}: {metamesh} vertices from {len(source.data.vertices)} + {len(target.data.vertices)}; "
          f"saved {out / 'demo.blend'} and {out / 'demo.png'}")


main()
