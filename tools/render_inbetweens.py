"""Render the in-betweens meshmorph_bench_interpolate writes (MESHMORPH_BENCH_FRAMES=DIR) side by side.

    blender --background --factory-startup --python tools/render_inbetweens.py -- FOLDER OUT.png [--view AXIS] [--up AXIS]

FOLDER holds {linear,arap}_{0.00,0.25,0.50,0.75,1.00}.obj of one pair. The picture has the linear blend on
top and ARAP below, t = 0, .25, .5, .75, 1 from left to right, every frame in the same orthographic camera
at the same scale, so that a frame that shrinks or swells shows as such. AXIS is x, y, z, -x, -y or -z in
the meshes' own coordinates (--border X0 X1 Y0 Y1 renders a part at twice the resolution): --view is the direction the camera looks along (by default the source's
thinnest extent, a side view of an animal), --up what points up in the picture (by default the axis of
middle extent).
"""

import argparse
import sys
from pathlib import Path

import bpy
from mathutils import Matrix, Vector

TIMES = ("0.00", "0.25", "0.50", "0.75", "1.00")
METHODS = ("linear", "arap")


def read_obj(path):
    """Vertices and triangles of an OBJ with 'v' and 'f' lines (the bench's own writer)."""
    vertices, faces = [], []
    for line in Path(path).read_text().splitlines():
        words = line.split()
        if not words:
            continue
        if words[0] == "v":
            vertices.append(tuple(float(w) for w in words[1:4]))
        elif words[0] == "f":
            faces.append(tuple(int(w.split("/")[0]) - 1 for w in words[1:]))
    return vertices, faces


def axis_vector(name):
    sign = -1.0 if name.startswith("-") else 1.0
    v = Vector((0.0, 0.0, 0.0))
    v["xyz".index(name[-1])] = sign
    return v


def picture_frame(vertices, view, up):
    """The rotation taking the meshes' coordinates to Blender's, the camera looking along +Y, up +Z."""
    extent = [max(v[k] for v in vertices) - min(v[k] for v in vertices) for k in range(3)]
    order = ["xyz"[k] for k in sorted(range(3), key=lambda k: extent[k])]
    view = view or order[0]
    up = up or next(a for a in order if a != view[-1])
    forward, upward = axis_vector(view), axis_vector(up)
    right = forward.cross(upward)  # camera right when looking along forward with upward up
    rows = Matrix((right, forward, upward))  # mesh coordinates -> (x right, y into the picture, z up)
    return rows, view, up


def add_mesh(name, vertices, faces, rotation, offset, material):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([rotation @ Vector(v) + offset for v in vertices], [], faces)
    mesh.update()
    obj = bpy.data.objects.new(name, mesh)
    obj.data.materials.append(material)
    bpy.context.collection.objects.link(obj)
    return obj


def add_label(text, location, size, material):
    curve = bpy.data.curves.new(text, type="FONT")
    curve.body = text
    curve.size = size
    curve.align_x = "CENTER"
    obj = bpy.data.objects.new(text, curve)
    obj.data.materials.append(material)
    obj.location = location
    obj.rotation_euler = (1.5708, 0, 0)  # face the camera, which looks along +Y
    bpy.context.collection.objects.link(obj)


def main(argv):
    parser = argparse.ArgumentParser(prog="render_inbetweens.py")
    parser.add_argument("folder")
    parser.add_argument("out")
    parser.add_argument("--view", choices=["x", "y", "z", "-x", "-y", "-z"])
    parser.add_argument("--up", choices=["x", "y", "z", "-x", "-y", "-z"])
    parser.add_argument("--title", default=None)
    parser.add_argument("--border", nargs=4, type=float, metavar=("X0", "X1", "Y0", "Y1"),
                        help="render only this part of the picture (fractions, y up), at the same scale")
    args = parser.parse_args(argv)

    bpy.ops.wm.read_homefile(use_empty=True)
    frames = {(m, t): read_obj(Path(args.folder) / f"{m}_{t}.obj") for m in METHODS for t in TIMES}
    source = frames[("linear", "0.00")][0]
    rotation, view, up = picture_frame(source, args.view, args.up)

    # Every frame in the same box size: the largest extent over all frames, so the spacing never overlaps.
    def extents(vertices):
        turned = [rotation @ Vector(v) for v in vertices]
        return [max(p[k] for p in turned) - min(p[k] for p in turned) for k in range(3)]

    width = max(extents(v)[0] for v, _ in frames.values())
    height = max(extents(v)[2] for v, _ in frames.values())
    step_x, step_z = 1.15 * width, 1.3 * height
    ink = bpy.data.materials.new("ink")
    ink.diffuse_color = (0.0, 0.0, 0.0, 1.0)
    colours = {"linear": (0.85, 0.55, 0.35, 1.0), "arap": (0.45, 0.65, 0.9, 1.0)}
    for row, method in enumerate(METHODS):
        material = bpy.data.materials.new(method)
        material.diffuse_color = colours[method]
        for column, t in enumerate(TIMES):
            vertices, faces = frames[(method, t)]
            turned = [rotation @ Vector(v) for v in vertices]
            centre = sum(turned, Vector()) / len(turned)
            # Each frame on its own grid cell by its vertex centroid, so a drift would not show; it is
            # measured by the bench instead.
            offset = Vector((column * step_x, 0, -row * step_z)) - centre
            add_mesh(f"{method}_{t}", vertices, faces, rotation, offset, material)
            if row == 0:
                add_label(f"t = {float(t):g}", (column * step_x, 0, 0.5 * step_z + 0.05 * height), 0.12 * height, ink)
        add_label(method, (-0.8 * step_x, 0, -row * step_z), 0.16 * height, ink)
    if args.title:
        add_label(args.title, (2 * step_x, 0, 0.8 * step_z), 0.14 * height, ink)

    camera_data = bpy.data.cameras.new("camera")
    camera_data.type = "ORTHO"
    # The picture spans the labels' column at -0.8 step to the last frame, and the title to the ARAP row.
    total_width, total_height = 5.9 * step_x, 2.5 * step_z
    aspect = total_width / total_height
    camera_data.ortho_scale = total_width
    camera = bpy.data.objects.new("camera", camera_data)
    camera.location = (1.55 * step_x, -10 * (width + height), -0.3 * step_z)
    camera.rotation_euler = (1.5708, 0, 0)
    bpy.context.collection.objects.link(camera)
    camera_data.clip_end = 100 * (width + height)
    scene = bpy.context.scene
    scene.camera = camera
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.display.shading.light = "STUDIO"
    scene.display.shading.color_type = "MATERIAL"
    scene.display.shading.show_cavity = True
    scene.render.resolution_x = 2400
    scene.render.resolution_y = int(2400 / aspect)
    scene.view_settings.view_transform = "Standard"  # so the white world prints white
    scene.render.film_transparent = False
    scene.world = bpy.data.worlds.new("world")
    scene.world.color = (1, 1, 1)
    if args.border:  # a close look at one part without a camera of its own
        scene.render.use_border = scene.render.use_crop_to_border = True
        (scene.render.border_min_x, scene.render.border_max_x,
         scene.render.border_min_y, scene.render.border_max_y) = args.border
        scene.render.resolution_percentage = 200
    scene.render.filepath = str(Path(args.out).resolve())
    bpy.ops.render.render(write_still=True)
    print(f"render_inbetweens: wrote {args.out} (view {view}, up {up})")


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])
