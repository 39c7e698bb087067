"""Headless Blender part of the demo: what the pipeline does so far, on two meshes. Per column: the
input (centred and scaled by its normalization), its simplified version, its sphere map, and the
sphere map after the feature pairs were aligned, with the pairs marked. Saved as a .blend and
rendered with Workbench to a PNG.

blender -b --factory-startup --python tools/demo_scene.py -- --meshes A.off B.off --pairs P.json --out DIR
"""

import argparse
import json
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
    parser.add_argument("--pairs", help="pairs JSON for the two meshes (source = first mesh)")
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
    meshes, maps = [], []
    for column, path in enumerate(args.meshes):
        name = pathlib.Path(path).stem
        mesh = api.read_mesh(path)
        api.require_supported(api.info(mesh.vertices, mesh.faces), name)
        frame = api.normalize(mesh.vertices)
        # Shown centred and scaled by the normalization but in the file's own orientation (the PCA
        # axes carry no sense of up), turned from the files' Y-up to Blender's Z-up.
        normalized = ((mesh.vertices - frame.center) * frame.scale)[:, [0, 2, 1]] * [1, -1, 1]
        simplified = api.simplify(normalized, mesh.faces, args.vertices)
        sphere, report = api.parameterize(mesh.vertices, mesh.faces)
        x = 2.4 * column
        add_object(f"{name} ({len(mesh.vertices)} vertices)", normalized, mesh.faces, (x, 0, 3.6), colors[column])
        add_object(f"{name} simplified ({len(simplified.vertices)} vertices)", simplified.vertices, simplified.faces,
                   (x, 0, 1.2), colors[column])
        add_object(f"{name} sphere map", sphere, mesh.faces, (x, 0, -1.2), colors[column])
        meshes.append(mesh)
        maps.append(sphere)
        print(f"demo: {name}: {len(mesh.vertices)} vertices -> {len(simplified.vertices)}, "
              f"{len(simplified.collapses)} recorded collapses; sphere map {report['route']}, "
              f"{report['flipped_faces']} flipped faces, AD {report['distortion']['AD']:.3f}")
    if args.pairs and len(meshes) == 2:
        pairs = api.as_pairs(json.loads(pathlib.Path(args.pairs).read_text())["pairs"])
        aligned = api.align_features(maps[0], meshes[0].faces, maps[1], meshes[1].faces, pairs)
        for column, key in enumerate(("source", "target")):
            add_object(f"{pathlib.Path(args.meshes[column]).stem} aligned map", aligned[key], meshes[column].faces,
                       (2.4 * column, 0, -3.6), colors[column])
            for s, t, label in pairs:
                point = aligned[key][s if key == "source" else t]
                bpy.ops.mesh.primitive_uv_sphere_add(radius=0.05, location=(2.4 * column + point[0], point[1],
                                                                            -3.6 + point[2]))
                bpy.context.active_object.name = f"pair {label}"
                bpy.context.active_object.color = (0.9, 0.1, 0.1, 1.0)
        print(f"demo: aligned {len(pairs)} pairs, landmark gap {aligned['landmark_gap']:.1e}, "
              f"worst f_ss {aligned['source_warp']['fss_min']:.3f} / {aligned['target_warp']['fss_min']:.3f}")

    camera_data = bpy.data.cameras.new("camera")
    camera_data.type = "ORTHO"
    camera_data.ortho_scale = 10.0
    camera = bpy.data.objects.new("camera", camera_data)
    camera.location = (1.2 * (len(args.meshes) - 1), -10, 0)
    camera.rotation_euler = (1.5708, 0, 0)
    scene.collection.objects.link(camera)
    scene.camera = camera

    scene.render.engine = "BLENDER_WORKBENCH"
    scene.display.shading.light = "STUDIO"
    scene.display.shading.color_type = "OBJECT"
    scene.display.shading.show_cavity = True
    scene.render.resolution_x = 640
    scene.render.resolution_y = 1280
    scene.render.filepath = str(out / "demo.png")
    bpy.ops.wm.save_as_mainfile(filepath=str(out / "demo.blend"))
    bpy.ops.render.render(write_still=True)


main()
