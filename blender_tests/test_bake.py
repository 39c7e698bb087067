"""Baking in Debian's Blender: cow into triceratops from the shipped pairs makes one result object with
keyframed shape keys, never touches the inputs, replaces itself when baked again, honours world and
object space; every bad input is an ERROR report with nothing created; a cancel creates nothing; the
saved .blend plays and renders in a second Blender without the add-on and with auto-run off."""

import hashlib
import json
import os
import pathlib
import subprocess
import sys
import tempfile

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import support  # noqa: E402  (needs the path above)

import meshmorph  # noqa: E402
from meshmorph import api, bake, bake_result  # noqa: E402

EXAMPLE = pathlib.Path(__file__).resolve().parents[1] / "examples" / "cow_triceratops.json"
PAIRS = json.loads(EXAMPLE.read_text())["pairs"]


def mesh_object(name, vertices, faces):
    data = bpy.data.meshes.new(name)
    data.from_pydata(np.asarray(vertices).tolist(), [], [list(map(int, face)) for face in faces])
    data.validate()
    obj = bpy.data.objects.new(name, data)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def load(name):
    mesh = api.read_mesh(support.DATA_DIR / f"{name}.off")
    return mesh_object(name, mesh.vertices, mesh.faces)


def set_up(source, target, pairs, frame_start=1, frame_end=61, space="WORLD"):
    settings = bpy.context.scene.meshmorph
    settings.source = source
    settings.frame_start, settings.frame_end, settings.space = frame_start, frame_end, space
    source.meshmorph.target = target
    source.meshmorph.pairs.clear()
    for pair in pairs:
        if isinstance(pair, dict):
            pair = (pair["source"], pair["target"], pair["name"])
        item = source.meshmorph.pairs.add()
        item.source_vertex, item.target_vertex, item.name = pair[0], pair[1], (list(pair) + [""])[2]


def cow_and_triceratops(**settings):
    cow, triceratops = load("cow"), load("triceratops")
    set_up(cow, triceratops, PAIRS, **settings)
    return cow, triceratops


def coordinates(mesh_or_key_block):
    array = np.empty(len(mesh_or_key_block.data if hasattr(mesh_or_key_block, "relative_key")
                         else mesh_or_key_block.vertices) * 3, dtype=np.float32)
    (mesh_or_key_block.data if hasattr(mesh_or_key_block, "relative_key")
     else mesh_or_key_block.vertices).foreach_get("co", array)
    return array.reshape(-1, 3)


def fingerprint(obj):
    """What baking must never change on an input object."""
    return (hashlib.sha1(coordinates(obj.data).tobytes()).hexdigest(), obj.data.shape_keys is None,
            [(m.name, m.type, m.show_viewport) for m in obj.modifiers], tuple(map(tuple, obj.matrix_world)),
            len(obj.data.materials), obj.animation_data is None)


def results():
    return [obj for obj in bpy.data.objects if obj.meshmorph.role == "RESULT"]


def counts():
    return len(bpy.data.objects), len(bpy.data.meshes), len(bpy.data.actions), len(bpy.data.shape_keys)


def bake_op():
    """The operator as a script calls it: ERROR reports arrive as RuntimeError."""
    return bpy.ops.meshmorph.bake()


def expect_error(*words):
    """Runs the bake operator, expects an ERROR report holding every word and nothing created."""
    before = counts()
    try:
        outcome = bake_op()
    except RuntimeError as error:
        message = str(error)
        assert all(word in message for word in words), (words, message)
        assert "Traceback" not in message, message
    else:
        raise AssertionError(f"expected an error with {words}, got {outcome}")
    assert counts() == before, (counts(), before)
    assert not results()
    return message


