"""UVs, colours, materials and shading carried onto the baked result (issue 13, part 2).

A UV sphere morphs into a subdivided cube, both UV-unwrapped by Smart UV Project and each given an
image-texture material (a checker and a colour grid, generated in the test). Rendered with Workbench
(Texture colour, flat light, so only the texture shows) under one camera, the result at t = 0 must
look like the sphere and at t = 1 like the cube: the mean absolute difference of the RGB values over
the pixels either render covers stays under MAX_MEAN_DIFFERENCE, which the same render with the
result's UV maps removed must exceed. No result face may stretch across a UV seam: its UV edges,
per unit of 3D edge, stay within twice the densest input face's (a face smeared across the atlas
reaches a good part of the 0-1 square); the corners' own faces taken naively do break that bound,
so the check bites. Inputs without UVs or materials give none, flat shading is kept, colour
attributes follow their corners, and each face takes the materials of the input faces under it.
"""

import os
import sys
import tempfile

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import support  # noqa: E402  (needs the path above)

import meshmorph  # noqa: E402
from meshmorph import bake, materials  # noqa: E402

RESOLUTION = 160
# Mean absolute RGB difference (0-1 scale, premultiplied by alpha) over the covered pixels. Measured
# in Blender 3.4 and 4.3: 0.009-0.017 at t = 0 (the metamesh is within 0.45 % of the source, so
# silhouette and checker edges move by about a pixel, and a metamesh edge interpolates the UVs
# linearly across input faces) and 0.000-0.002 at t = 1 (the thesis metamesh splits the target's own
# faces); the same renders without the UV maps (the texture's colour at one point) are 0.32-0.36 away.
# 0.06 is more than three times the worst match and less than a fifth of the control.
MAX_MEAN_DIFFERENCE = 0.06


def smart_unwrap(obj):
    support.select_only(obj)
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    bpy.ops.uv.smart_project(island_margin=0.02)
    bpy.ops.object.mode_set(mode="OBJECT")


def textured_material(name, pattern):
    image = bpy.data.images.new(f"{name} image", 512, 512)
    image.generated_type = pattern
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    nodes = material.node_tree.nodes
    texture = nodes.new("ShaderNodeTexImage")
    texture.image = image
    material.node_tree.links.new(texture.outputs["Color"], nodes["Principled BSDF"].inputs["Base Color"])
    nodes.active = texture
    return material


def sphere_and_cube(uv=True, textured=True):
    bpy.ops.mesh.primitive_uv_sphere_add(segments=32, ring_count=16, radius=1.0)
    sphere = bpy.context.active_object
    bpy.ops.mesh.primitive_cube_add(size=1.6)
    cube = bpy.context.active_object
    support.select_only(cube)
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    bpy.ops.mesh.subdivide(number_cuts=8)
    bpy.ops.object.mode_set(mode="OBJECT")
    for obj in (sphere, cube):
        while obj.data.uv_layers:
            obj.data.uv_layers.remove(obj.data.uv_layers[0])
        if uv:
            obj.data.uv_layers.new(name="UVMap")
            smart_unwrap(obj)
    if textured:
        sphere.data.materials.append(textured_material("checker", "UV_GRID"))
        cube.data.materials.append(textured_material("grid", "COLOR_GRID"))
    # Pairs: the vertices farthest along four directions, on both.
    pairs = []
    for k, direction in enumerate(((1, 0, 0), (0, 1, 0), (0, 0, 1), (-1, -1, -1))):
        picked = [int(np.argmax(_positions(obj) @ np.array(direction, float))) for obj in (sphere, cube)]
        pairs.append((picked[0], picked[1], f"pair {k}"))
    settings = bpy.context.scene.meshmorph
    settings.source, settings.space, settings.frame_start, settings.frame_end = sphere, "WORLD", 1, 11
    sphere.meshmorph.target = cube
    for s, t, name in pairs:
        item = sphere.meshmorph.pairs.add()
        item.source_vertex, item.target_vertex, item.name = s, t, name
    return sphere, cube


def _positions(obj):
    co = np.empty(len(obj.data.vertices) * 3)
    obj.data.vertices.foreach_get("co", co)
    return co.reshape(-1, 3)


def _camera():
    scene = bpy.context.scene
    camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    scene.collection.objects.link(camera)
    camera.location = (2.6, -3.4, 2.2)
    direction = -np.array(camera.location)
    camera.rotation_mode = "QUATERNION"
    from mathutils import Vector

    camera.rotation_quaternion = Vector(direction).to_track_quat("-Z", "Y")
    scene.camera = camera
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.display.shading.color_type = "TEXTURE"
    scene.display.shading.light = "FLAT"
    scene.render.film_transparent = True
    scene.render.resolution_x = scene.render.resolution_y = RESOLUTION
    scene.render.resolution_percentage = 100


