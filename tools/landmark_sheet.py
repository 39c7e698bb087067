"""Contact sheet of landmark picks: each mesh from six axis views with its landmarks marked.

Run inside Blender (Workbench, works headless):

    blender --background --factory-startup --python tools/landmark_sheet.py -- \
        examples/pairs/cow_triceratops.json --meshes .cache/meshes --out /tmp/cow_triceratops.png

    blender --background --factory-startup --python tools/landmark_sheet.py -- \
        --mesh .cache/meshes/cow.off --indices 1156,2334 --out /tmp/cow.png

With a pairs file the sheet has two rows (source on top, target below); pair k is drawn on both meshes as a
sphere of the same colour with the number k beside it, so a swapped or misplaced pick shows as a number in
different places on the two rows. The legend (number, colour, name, vertex indices) is printed to stdout.
Views, left to right: +X, -X, +Y, -Y, +Z, -Z (or those given by --views +Y,-Y) (the camera looks from that side of the mesh along the axis,
in the mesh's own coordinates). Markers on the far side of a view are hidden by the mesh; each landmark
is visible in at least one view of a closed surface.
"""

import json
import math
import os
import sys

import bpy
import numpy as np
from mathutils import Vector

PALETTE = [
    (0.90, 0.10, 0.10), (0.10, 0.60, 0.10), (0.10, 0.30, 0.95), (0.95, 0.75, 0.05), (0.80, 0.10, 0.80),
    (0.05, 0.80, 0.85), (1.00, 0.50, 0.00), (0.50, 0.25, 0.05), (0.55, 0.55, 0.55), (0.00, 0.00, 0.40),
    (0.60, 1.00, 0.30), (1.00, 0.60, 0.75), (0.40, 0.00, 0.00), (0.00, 0.40, 0.20), (0.70, 0.70, 1.00),
]
VIEW_NAMES = {"+X": (1, 0, 0), "-X": (-1, 0, 0), "+Y": (0, 1, 0), "-Y": (0, -1, 0), "+Z": (0, 0, 1), "-Z": (0, 0, -1)}
VIEWS = list(VIEW_NAMES.values())
TILE = int(os.environ.get("LANDMARK_SHEET_TILE", "420"))  # pixels per view


def read_mesh(path):
    """Vertices and faces of an OFF (with or without colours) or OBJ file, in file order."""
    if path.lower().endswith(".obj"):
        V, F = [], []
        for line in open(path):
            t = line.split()
            if t and t[0] == "v":
                V.append([float(x) for x in t[1:4]])
            elif t and t[0] == "f":
                F.append([int(x.split("/")[0]) - 1 for x in t[1:]])
        return np.array(V), F
    rows = [line.split("#")[0].split() for line in open(path)]
    rows = [r for r in rows if r]
    head = rows[0]
    if head[0].upper().endswith("OFF"):
        rows = ([head[1:]] if len(head) > 1 else []) + rows[1:]
    nv, nf = int(rows[0][0]), int(rows[0][1])
    V = np.array([[float(x) for x in r[:3]] for r in rows[1:1 + nv]])
    F = [[int(x) for x in r[1:1 + int(r[0])]] for r in rows[1 + nv:1 + nv + nf]]
    return V, F


def material(name, rgb):
    mat = bpy.data.materials.new(name)
    mat.diffuse_color = (*rgb, 1.0)
    return mat