def test_bake_cow_into_triceratops():
    cow, triceratops = cow_and_triceratops()
    # The plain linear bake, Basis and Target alone; the in-betweens are test_bake_in_betweens.py's.
    bpy.context.scene.meshmorph.in_betweens = 0
    inputs = fingerprint(cow), fingerprint(triceratops)
    obj, job, result = bake.bake(bpy.context)
    assert results() == [obj]
    assert obj.name == "cow to triceratops morph", obj.name
    report = result["report"]
    assert len(obj.data.vertices) == report["metamesh"]["vertices"] == len(result["source"])
    assert len(obj.data.polygons) == report["metamesh"]["faces"]
    keys = obj.data.shape_keys.key_blocks
    assert [k.name for k in keys] == ["Basis", "Target"]
    assert np.allclose(coordinates(keys["Basis"]), result["source"], atol=1e-5)
    assert np.allclose(coordinates(keys["Target"]), result["target"], atol=1e-5)
    assert np.allclose(coordinates(obj.data), result["source"], atol=1e-5)
    assert obj.meshmorph.made_from_source == cow and obj.meshmorph.made_from_target == triceratops
    assert len(obj.data.materials) == 0 and not any(p.use_smooth for p in obj.data.polygons)  # flat like the inputs
    assert obj.users_collection[0] == cow.users_collection[0]
    scene = bpy.context.scene
    for frame, expected in ((1, 0.0), (31, 0.5), (61, 1.0), (0, 0.0), (90, 1.0)):
        scene.frame_set(frame)
        assert abs(keys["Target"].value - expected) < 1e-6, (frame, keys["Target"].value)
        assert abs(obj[bake_result.CONTROL] - expected) < 1e-6
    scene.frame_set(16)
    assert 0.0 < keys["Target"].value < 0.5
    driver = obj.data.shape_keys.animation_data.drivers[0].driver
    assert driver.is_simple_expression and driver.is_valid
    assert (fingerprint(cow), fingerprint(triceratops)) == inputs


def test_operator_bakes_and_bakes_again_replacing_the_result():
    cow, triceratops = cow_and_triceratops()
    inputs = fingerprint(cow), fingerprint(triceratops)
    assert bake_op() == {"FINISHED"}
    first = results()
    assert len(first) == 1 and first[0].name == "cow to triceratops morph"
    before = counts()
    # A result of another pair and an object of the user's with a similar name stay.
    other = load("triceratops")
    other.name = "cow to triceratops morph copy"
    assert bake_op() == {"FINISHED"}
    assert len(results()) == 1 and results()[0].name == "cow to triceratops morph"
    assert counts() == (before[0] + 1, before[1] + 1, before[2], before[3]), (counts(), before)
    assert bpy.data.objects.get("cow to triceratops morph copy") == other
    # A copy of the result (Shift D copies its properties) and a renamed result are the user's now.
    copy = results()[0].copy()
    copy.data = copy.data.copy()
    bpy.context.scene.collection.objects.link(copy)
    assert bake_op() == {"FINISHED"}
    assert len(results()) == 2 and copy in results()
    renamed = next(obj for obj in results() if obj != copy)
    renamed.name = "my morph"
    assert bake_op() == {"FINISHED"}
    assert len(results()) == 3 and renamed in results() and copy in results()
    assert bpy.data.objects["cow to triceratops morph"].get(bake_result.BAKED_AS) == "cow to triceratops morph"
    assert (fingerprint(cow), fingerprint(triceratops)) == inputs