def render(shown):
    """RGBA pixels (N, 4) of a Workbench render showing only `shown`."""
    scene = bpy.context.scene
    for obj in scene.objects:
        if obj.type == "MESH":
            obj.hide_render = obj != shown
    with tempfile.TemporaryDirectory() as folder:
        scene.render.filepath = os.path.join(folder, "render.png")
        bpy.ops.render.render(write_still=True)
        image = bpy.data.images.load(scene.render.filepath)
        pixels = np.array(image.pixels[:]).reshape(-1, 4)
        bpy.data.images.remove(image)
    return pixels


def mean_difference(a, b):
    covered = (a[:, 3] > 0.5) | (b[:, 3] > 0.5)
    # Premultiplied, so a pixel one render covers and the other does not counts its full colour.
    pa, pb = a[covered, :3] * a[covered, 3:], b[covered, :3] * b[covered, 3:]
    return float(np.abs(pa - pb).mean()), int(covered.sum())


def show_side(obj, side):
    """The result's UV map and image node that Workbench shows: the source's or the target's."""
    label = "Source" if side == "source" else "Target"
    layer = next(layer for layer in obj.data.uv_layers if layer.name.startswith(f"{label} UV "))
    obj.data.uv_layers.active = layer
    layer.active_render = True
    material = obj.data.materials[0]
    material.node_tree.nodes.active = material.node_tree.nodes[material["meshmorph_texture_nodes"][side][0]]


def uv_stretch(uv, positions, faces):
    """Per face: its longest UV edge over its longest 3D edge."""
    t = uv.reshape(-1, 3, 2)
    p = positions[faces]
    uv_edge = np.linalg.norm(t - np.roll(t, 1, axis=1), axis=2).max(axis=1)
    edge = np.linalg.norm(p - np.roll(p, 1, axis=1), axis=2).max(axis=1)
    return uv_edge / np.maximum(edge, 1e-12)


def test_textured_morph_renders_like_its_inputs_at_both_ends():
    check_textured_bake("THESIS")


def test_textured_morph_by_the_common_method_too():
    # Both inputs have fewer than 500 vertices, so the common method subdivides them first: the
    # located points come back through the subdivision.
    check_textured_bake("COMMON")


def check_textured_bake(method):
    sphere, cube = sphere_and_cube()
    bpy.context.scene.meshmorph.method = method
    obj, job, result = bake.bake(bpy.context)
    print("\n".join(text for _, text in job.messages))
    carried = result["report"]["carried"]
    assert carried["uv_maps"] == ["Source UV UVMap", "Target UV UVMap"], carried
    assert len(obj.data.materials) == 1 and carried["materials"] == ["checker to grid morph"], carried
    assert "carried UV maps Source UV UVMap, Target UV UVMap; materials checker to grid morph" in job.messages[-1][1], \
        job.messages
    # The inputs are flat shaded, and so is the result.
    smooth = np.empty(len(obj.data.polygons), dtype=bool)
    obj.data.polygons.foreach_get("use_smooth", smooth)
    assert not smooth.any()
    # The mix: the morph property, read by an Object attribute node, drives a Mix Shader into the output.
    tree = obj.data.materials[0].node_tree
    mix = next(n for n in tree.nodes if n.bl_idname == "ShaderNodeMixShader")
    fac = mix.inputs["Fac"].links[0].from_node
    assert fac.bl_idname == "ShaderNodeAttribute" and fac.attribute_type == "OBJECT" \
        and fac.attribute_name == materials.MORPH_ATTRIBUTE
    assert mix.inputs[1].is_linked and mix.inputs[2].is_linked
    uv_nodes = sorted(n.uv_map for n in tree.nodes if n.bl_idname == "ShaderNodeUVMap")
    assert uv_nodes == ["Source UV UVMap", "Target UV UVMap"], uv_nodes
    assert sphere.data.materials[0].node_tree.nodes.get("UV Map") is None  # the inputs' own are untouched

    _camera()
    scene = bpy.context.scene
    figures = {}
    for side, frame, shown_input in (("source", 1, sphere), ("target", 11, cube)):
        scene.frame_set(frame)
        reference = render(shown_input)
        show_side(obj, side)
        baked = render(obj)
        figures[side] = mean_difference(reference, baked)
        # The negative control: the same render without the UV maps.
        bare = obj.copy()
        bare.data = obj.data.copy()
        scene.collection.objects.link(bare)
        while bare.data.uv_layers:
            bare.data.uv_layers.remove(bare.data.uv_layers[0])
        figures[f"{side} without UVs"] = mean_difference(reference, render(bare))
        bpy.data.objects.remove(bare)
    for name, (difference, pixels) in figures.items():
        print(f"materials ({method.lower()}): {name}: mean absolute difference {difference:.5f} over {pixels} "
              f"pixels (threshold {MAX_MEAN_DIFFERENCE})")
    for side in ("source", "target"):
        assert figures[side][0] < MAX_MEAN_DIFFERENCE, figures
        assert figures[f"{side} without UVs"][0] > MAX_MEAN_DIFFERENCE, figures

    # No face across a UV seam: UV edge per 3D edge within twice the input's largest.
    faces = result["faces"]
    for side, label, shape, surface, (vertices, input_faces) in (
            ("source", "Source", result["source"], job.surfaces["source"], (job.source_vertices, job.source_faces)),
            ("target", "Target", result["target"], job.surfaces["target"], (job.target_vertices, job.target_faces))):
        layer = obj.data.uv_layers[f"{label} UV UVMap"]
        uv = np.empty(len(obj.data.loops) * 2)
        layer.data.foreach_get("uv", uv)
        bound = 2 * uv_stretch(surface.uv_maps[0].values, vertices, input_faces).max()
        stretch = uv_stretch(uv, shape, faces)
        # The naive transfer: each corner in its own input face, whatever chart that is.
        on = result[f"on_{side}"]
        corner_uv = surface.uv_maps[0].values.reshape(-1, 3, 2)[on["face"]]
        naive_uv = np.einsum("nk,nkd->nd", on["bary"], corner_uv)[faces.ravel()]
        naive = uv_stretch(naive_uv, shape, faces)
        print(f"materials ({method.lower()}): {side}: {len(faces)} faces, largest UV stretch {stretch.max():.3f} (bound {bound:.3f}); "
              f"naive transfer: {int((naive > bound).sum())} faces over it, largest {naive.max():.3f}")
        assert stretch.max() <= bound, (side, stretch.max(), bound)
        assert (naive > bound).sum() > 0  # the bound does catch smeared faces


