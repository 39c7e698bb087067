"""The baked in-betweens in Debian's Blender: ARAP (the default) with 8 keys chained on the morph control
plays the library's own ARAP path, keeps more volume than the linear blend, is driven by simple
expressions only, plays in a second Blender without the add-on and with auto-run off, exports to glTF
as animated morph-target weights matching Blender's shape, and to Alembic as the animated mesh; baking
from the operator widens the scene's frame range to the bake's."""

import json
import os
import pathlib
import subprocess
import sys
import tempfile

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import glb_read  # noqa: E402
import support  # noqa: E402

import meshmorph  # noqa: E402
from meshmorph import api, bake, shape_keys  # noqa: E402

EXAMPLE = pathlib.Path(__file__).resolve().parents[1] / "examples" / "cow_triceratops.json"


class common:
    """The inputs as test_bake.py makes them (importing it would run its tests)."""

    PAIRS = json.loads(EXAMPLE.read_text())["pairs"]

    @staticmethod
    def load(name):
        mesh = api.read_mesh(support.DATA_DIR / f"{name}.off")
        data = bpy.data.meshes.new(name)
        data.from_pydata(mesh.vertices.tolist(), [], mesh.faces.tolist())
        obj = bpy.data.objects.new(name, data)
        bpy.context.scene.collection.objects.link(obj)
        return obj

    @staticmethod
    def set_up(source, target, pairs, frame_start=1, frame_end=61):
        settings = bpy.context.scene.meshmorph
        settings.source, settings.frame_start, settings.frame_end = source, frame_start, frame_end
        source.meshmorph.target = target
        source.meshmorph.pairs.clear()
        for pair in pairs:
            if isinstance(pair, dict):
                pair = (pair["source"], pair["target"], pair["name"])
            item = source.meshmorph.pairs.add()
            item.source_vertex, item.target_vertex, item.name = pair

    @staticmethod
    def coordinates(mesh_or_key_block):
        items = mesh_or_key_block.data if hasattr(mesh_or_key_block, "relative_key") else mesh_or_key_block.vertices
        array = np.empty(len(items) * 3, dtype=np.float32)
        items.foreach_get("co", array)
        return array.reshape(-1, 3)


def cow_and_small_triceratops(frame_start=1, frame_end=61):
    """The example pair at one scale (the triceratops is about 17x the cow), the inputs hidden in renders."""
    cow, triceratops = common.load("cow"), common.load("triceratops")
    triceratops.scale = (0.07, 0.07, 0.07)
    for obj in (cow, triceratops):
        obj.hide_render = True
    bpy.context.view_layer.update()
    common.set_up(cow, triceratops, common.PAIRS, frame_start=frame_start, frame_end=frame_end)
    return cow, triceratops


def evaluated(obj):
    depsgraph = bpy.context.evaluated_depsgraph_get()
    mesh = obj.evaluated_get(depsgraph).to_mesh()
    try:
        return common.coordinates(mesh).astype(np.float64)
    finally:
        obj.evaluated_get(depsgraph).to_mesh_clear()


def at_control(obj, value):
    """The evaluated shape with the control set to value (its keys set aside for the moment)."""
    action = obj.animation_data.action
    obj.animation_data.action = None
    try:
        obj[shape_keys.CONTROL] = value
        obj.update_tag()
        bpy.context.view_layer.update()
        return evaluated(obj)
    finally:
        obj.animation_data.action = action


def relative(a, b, reference):
    return float(np.abs(a - b).max() / np.linalg.norm(reference.max(0) - reference.min(0)))