def test_world_and_object_space_on_moved_inputs():
    cow, triceratops = cow_and_triceratops()
    cow.location, cow.scale, cow.rotation_euler = (5.0, -2.0, 1.0), (2.0, 2.0, 2.0), (0.3, 0.0, 1.0)
    triceratops.location, triceratops.scale = (-4.0, 0.0, 0.0), (0.1, 0.1, 0.1)
    bpy.context.view_layer.update()
    inputs = fingerprint(cow), fingerprint(triceratops)

    def world(obj):
        M = np.array(obj.matrix_world)
        return coordinates(obj.data) @ M[:3, :3].T + M[:3, 3]

    def close_boxes(a, b):
        size = np.linalg.norm(b.max(0) - b.min(0))
        return np.abs(a.min(0) - b.min(0)).max() < 0.03 * size and np.abs(a.max(0) - b.max(0)).max() < 0.03 * size

    obj, _, _ = bake.bake(bpy.context)
    keys = obj.data.shape_keys.key_blocks
    assert np.allclose(np.array(obj.matrix_world), np.eye(4))
    assert close_boxes(coordinates(keys["Basis"]), world(cow))
    assert close_boxes(coordinates(keys["Target"]), world(triceratops))

    bpy.context.scene.meshmorph.space = "OBJECT"
    obj, _, _ = bake.bake(bpy.context)
    assert len(results()) == 1
    keys = obj.data.shape_keys.key_blocks
    assert np.allclose(np.array(obj.matrix_world), np.array(cow.matrix_world), atol=1e-6)
    assert close_boxes(coordinates(keys["Basis"]), coordinates(cow.data))
    assert close_boxes(coordinates(keys["Target"]), coordinates(triceratops.data))
    assert not close_boxes(coordinates(keys["Basis"]), world(cow))
    assert (fingerprint(cow), fingerprint(triceratops)) == inputs


def test_modifiers_applied_only_when_they_keep_the_vertices():
    cow, triceratops = cow_and_triceratops()
    displace = cow.modifiers.new("displace", "DISPLACE")
    displace.strength = 0.05  # moves vertices, keeps their indices
    inputs = fingerprint(cow)
    obj, job, _ = bake.bake(bpy.context)
    assert any("modifiers applied" in text for _, text in job.messages), job.messages
    base = coordinates(cow.data)
    assert not np.allclose(job.source_vertices, base, atol=1e-3)  # the displaced mesh was morphed

    cow.modifiers.new("subdivide", "SUBSURF")  # changes the vertex count: the base mesh is used
    obj, job, _ = bake.bake(bpy.context)
    assert any(level == "WARNING" and "vertex count" in text for level, text in job.messages), job.messages
    assert np.allclose(job.source_vertices, base, atol=1e-6)

    bpy.context.scene.meshmorph.use_modifiers = False
    _, job, _ = bake.bake(bpy.context)
    assert np.allclose(job.source_vertices, base, atol=1e-6) and not job.messages[:-1]
    assert fingerprint(cow)[:1] == inputs[:1] and len(cow.modifiers) == 2


def test_bad_settings_are_error_reports():
    cow, triceratops = cow_and_triceratops()
    settings = bpy.context.scene.meshmorph
    settings.source = None
    expect_error("no source object")
    settings.source = cow
    cow.meshmorph.target = None
    expect_error("cow", "no target object")
    cow.meshmorph.target = cow
    expect_error("cow", "the target is the source itself")
    cow.meshmorph.target = triceratops
    set_up(cow, triceratops, [])
    expect_error("cow", "no feature pairs")
    set_up(cow, triceratops, [(1156, 409, "snout"), (1156, 2148, "tail")])
    expect_error("cow", "snout and tail both use source vertex 1156")
    set_up(cow, triceratops, [(1156, 409, "snout"), (2334, 409, "tail")])
    expect_error("triceratops", "snout and tail both use target vertex 409")
    set_up(cow, triceratops, [(1156, 409, "snout"), (2904, 2148, "")])
    expect_error("cow", "pair 2 uses source vertex 2904, but the mesh has 2904 vertices")
    set_up(cow, triceratops, [(1156, 99999, "snout")])
    expect_error("triceratops", "target vertex 99999")
    set_up(cow, triceratops, PAIRS, frame_start=10, frame_end=10)
    expect_error("frame range")