def build_scene(V, F, indices):
    """The mesh centred at the origin and scaled to radius 1; returns (text objects, marker radius)."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    c = (V.min(0) + V.max(0)) / 2
    s = np.linalg.norm(V.max(0) - V.min(0)) / 2
    P = (V - c) / s
    me = bpy.data.meshes.new("mesh")
    me.from_pydata(P.tolist(), [], F)
    me.update()
    ob = bpy.data.objects.new("mesh", me)
    ob.color = (0.85, 0.85, 0.80, 1.0)
    bpy.context.scene.collection.objects.link(ob)
    r = 0.025
    texts = []
    for k, vi in enumerate(indices):
        rgb = PALETTE[k % len(PALETTE)]
        bpy.ops.mesh.primitive_uv_sphere_add(radius=r, location=P[vi].tolist(), segments=16, ring_count=8)
        sp = bpy.context.active_object
        sp.color = (*rgb, 1.0)
        cu = bpy.data.curves.new(f"t{k}", type="FONT")
        cu.body = str(k)
        cu.size = 0.09
        cu.align_x = "CENTER"
        tx = bpy.data.objects.new(f"t{k}", cu)
        tx.color = (*rgb, 1.0)
        bpy.context.scene.collection.objects.link(tx)
        texts.append((tx, Vector(P[vi].tolist())))
    return texts


def render_views(texts, prefix):
    scene = bpy.context.scene
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.display.shading.light = "STUDIO"
    scene.display.shading.color_type = "OBJECT"
    scene.display.shading.show_cavity = False
    scene.render.resolution_x = scene.render.resolution_y = TILE
    scene.render.film_transparent = False
    scene.world = bpy.data.worlds.new("w")
    scene.world.color = (1, 1, 1)
    cam_data = bpy.data.cameras.new("cam")
    cam_data.type = "ORTHO"
    cam_data.ortho_scale = 2.2
    cam = bpy.data.objects.new("cam", cam_data)
    scene.collection.objects.link(cam)
    scene.camera = cam
    files = []
    for i, d in enumerate(VIEWS):
        dv = Vector(d)
        cam.location = dv * 5
        up = Vector((0, 0, 1)) if abs(d[2]) == 0 else Vector((0, 1, 0))
        cam.rotation_euler = (-dv).to_track_quat("-Z", "Y" if up.y else "Z").to_euler()
        if abs(d[2]) == 0:
            cam.rotation_euler = (-dv).to_track_quat("-Z", "Y").to_euler()
        for tx, p in texts:
            # beside the marker, towards the camera, turned to face it
            tx.location = p + dv * 0.08 + cam.rotation_euler.to_matrix() @ Vector((0.05, 0.05, 0))
            tx.rotation_euler = cam.rotation_euler
        scene.render.filepath = f"{prefix}_{i}.png"
        bpy.ops.render.render(write_still=True)
        files.append(scene.render.filepath)
    return files


def tiles(files):
    imgs = []
    for f in files:
        im = bpy.data.images.load(f)
        a = np.array(im.pixels[:], dtype=np.float32).reshape(TILE, TILE, 4)
        a[:2, :, :3] = 0.3  # a thin line between views
        a[:, :2, :3] = 0.3
        imgs.append(a)
        os.remove(f)
    return np.concatenate(imgs, axis=1)


def save(rows, out):
    a = np.concatenate(rows[::-1], axis=0)  # Blender's pixel rows start at the bottom
    h, w = a.shape[:2]
    im = bpy.data.images.new("sheet", w, h, alpha=True)
    im.pixels = a.ravel()
    im.filepath_raw = out
    im.file_format = "PNG"
    im.save()


def main(argv):
    args = argv[argv.index("--") + 1:] if "--" in argv else []
    out = args[args.index("--out") + 1]
    if "--views" in args:  # a subset, e.g. --views +Y,-Y (bigger pictures with LANDMARK_SHEET_TILE=800)
        VIEWS[:] = [VIEW_NAMES[v] for v in args[args.index("--views") + 1].split(",")]
    sets = []  # (mesh path, indices, names)
    if "--mesh" in args:
        idx = [int(x) for x in args[args.index("--indices") + 1].split(",")]
        sets.append((args[args.index("--mesh") + 1], idx, [str(i) for i in idx]))
    else:
        pairs_path = args[0]
        mesh_dir = args[args.index("--meshes") + 1] if "--meshes" in args else os.path.dirname(pairs_path)
        spec = json.load(open(pairs_path))
        names = [p.get("name", "") for p in spec["pairs"]]
        for side in ("source", "target"):
            sets.append((os.path.join(mesh_dir, spec[side]), [p[side] for p in spec["pairs"]], names))
    rows = []
    for mesh_path, idx, names in sets:
        V, F = read_mesh(mesh_path)
        print(f"{os.path.basename(mesh_path)}: {len(V)} vertices")
        for k, (vi, nm) in enumerate(zip(idx, names)):
            print(f"  {k:2d} {PALETTE[k % len(PALETTE)]} v{vi} {nm}  at {np.round(V[vi], 3).tolist()}")
        texts = build_scene(V, F, idx)
        rows.append(tiles(render_views(texts, out + ".tmp")))
    save(rows, out)
    print("wrote", out)


main(sys.argv)
