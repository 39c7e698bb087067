"""Headless Blender part of the demo: cow into triceratops (or any two meshes of one kind).

Top row: the source, its sphere map after aligning the feature pairs (pairs marked), the same for the
target, and the target. Bottom row: the morph at t = 0, .25, .5, .75, 1. The .blend also holds the
morph as one object with shape keys Basis (source) and Target, keyframed 0 -> 1 over frames 1-60.

blender -b --factory-startup --python tools/demo_scene.py -- --meshes A.off B.off --pairs P.json --out DIR
"""

import argparse
import json
import pathlib
import sys

import bpy
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "addon"))

from meshmorph import api  # noqa: E402  (needs the path above)

COLORS = [(0.80, 0.55, 0.35, 1.0), (0.40, 0.65, 0.45, 1.0)]


def arguments():
    parser = argparse.ArgumentParser(prog="demo_scene.py")
    parser.add_argument("--meshes", nargs=2, required=True, help="source and target mesh files")
    parser.add_argument("--pairs", required=True, help="pairs JSON (source = first mesh)")
    parser.add_argument("--out", required=True)
    return parser.parse_args(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])


def z_up(vertices):
    """The files are Y-up; Blender is Z-up."""
    return vertices[:, [0, 2, 1]] * [1, -1, 1]


def add_object(name, vertices, faces, location, color):
    data = bpy.data.meshes.new(name)
    data.from_pydata(np.asarray(vertices).tolist(), [], np.asarray(faces).tolist())
    data.validate()
    obj = bpy.data.objects.new(name, data)
    obj.location = location
    obj.color = color
    bpy.context.scene.collection.objects.link(obj)
    return obj


def mark(points, location, prefix):
    for label, point in points:
        bpy.ops.mesh.primitive_uv_sphere_add(radius=0.06, location=tuple(np.asarray(location) + point))
        bpy.context.active_object.name = f"{prefix} {label}"
        bpy.context.active_object.color = (0.9, 0.1, 0.1, 1.0)


def main():
    args = arguments()
    out = pathlib.Path(args.out).resolve()  # Blender saves to absolute paths only
    out.mkdir(parents=True, exist_ok=True)
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene

    source, target = (api.read_mesh(p) for p in args.meshes)
    names = [pathlib.Path(p).stem for p in args.meshes]
    # Both shapes in the source's frame at one size, so that the in-between shapes are not dominated by
    # the larger model (the linear blend keeps each input's own coordinates at t = 0 and t = 1).
    size = lambda V: np.linalg.norm(V.max(0) - V.min(0))
    centre = lambda V: 0.5 * (V.max(0) + V.min(0))
    Vs = z_up((source.vertices - centre(source.vertices)) * 2.0 / size(source.vertices))
    Vt = z_up((target.vertices - centre(target.vertices)) * 2.0 / size(target.vertices))
    pairs = api.as_pairs(json.loads(pathlib.Path(args.pairs).read_text())["pairs"])

    result = api.morph(Vs, source.faces, Vt, target.faces, pairs,
                       progress=lambda fraction, stage: print(f"demo: {fraction:4.0%} {stage}") or True)
    report = result["report"]

    # Top row: inputs and aligned maps.
    maps = {}
    for key, mesh in (("source", source), ("target", target)):
        S, _ = api.parameterize(mesh.vertices, mesh.faces)
        maps[key] = S
    aligned = api.align_features(maps["source"], source.faces, maps["target"], target.faces, pairs)
    add_object(f"{names[0]} (source)", Vs, source.faces, (0, 0, 2.4), COLORS[0])
    add_object(f"{names[0]} aligned sphere map", aligned["source"], source.faces, (2.4, 0, 2.4), COLORS[0])
    mark([(label, aligned["source"][s]) for s, _, label in pairs], (2.4, 0, 2.4), "source pair")
    add_object(f"{names[1]} aligned sphere map", aligned["target"], target.faces, (7.2, 0, 2.4), COLORS[1])
    mark([(label, aligned["target"][t]) for _, t, label in pairs], (7.2, 0, 2.4), "target pair")
    add_object(f"{names[1]} (target)", Vt, target.faces, (9.6, 0, 2.4), COLORS[1])

    # Bottom row: five frames of the morph.
    for k, t in enumerate((0.0, 0.25, 0.5, 0.75, 1.0)):
        shape = (1 - t) * result["source"] + t * result["target"]
        color = tuple((1 - t) * a + t * b for a, b in zip(COLORS[0], COLORS[1]))
        add_object(f"morph t={t:.2f}", shape, result["faces"], (2.4 * k, 0, 0), color)

    # The morph itself: shape keys, keyframed, to play in the viewport or render on a farm.
    morph = add_object(f"{names[0]} to {names[1]} morph", result["source"], result["faces"], (4.8, 0, -2.6),
                       (0.7, 0.7, 0.75, 1.0))
    morph.shape_key_add(name="Basis", from_mix=False)
    key = morph.shape_key_add(name="Target", from_mix=False)
    key.data.foreach_set("co", np.asarray(result["target"], dtype=np.float32).ravel())
    for frame, value in ((1, 0.0), (60, 1.0)):
        key.value = value
        key.keyframe_insert("value", frame=frame)
    morph.hide_render = True  # the picture shows the frames above; the object is for playback
    scene.frame_start, scene.frame_end = 1, 60

    camera_data = bpy.data.cameras.new("camera")
    camera_data.type = "ORTHO"
    camera_data.ortho_scale = 12.5
    camera = bpy.data.objects.new("camera", camera_data)
    camera.location = (4.8, -20, 1.2)
    camera.rotation_euler = (1.5708, 0, 0)
    scene.collection.objects.link(camera)
    scene.camera = camera
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.display.shading.light = "STUDIO"
    scene.display.shading.color_type = "OBJECT"
    scene.display.shading.show_cavity = True
    scene.render.resolution_x = 1600
    scene.render.resolution_y = 760
    scene.render.filepath = str(out / "demo.png")
    bpy.ops.wm.save_as_mainfile(filepath=str(out / "demo.blend"))
    bpy.ops.render.render(write_still=True)
    print(f"demo: metamesh {report['metamesh']['vertices']} vertices, {report['metamesh']['faces']} faces from "
          f"{len(source.vertices)} + {len(target.vertices)}; landmark gap {report['alignment']['landmark_gap']:.1e}; "
          f"{report['seconds']['total']:.2f} s")


main()
