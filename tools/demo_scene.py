"""Headless Blender part of the demo: each input mesh in its normalized frame and its simplified
version, side by side, saved as a .blend and rendered with Workbench to a PNG.

blender -b --factory-startup --python tools/demo_scene.py -- --meshes A.off B.off --out DIR
"""

import argparse
import pathlib
import sys

import bpy

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "addon"))

from meshmorph import api  # noqa: E402  (needs the path above)


def arguments():
    parser = argparse.ArgumentParser(prog="demo_scene.py")
    parser.add_argument("--meshes", nargs="+", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--vertices", type=int, default=500)
    return parser.parse_args(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])


def add_object(name, vertices, faces, location, color):
    data = bpy.data.meshes.new(name)
    data.from_pydata(vertices.tolist(), [], faces.tolist())
    data.validate()
    obj = bpy.data.objects.new(name, data)
    obj.location = location
    obj.color = color
    bpy.context.scene.collection.objects.link(obj)
    return obj


def main():
    args = arguments()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    bpy.ops.wm.read_homefile(use_empty=True)
    scene = bpy.context.scene

    colors = [(0.80, 0.55, 0.35, 1.0), (0.40, 0.65, 0.45, 1.0)]
    for column, path in enumerate(args.meshes):
        name = pathlib.Path(path).stem
        mesh = api.read_mesh(path)
        api.require_supported(api.info(mesh.vertices, mesh.faces), name)
        frame = api.normalize(mesh.vertices)
        # Shown centred and scaled by the normalization but in the file's own orientation (the PCA
        # axes carry no sense of up), turned from the files' Y-up to Blender's Z-up.
        normalized = ((mesh.vertices - frame.center) * frame.scale)[:, [0, 2, 1]] * [1, -1, 1]
        simplified = api.simplify(normalized, mesh.faces, args.vertices)
        x = 2.4 * column
        add_object(f"{name} ({len(mesh.vertices)} vertices)", normalized, mesh.faces, (x, 0, 1.2), colors[column])
        add_object(f"{name} simplified ({len(simplified.vertices)} vertices)", simplified.vertices, simplified.faces,
                   (x, 0, -1.2), colors[column])
        print(f"demo: {name}: {len(mesh.vertices)} vertices -> {len(simplified.vertices)}, "
              f"{len(simplified.collapses)} recorded collapses")

    camera_data = bpy.data.cameras.new("camera")
    camera_data.type = "ORTHO"
    camera_data.ortho_scale = 2.4 * len(args.meshes) + 1.0
    camera = bpy.data.objects.new("camera", camera_data)
    camera.location = (1.2 * (len(args.meshes) - 1), -10, 0)
    camera.rotation_euler = (1.5708, 0, 0)
    scene.collection.objects.link(camera)
    scene.camera = camera

    scene.render.engine = "BLENDER_WORKBENCH"
    scene.display.shading.light = "STUDIO"
    scene.display.shading.color_type = "OBJECT"
    scene.display.shading.show_cavity = True
    scene.render.resolution_x = 960
    scene.render.resolution_y = 960
    scene.render.filepath = str(out / "demo.png")
    bpy.ops.wm.save_as_mainfile(filepath=str(out / "demo.blend"))
    bpy.ops.render.render(write_still=True)


main()