def test_unsupported_meshes_are_error_reports():
    cow = load("cow")
    pairs = [(0, 0, "a"), (5, 7, "b")]

    bpy.ops.mesh.primitive_torus_add()
    torus = bpy.context.active_object
    set_up(cow, torus, pairs)
    expect_error("Torus: unsupported mesh", "genus 1")

    # A cube with a fin: one edge shared by three faces.
    cube = mesh_object("finned cube", [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1),
                                       (0, 1, 1), (2, 0, 0)],
                       [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7), (1, 8, 5)])
    set_up(cube, cow, pairs)
    settings = bpy.context.scene.meshmorph
    settings.repair = "NONE"  # the safe repairs split the fin off (test_repair.py); as it is, it is refused
    expect_error("finned cube: unsupported mesh")
    settings.repair = "SAFE"

    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=3)
    holes = bpy.context.active_object
    holes.name = "two holes"
    mesh = holes.data
    # Delete two faces far apart through bmesh on a copy of the data made here (the test's own object).
    import bmesh
    bm = bmesh.new()
    bm.from_mesh(mesh)
    bm.faces.ensure_lookup_table()
    far = max(bm.faces, key=lambda f: (f.calc_center_median() - bm.faces[0].calc_center_median()).length)
    bmesh.ops.delete(bm, geom=[bm.faces[0], far], context="FACES_ONLY")
    bm.to_mesh(mesh)
    bm.free()
    set_up(holes, cow, pairs)
    expect_error("two holes: unsupported mesh", "boundary")

    disk = load("mushroom")
    set_up(cow, disk, pairs)
    expect_error("cow", "sphere-like", "disk-like")


def test_cancel_creates_nothing():
    cow, triceratops = cow_and_triceratops()
    before = counts()
    stages_seen = []

    def cancel_in_the_middle(fraction, stage):
        stages_seen.append(stage)
        return fraction < 0.5

    try:
        bake.bake(bpy.context, progress=cancel_in_the_middle)
    except bake.BakeCancelled as error:
        assert "cancelled" in str(error) and "cow" in str(error)
    else:
        raise AssertionError("the bake was not cancelled")
    assert len(stages_seen) >= 2 and counts() == before and not results()

    # The operator's own path: a cancel is a warning and {'CANCELLED'}, nothing created.
    run = bake.run
    bake.run = lambda job, progress=None: run(job, lambda fraction, stage: False)
    try:
        assert bake_op() == {"CANCELLED"}
    finally:
        bake.run = run
    assert counts() == before and not results()


def test_unexpected_errors_are_reports_too():
    cow_and_triceratops()
    before = counts()
    run = bake.run

    def broken(job, progress=None):
        raise TypeError("morph(): incompatible function arguments")  # as from a stale compiled module

    bake.run = broken
    try:
        expect_error("cow: bake failed (TypeError: morph(): incompatible function arguments)")
    finally:
        bake.run = run
    assert counts() == before


FARM_CHECK = r"""
import sys, bpy, numpy as np
try:
    import meshmorph
except ImportError:
    pass
else:
    raise SystemExit("the add-on is importable in the farm check")
assert not bpy.context.preferences.filepaths.use_scripts_auto_execute or "-y" in sys.argv
obj = bpy.data.objects["cow to triceratops morph"]
keys = obj.data.shape_keys.key_blocks
basis = np.array([v.co for v in keys["Basis"].data]); target = np.array([v.co for v in keys["Target"].data])
scene = bpy.context.scene
for frame, expected in ((31, 0.5), (16, None), (61, 1.0)):
    scene.frame_set(frame)
    t = keys["Target"].value
    if expected is not None:
        assert abs(t - expected) < 1e-6, (frame, t)
    else:
        assert 0.0 < t < 0.5, t
    evaluated = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    mesh = evaluated.to_mesh()
    shown = np.array([v.co for v in mesh.vertices])
    evaluated.to_mesh_clear()
    wanted = (1 - t) * basis + t * target
    size = np.linalg.norm(wanted.max(0) - wanted.min(0))
    error = np.abs(shown - wanted).max() / size
    assert error < 1e-5, (frame, error)
    print(f"farm: frame {frame} t {t:.4f} relative error {error:.1e}")
scene.frame_set(31)
camera = bpy.data.objects.new("farm camera", bpy.data.cameras.new("farm camera"))
scene.collection.objects.link(camera)
camera.location = (0.0, -6.0, 0.0)
camera.rotation_euler = (1.5708, 0.0, 0.0)
scene.camera = camera
scene.render.engine = "BLENDER_WORKBENCH"
scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 64, 48, 100
scene.render.filepath = sys.argv[-1]
bpy.ops.render.render(write_still=True)
image = bpy.data.images.load(sys.argv[-1])
pixels = np.array(image.pixels[:]).reshape(-1, 4)[:, :3]
assert pixels.std(axis=0).max() > 0.02, "the render shows nothing"
print("farm: rendered", sys.argv[-1])
"""