def mean_edge_change(faces, rest, shape):
    edges = np.vstack([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    before = np.linalg.norm(rest[edges[:, 0]] - rest[edges[:, 1]], axis=1)
    after = np.linalg.norm(shape[edges[:, 0]] - shape[edges[:, 1]], axis=1)
    return float(np.mean(np.abs(after / before - 1)))


def check_chain_plays_the_interpolators_path(obj, result):
    """Morph 0 and 1 are the ends, 0.5 the ARAP interpolator's own t = 0.5 (within the chord of the
    piecewise-linear chain); returns (shape at 0.5, error at 0.5 relative to the size)."""
    faces, source, target = result["faces"], result["source"], result["target"]
    assert relative(at_control(obj, 0.0), source, source) < 1e-6
    assert relative(at_control(obj, 1.0), target, target) < 1e-6
    half = at_control(obj, 0.5)
    arap_half = api.interpolate(faces, source, target, [0.5], method="arap")[0]
    linear_half = 0.5 * (source + target)
    chain_error = relative(half, arap_half, arap_half)
    linear_error = relative(linear_half, arap_half, arap_half)
    print(f"  t 0.5: chain vs ARAP {chain_error:.2e}, linear vs ARAP {linear_error:.2e} (of the size)")
    assert chain_error < 0.01 and chain_error < 0.1 * linear_error, (chain_error, linear_error)
    # Every key is exactly the interpolator's shape at its t.
    ts = shape_keys.key_times(len(result["in_betweens"]))
    expected = api.interpolate(faces, source, target, ts, method="arap")
    for block, shape in zip(obj.data.shape_keys.key_blocks[1:], expected):
        assert relative(common.coordinates(block), shape, shape) < 1e-6, block.name
    return half, chain_error


def check_drivers_and_action(obj, in_betweens, frame_start, frame_end):
    """One simple-expression driver per key after Basis; at every frame of the bake the driven value is
    the value the action keys there (what exporters read)."""
    key = obj.data.shape_keys
    blocks = key.key_blocks[1:]
    assert len(blocks) == in_betweens + 1 and blocks[-1].name == "Target"
    drivers = {fc.data_path: fc.driver for fc in key.animation_data.drivers}
    assert len(drivers) == len(blocks)
    for block in blocks:
        driver = drivers[f'key_blocks["{block.name}"].value']
        assert driver.is_simple_expression and driver.is_valid, (block.name, driver.expression)
    fcurves = {fc.data_path: fc for fc in key.animation_data.action.fcurves}
    assert len(fcurves) == len(blocks)
    scene = bpy.context.scene
    for frame in range(frame_start, frame_end + 1):
        scene.frame_set(frame)
        for block in blocks:
            keyed = fcurves[f'key_blocks["{block.name}"].value'].evaluate(frame)
            assert abs(block.value - keyed) < 1e-5, (frame, block.name, block.value, keyed)
        # Two neighbouring keys at most, summing to 1 past the first interval (Basis takes the rest before).
        values = sorted([0.0, 0.0] + [block.value for block in blocks])
        assert values[-3] < 1e-6 and values[-1] + values[-2] <= 1 + 1e-5, values


def test_defaults_are_arap_with_8_in_betweens():
    settings = bpy.context.scene.meshmorph
    assert settings.interpolation == "ARAP" and settings.in_betweens == 8


def test_arap_chain_on_cow_into_triceratops():
    cow, triceratops = cow_and_small_triceratops()
    obj, job, result = bake.bake(bpy.context)
    assert job.interpolation == "arap" and job.in_betweens == 8 and len(result["in_betweens"]) == 8
    assert [k.name for k in obj.data.shape_keys.key_blocks][::9] == ["Basis", "Target"]
    half, _ = check_chain_plays_the_interpolators_path(obj, result)
    check_drivers_and_action(obj, 8, 1, 61)
    faces, source, target = result["faces"], result["source"], result["target"]
    volumes = [api.signed_volume(v, faces) for v in (source, target, half, 0.5 * (source + target))]
    blend = 0.5 * (volumes[0] + volumes[1])
    print(f"  volume at 0.5 / blend of the ends: ARAP chain {volumes[2] / blend:.3f}, linear {volumes[3] / blend:.3f}")
    # How close to the blend each comes is the library's figure (its bench); here: the chain is not linear.
    assert abs(volumes[2] - volumes[3]) > 0.02 * blend, volumes


def test_arap_chain_on_a_turning_mushroom():
    # A disk-like real mesh into itself turned by 100 degrees: ARAP turns it, linear squeezes it.
    mushroom, turned = common.load("mushroom"), common.load("mushroom")
    turned.name = "mushroom turned"
    turned.rotation_euler = (0.0, 0.0, np.radians(100))
    bpy.context.view_layer.update()
    common.set_up(mushroom, turned, [(0, 0, "rim"), (40, 40, "cap")], frame_end=25)
    bpy.context.scene.meshmorph.in_betweens = 5
    obj, job, result = bake.bake(bpy.context)
    half, _ = check_chain_plays_the_interpolators_path(obj, result)
    check_drivers_and_action(obj, 5, 1, 25)
    faces, source = result["faces"], result["source"]
    linear_half = 0.5 * (source + result["target"])
    arap, linear = mean_edge_change(faces, source, half), mean_edge_change(faces, source, linear_half)
    print(f"  mean edge-length change at 0.5: ARAP chain {arap:.4f}, linear {linear:.4f}")
    assert arap < 0.5 * linear, (arap, linear)


def test_linear_and_no_in_betweens_are_options():
    cow_and_small_triceratops()
    settings = bpy.context.scene.meshmorph
    settings.interpolation, settings.in_betweens = "LINEAR", 3
    obj, job, result = bake.bake(bpy.context)
    source, target = result["source"], result["target"]
    for t in (0.2, 0.5, 0.9):  # linear keys chained are the straight line itself
        assert relative(at_control(obj, t), (1 - t) * source + t * target, source) < 1e-5, t
    settings.in_betweens = 0
    obj, _, _ = bake.bake(bpy.context)
    assert [k.name for k in obj.data.shape_keys.key_blocks] == ["Basis", "Target"]
    check_drivers_and_action(obj, 0, 1, 61)


def test_update_export_keys_follows_a_retimed_control():
    cow_and_small_triceratops(frame_start=1, frame_end=31)
    bpy.context.scene.meshmorph.in_betweens = 4
    obj, _, _ = bake.bake(bpy.context)
    control = shape_keys.control_fcurve(obj)
    end = control.keyframe_points[-1]
    for point in (end.co, end.handle_left, end.handle_right):
        point.x += 20  # the morph now ends at frame 51
    control.update()
    bpy.context.scene.frame_set(41)
    fcurve = obj.data.shape_keys.animation_data.action.fcurves.find('key_blocks["Target"].value')
    assert fcurve.evaluate(41) > 0.99 and obj.data.shape_keys.key_blocks["Target"].value < 0.5  # stale
    bpy.context.view_layer.objects.active = obj
    assert bpy.ops.meshmorph.update_export_keys() == {"FINISHED"}
    check_drivers_and_action(obj, 4, 1, 51)


def test_operator_widens_the_scene_frame_range():
    cow_and_small_triceratops(frame_start=5, frame_end=300)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 10, 100
    settings = bpy.context.scene.meshmorph
    settings.in_betweens = 0  # the range is the point here, not the shapes
    assert bpy.ops.meshmorph.bake() == {"FINISHED"}
    assert (scene.frame_start, scene.frame_end) == (5, 300)
    job = bake.prepare(bpy.context)
    bake.include_frames(scene, job)  # already included: nothing said
    assert not any("frame range" in text for _, text in job.messages)
    scene.frame_end = 50
    bake.include_frames(scene, job)
    assert scene.frame_end == 300 and any("frame range set to 5-300" in text for _, text in job.messages)


PLAYER = r"""
import sys, bpy, numpy as np
try:
    import meshmorph
except ImportError:
    pass
else:
    raise SystemExit("the add-on is importable in the player")
assert not bpy.context.preferences.filepaths.use_scripts_auto_execute
obj = bpy.data.objects[sys.argv[-2]]
expected = np.load(sys.argv[-1])
for fc in obj.data.shape_keys.animation_data.drivers:
    assert fc.driver.is_valid and fc.driver.is_simple_expression, fc.data_path
for frame, wanted in zip(expected["frames"], expected["shapes"]):
    bpy.context.scene.frame_set(int(frame))
    depsgraph = bpy.context.evaluated_depsgraph_get()
    mesh = obj.evaluated_get(depsgraph).to_mesh()
    shown = np.array([v.co for v in mesh.vertices])
    obj.evaluated_get(depsgraph).to_mesh_clear()
    error = np.abs(shown - wanted).max() / np.linalg.norm(wanted.max(0) - wanted.min(0))
    assert error < 1e-6, (frame, error)
    print(f"player: frame {frame} relative error {error:.1e}")
"""


def test_saved_file_plays_without_the_add_on_and_auto_run_off():
    cow_and_small_triceratops()
    obj, _, _ = bake.bake(bpy.context)
    frames = [1, 16, 31, 46, 61]
    shapes = []
    for frame in frames:
        bpy.context.scene.frame_set(frame)
        shapes.append(evaluated(obj))
    assert relative(shapes[2], shapes[0], shapes[0]) > 0.01  # the shape does move
    with tempfile.TemporaryDirectory() as folder:
        blend, script, wanted = (os.path.join(folder, n) for n in ("chain.blend", "player.py", "wanted.npz"))
        bpy.ops.wm.save_as_mainfile(filepath=blend)
        pathlib.Path(script).write_text(PLAYER)
        np.savez(wanted, frames=np.array(frames), shapes=np.array(shapes))
        environment = {key: value for key, value in os.environ.items() if key != "PYTHONPATH"}
        done = subprocess.run([bpy.app.binary_path, "-b", "--factory-startup", "--disable-autoexec", blend,
                               "--python-exit-code", "1", "--python", script, "--", obj.name, wanted],
                              capture_output=True, text=True, env=environment, cwd=folder, timeout=300)
        assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
        assert done.stdout.count("player: frame") == len(frames), done.stdout[-3000:]


def blender_from_gltf(points):
    """glTF is Y-up: (x, y, z) there is (x, -z, y) in Blender."""
    return np.stack([points[:, 0], -points[:, 2], points[:, 1]], axis=1)


def test_gltf_export_animates_the_morph_target_weights():
    cow_and_small_triceratops(frame_start=1, frame_end=41)
    obj, _, _ = bake.bake(bpy.context)
    bpy.context.scene.frame_start, bpy.context.scene.frame_end = 1, 41
    for other in bpy.context.scene.objects:
        other.select_set(other == obj)
    bpy.context.view_layer.objects.active = obj
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "morph.glb")
        bpy.ops.export_scene.gltf(filepath=path, export_format="GLB", use_selection=True, export_animations=True,
                                  export_morph=True, export_normals=False, export_materials="NONE")
        glb = glb_read.Glb(path)
    [mesh] = glb.json["meshes"]
    [primitive] = mesh["primitives"]
    base = glb.accessor(primitive["attributes"]["POSITION"])
    deltas = [glb.accessor(target["POSITION"]) for target in primitive["targets"]]
    assert len(deltas) == 9, len(deltas)  # the 8 in-betweens and Target
    channels = [(animation, channel) for animation in glb.json["animations"] for channel in animation["channels"]
                if channel["target"]["path"] == "weights"]
    assert len(channels) == 1, glb.json["animations"]
    animation, channel = channels[0]
    sampler = animation["samplers"][channel["sampler"]]
    times = glb.accessor(sampler["input"])[:, 0]
    weights = glb.accessor(sampler["output"]).reshape(len(times), len(deltas))
    fps = bpy.context.scene.render.fps / bpy.context.scene.render.fps_base
    assert len(times) == 41 and abs((times[-1] - times[0]) * fps - 40) < 1e-3, times
    key = obj.data.shape_keys
    fcurves = [key.animation_data.action.fcurves.find(f'key_blocks["{b.name}"].value') for b in key.key_blocks[1:]]
    first = [fc.evaluate(1) for fc in fcurves]
    last = [fc.evaluate(41) for fc in fcurves]
    assert np.allclose(weights[0], first, atol=1e-6) and np.allclose(weights[-1], last, atol=1e-6), weights[[0, -1]]
    assert np.allclose(first, 0) and np.allclose(last, [0] * 8 + [1])
    assert np.ptp(weights, axis=0).min() > 0.5, np.ptp(weights, axis=0)  # every key is blended in

    # The shape at the middle frame, rebuilt from the glTF, against Blender's evaluated mesh there.
    middle = 21
    row = int(np.argmin(np.abs(times - times[0] - (middle - 1) / fps)))
    rebuilt = blender_from_gltf(base + sum(w * d for w, d in zip(weights[row], deltas)))
    bpy.context.scene.frame_set(middle)
    shown = evaluated(obj)
    from mathutils.kdtree import KDTree

    tree = KDTree(len(obj.data.vertices))
    for index, vertex in enumerate(common.coordinates(key.key_blocks["Basis"])):
        tree.insert(vertex, index)
    tree.balance()
    order = [tree.find(point)[1] for point in blender_from_gltf(base)]
    error = relative(rebuilt, shown[order], shown)
    print(f"  glTF at frame {middle} (control {obj[shape_keys.CONTROL]:.3f}): {len(base)} vertices, "
          f"relative error {error:.1e}")
    assert len(set(order)) == len(obj.data.vertices) and error < 1e-5, error


def test_alembic_export_holds_the_animated_mesh():
    if not bpy.app.build_options.alembic:  # Debian's Blender 3.4 is built without Alembic (and USD)
        print("  SKIPPED: this Blender is built without Alembic")
        return
    cow_and_small_triceratops(frame_start=1, frame_end=21)
    obj, _, _ = bake.bake(bpy.context)
    for other in bpy.context.scene.objects:
        other.select_set(other == obj)
    bpy.context.scene.frame_set(11)
    shown = evaluated(obj)
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "morph.abc")
        bpy.ops.wm.alembic_export(filepath=path, start=1, end=21, selected=True)
        before = set(bpy.data.objects)
        bpy.ops.wm.alembic_import(filepath=path)
        [imported] = set(bpy.data.objects) - before
        bpy.context.scene.frame_set(1)
        bpy.context.scene.frame_set(11)
        read_back = evaluated(imported)
    assert read_back.shape == shown.shape
    error = relative(read_back, shown, shown)
    print(f"  Alembic at frame 11: relative error {error:.1e}")
    assert error < 1e-5 and relative(read_back, common.coordinates(obj.data), shown) > 0.01, error


meshmorph.register()
try:
    support.run_tests(dict(globals()))
finally:
    meshmorph.unregister()