def test_inputs_without_uvs_or_materials_give_none():
    sphere, cube = sphere_and_cube(uv=False, textured=False)
    obj, job, result = bake.bake(bpy.context)
    assert len(obj.data.uv_layers) == 0 and len(obj.data.materials) == 0
    assert result["report"]["carried"]["uv_maps"] == [] and result["report"]["carried"]["materials"] == []
    assert job.messages[-1][1].endswith(f"({sphere.name} and {cube.name}: no UV maps, colours or materials)"), \
        job.messages


def test_colour_attributes_are_carried_per_side():
    sphere, cube = sphere_and_cube(uv=False, textured=False)
    colour = sphere.data.color_attributes.new(name="Paint", type="FLOAT_COLOR", domain="POINT")
    height = _positions(sphere)[:, 2]
    rgba = np.column_stack([(height + 1) / 2, np.zeros_like(height), 1 - (height + 1) / 2, np.ones_like(height)])
    colour.data.foreach_set("color", rgba.ravel())
    obj, job, result = bake.bake(bpy.context)
    assert result["report"]["carried"]["colours"] == ["Source Paint"], result["report"]["carried"]
    carried = obj.data.color_attributes["Source Paint"]
    assert carried.domain == "CORNER"
    values = np.empty(len(carried.data) * 4)
    carried.data.foreach_get("color", values)
    values = values.reshape(-1, 4)
    # Red follows the height of each corner at t = 0 (linear in z, so exact up to float32).
    z = result["source"][result["faces"].ravel(), 2]
    error = np.abs(values[:, 0] - (z + 1) / 2)
    print(f"materials: colour carried with largest error {error.max():.1e}")
    assert error.max() < 1e-3


def test_each_face_takes_the_materials_under_it():
    sphere, cube = sphere_and_cube(uv=False, textured=False)
    red, blue, green = (textured_material(name, "BLANK") for name in ("red", "blue", "green"))
    sphere.data.materials.append(red)
    sphere.data.materials.append(blue)
    cube.data.materials.append(green)
    centres = np.array([p.center for p in sphere.data.polygons])
    sphere.data.polygons.foreach_set("material_index", (centres[:, 2] > 0).astype(np.int32))  # blue on top
    obj, job, result = bake.bake(bpy.context)
    assert [m.name for m in obj.data.materials] == ["red to green morph", "blue to green morph"] \
        or [m.name for m in obj.data.materials] == ["blue to green morph", "red to green morph"], obj.data.materials[:]
    index = np.empty(len(obj.data.polygons), dtype=np.int32)
    obj.data.polygons.foreach_get("material_index", index)
    height = result["source"][result["faces"]].mean(axis=1)[:, 2]
    names = np.array([obj.data.materials[i].name for i in index])
    # Faces across the equator take either; all others the one under them.
    top, bottom = height > 0.05, height < -0.05
    assert (names[top] == "blue to green morph").all() and (names[bottom] == "red to green morph").all(), \
        ((names[top] != "blue to green morph").sum(), (names[bottom] != "red to green morph").sum())
    assert [m.name for m in sphere.data.materials] == ["red", "blue"]  # the inputs keep theirs


meshmorph.register()
try:
    support.run_tests(dict(globals()))
finally:
    meshmorph.unregister()