def test_baked_file_plays_and_renders_without_the_add_on():
    cow, triceratops = cow_and_triceratops()
    for obj in (cow, triceratops):  # the inputs are about 17x apart in size; show the morph at one scale
        obj.hide_render = True
    triceratops.scale = (0.07, 0.07, 0.07)
    bpy.context.view_layer.update()
    bpy.context.scene.meshmorph.in_betweens = 0  # Target alone; test_bake_in_betweens.py plays the chain
    obj, _, _ = bake.bake(bpy.context)
    with tempfile.TemporaryDirectory() as folder:
        blend, script, png = (os.path.join(folder, name) for name in ("farm.blend", "check.py", "frame.png"))
        bpy.ops.wm.save_as_mainfile(filepath=blend)
        pathlib.Path(script).write_text(FARM_CHECK)
        environment = {key: value for key, value in os.environ.items() if key not in ("PYTHONPATH",)}
        # -Y: Python auto-run off, as on a farm that does not trust the file.
        done = subprocess.run([bpy.app.binary_path, "-b", "--factory-startup", "-Y", blend, "--python-exit-code", "1",
                               "--python", script, "--", png], capture_output=True, text=True, env=environment,
                              cwd=folder, timeout=300)
        assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
        assert "farm: rendered" in done.stdout and "relative error" in done.stdout, done.stdout[-3000:]
        assert os.path.getsize(png) > 0


def test_stage_previews_show_each_stage_with_the_pairs():
    cow, triceratops = cow_and_triceratops()
    bpy.context.scene.meshmorph.method = "THESIS"
    inputs = fingerprint(cow), fingerprint(triceratops)
    assert bpy.ops.meshmorph.stage_previews() == {"FINISHED"}
    collection = bpy.data.collections["meshmorph stages: cow to triceratops"]
    names = sorted(obj.name for obj in collection.objects if not obj.name.endswith(" pairs"))
    assert names == sorted(f"{n} {s}" for n in ("cow", "triceratops") for s in ("simplified", "map", "aligned")), names
    for obj in collection.objects:
        assert obj.meshmorph.role == "PREVIEW" and obj.meshmorph.made_from_source == cow
    aligned = {side: coordinates(collection.objects[f"{side} aligned"].data) for side in ("cow", "triceratops")}
    for pair in PAIRS:  # the pairs meet on the aligned maps
        assert np.linalg.norm(aligned["cow"][pair["source"]] - aligned["triceratops"][pair["target"]]) < 1e-3
    assert np.allclose(np.linalg.norm(coordinates(collection.objects["cow map"].data), axis=1), 1.0, atol=1e-4)
    simplified, markers = collection.objects["cow simplified"], collection.objects["cow simplified pairs"]
    assert len(markers.data.vertices) == 6 * len(PAIRS) and markers.parent == simplified
    assert len(simplified.data.vertices) <= 1000
    # The markers sit on the simplified shape (its vertices are at input positions): each octahedron's
    # centre is within a few percent of the shape's size from the simplified surface's vertices.
    centres = coordinates(markers.data).reshape(-1, 6, 3).mean(axis=1)
    shape = coordinates(simplified.data)
    nearest = np.linalg.norm(shape[None] - centres[:, None], axis=2).min(axis=1)
    assert nearest.max() < 0.08, nearest  # the shape is fitted into a box of size 2
    before = counts()
    assert bpy.ops.meshmorph.stage_previews() == {"FINISHED"}  # replaced, not added
    assert counts() == before and len(bpy.data.collections) == 1
    assert (fingerprint(cow), fingerprint(triceratops)) == inputs
    assert not results()

    # A bad input is an ERROR report naming the object, and the previews already there stay.
    disk = load("mushroom")
    cow.meshmorph.target = disk
    before = counts()
    try:
        bpy.ops.meshmorph.stage_previews()
    except RuntimeError as error:
        assert "cow" in str(error) and "disk-like" in str(error), error
    else:
        raise AssertionError("stage previews of a sphere and a disk were made")
    assert counts() == before and len(bpy.data.collections) == 1


def test_stage_previews_of_the_common_method_show_its_triangulation_in_both_domains():
    cow, triceratops = cow_and_triceratops()
    bpy.context.scene.meshmorph.method = "COMMON"
    inputs = fingerprint(cow), fingerprint(triceratops)
    assert bpy.ops.meshmorph.stage_previews() == {"FINISHED"}
    collection = bpy.data.collections["meshmorph stages: cow to triceratops"]
    names = sorted(obj.name for obj in collection.objects if not obj.name.endswith(" pairs"))
    assert names == sorted(f"{n} {s}" for n in ("cow", "triceratops") for s in ("simplified", "map", "triangulation")), names
    # One triangulation T in two domains: the same faces, both on the unit sphere.
    on_cow, on_triceratops = (collection.objects[f"{n} triangulation"].data for n in ("cow", "triceratops"))
    assert len(on_cow.vertices) == len(on_triceratops.vertices) > len(PAIRS)
    assert [tuple(p.vertices) for p in on_cow.polygons] == [tuple(p.vertices) for p in on_triceratops.polygons]
    for data in (on_cow, on_triceratops):
        assert np.allclose(np.linalg.norm(coordinates(data), axis=1), 1.0, atol=1e-5)  # float32 in Blender
    # The landmarks are exact: every pair's marker centre is a vertex of T in each domain.
    for name, data in (("cow", on_cow), ("triceratops", on_triceratops)):
        centres = coordinates(collection.objects[f"{name} triangulation pairs"].data).reshape(-1, 6, 3).mean(axis=1)
        assert len(centres) == len(PAIRS)
        nearest = np.linalg.norm(coordinates(data)[None] - centres[:, None], axis=2).min(axis=1)
        assert nearest.max() < 1e-5, (name, nearest)
    assert (fingerprint(cow), fingerprint(triceratops)) == inputs
    assert not results()


def test_disk_inputs_bake_and_preview_without_simplified_stages():
    mushroom, other = load("mushroom"), load("mushroom")
    other.name = "mushroom turned"
    other.rotation_euler = (0.0, 0.0, 0.7)
    set_up(mushroom, other, [(0, 5, "rim"), (40, 40, "cap")])
    bpy.context.scene.meshmorph.method = "THESIS"  # the aligned maps below are the thesis method's stage
    obj, _, result = bake.bake(bpy.context)
    assert result["report"]["domain"] == "disk" and len(obj.data.vertices) == result["report"]["metamesh"]["vertices"]
    assert bpy.ops.meshmorph.stage_previews() == {"FINISHED"}
    collection = bpy.data.collections["meshmorph stages: mushroom to mushroom turned"]
    names = sorted(o.name for o in collection.objects if not o.name.endswith(" pairs"))
    assert names == ["mushroom aligned", "mushroom map", "mushroom turned aligned", "mushroom turned map"], names
    disk = coordinates(collection.objects["mushroom map"].data)
    assert np.allclose(disk[:, 2], 0.0) and np.linalg.norm(disk[:, :2], axis=1).max() < 1 + 1e-6


def test_common_method_bakes_blender_primitives():
    # The default cube into a UV sphere, the first four corners paired with the sphere's vertices
    # nearest their directions.
    bpy.ops.mesh.primitive_cube_add()
    cube = bpy.context.active_object
    bpy.ops.mesh.primitive_uv_sphere_add(location=(4, 0, 0))
    sphere = bpy.context.active_object
    directions = np.array([v.co for v in sphere.data.vertices])
    pairs = []
    for k in range(4):
        corner = np.array(cube.data.vertices[k].co)
        pairs.append((k, int(np.argmax(directions @ (corner / np.linalg.norm(corner)))), f"corner {k}"))
    set_up(cube, sphere, pairs, space="OBJECT")
    settings = bpy.context.scene.meshmorph
    settings.method, settings.tolerance = "COMMON", 0.25
    inputs = fingerprint(cube), fingerprint(sphere)
    try:
        obj, job, result = bake.bake(bpy.context)
    finally:
        settings.method = "THESIS"
    report = result["report"]
    assert job.method == "common" and report["method"] == "common"
    assert report["correspondence"]["fold_free"] == {"source_domain": True, "target_domain": True}
    assert len(obj.data.vertices) == report["metamesh"]["vertices"] < 10000
    keys = obj.data.shape_keys.key_blocks
    for k, target_vertex, _ in pairs:  # each corner's vertex of the result becomes its sphere vertex
        at = int(np.argmin(np.linalg.norm(coordinates(keys["Basis"]) - np.array(cube.data.vertices[k].co), axis=1)))
        assert np.linalg.norm(coordinates(keys["Target"])[at] - np.array(sphere.data.vertices[target_vertex].co)) < 1e-5
    assert (fingerprint(cube), fingerprint(sphere)) == inputs


def test_the_same_meshes_with_their_faces_in_another_order_bake_the_same():
    # Blender's operators can hand over the same polygons in another order from one run to the next
    # (the UV sphere primitive does): the bake must not depend on it.
    bpy.ops.mesh.primitive_cube_add()
    cube = bpy.context.active_object
    bpy.ops.mesh.primitive_uv_sphere_add(location=(4, 0, 0))
    sphere = bpy.context.active_object
    set_up(cube, sphere, [(0, 0, "top"), (6, 31, "side")], space="OBJECT")
    settings = bpy.context.scene.meshmorph
    settings.method = "COMMON"
    shapes = []
    for turn in range(2):
        if turn:
            for obj in (cube, sphere):
                before = sorted(tuple(sorted(p.vertices)) for p in obj.data.polygons)
                support.select_only(obj)
                bpy.ops.object.mode_set(mode="EDIT")
                bpy.ops.mesh.select_all(action="SELECT")
                bpy.ops.mesh.sort_elements(type="RANDOMIZE", elements={"FACE"}, seed=7)
                bpy.ops.object.mode_set(mode="OBJECT")
                assert sorted(tuple(sorted(p.vertices)) for p in obj.data.polygons) == before
        obj, _, result = bake.bake(bpy.context)
        keys = obj.data.shape_keys.key_blocks
        shapes.append((coordinates(keys["Basis"]), coordinates(keys["Target"]), np.array(result["faces"])))
        bpy.data.objects.remove(obj)
    first, second = shapes
    assert all(a.shape == b.shape and np.array_equal(a, b) for a, b in zip(first, second)), \
        [(a.shape, b.shape) for a, b in zip(first, second)]


def test_registers_the_bake_panel_only_under_the_main_panel():
    assert hasattr(bpy.ops.meshmorph, "bake") and hasattr(bpy.ops.meshmorph, "stage_previews")
    assert hasattr(bpy.types, "MESHMORPH_PT_bake") == hasattr(bpy.types, "MESHMORPH_PT_main")


meshmorph.register()
try:
    support.run_tests(dict(globals()))
finally:
    meshmorph.unregister()
