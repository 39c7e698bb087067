"""batch.py in a second Blender process: from mesh files and from objects of a .blend it saves a .blend
with the baked morph and the pairs on the source, the inputs hidden in renders; --normalize-scale on a target 17
times larger; a bad argument is exit status 1 and one line."""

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
from meshmorph import api  # noqa: E402

BATCH = support.ADDON_DIR / "meshmorph" / "batch.py"
PAIRS_FILE = pathlib.Path(__file__).resolve().parents[1] / "examples" / "cow_triceratops.json"
PAIRS = json.loads(PAIRS_FILE.read_text())["pairs"]
COW, TRICERATOPS = (str(support.DATA_DIR / f"{name}.off") for name in ("cow", "triceratops"))


def batch(*arguments, blend=None):
    command = [bpy.app.binary_path, "-b", "--factory-startup"] + ([blend] if blend else []) + \
              ["--python-exit-code", "1", "--python", str(BATCH), "--"] + [str(a) for a in arguments]
    environment = {key: value for key, value in os.environ.items() if key != "PYTHONPATH"}
    return subprocess.run(command, capture_output=True, text=True, timeout=300, env=environment)


def coordinates(mesh):
    array = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", array)
    return array.reshape(-1, 3)


def results():
    return [obj for obj in bpy.data.objects if obj.meshmorph.role == "RESULT"]


def check_result(source_name, target_name, frames):
    [obj] = results()
    assert obj.name == f"{source_name} to {target_name} morph"
    names = [k.name for k in obj.data.shape_keys.key_blocks]
    assert names[0] == "Basis" and names[-1] == "Target" and len(names) == 2 + 8, names  # 8 in-betweens
    source = bpy.data.objects[source_name]
    assert obj.meshmorph.made_from_source == source
    assert bpy.context.scene.meshmorph.source == source
    assert source.meshmorph.target == bpy.data.objects[target_name]
    assert [(p.source_vertex, p.target_vertex, p.name) for p in source.meshmorph.pairs] == \
           [(p["source"], p["target"], p["name"]) for p in PAIRS]
    key = obj.data.shape_keys.key_blocks["Target"]
    for frame, value in ((frames[0], 0.0), ((frames[0] + frames[1]) / 2, 0.5), (frames[1], 1.0)):
        bpy.context.scene.frame_set(int(frame), subframe=frame % 1)
        assert abs(obj["morph"] - value) < 1e-5, (frame, obj["morph"])
        assert abs(key.value - max(0.0, 9 * value - 8)) < 1e-5, (frame, key.value)
    return obj


def test_batch_from_mesh_files():
    with tempfile.TemporaryDirectory() as folder:
        out = os.path.join(folder, "sub folder", "morph.blend")
        done = batch("--source", COW, "--target", TRICERATOPS, "--pairs", PAIRS_FILE, "--out", out,
                     "--frame-start", 11, "--frame-end", 31)
        assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
        assert "100% done" in done.stdout and "saved" in done.stdout
        bpy.ops.wm.open_mainfile(filepath=out)
        obj = check_result("cow", "triceratops", (11, 31))
        assert (bpy.context.scene.frame_start, bpy.context.scene.frame_end) == (11, 31)
        # Y-up files become Z-up: (x, y, z) -> (x, -z, y), vertex order kept.
        V = api.read_mesh(COW).vertices
        assert np.allclose(coordinates(bpy.data.objects["cow"].data), V[:, [0, 2, 1]] * [1, -1, 1], atol=1e-5)
        assert np.allclose(np.array(obj.matrix_world), np.eye(4))


def test_batch_from_objects_of_a_blend():
    with tempfile.TemporaryDirectory() as folder:
        first, second, third = (os.path.join(folder, f"{name}.blend") for name in ("in", "out", "again"))
        for path, name in ((COW, "cow"), (TRICERATOPS, "triceratops")):
            mesh = api.read_mesh(path)
            data = bpy.data.meshes.new(name)
            data.from_pydata(mesh.vertices.tolist(), [], mesh.faces.tolist())
            bpy.context.scene.collection.objects.link(bpy.data.objects.new(name, data))
        bpy.data.objects["cow"].location = (3.0, 0.0, 0.0)
        bpy.ops.wm.save_as_mainfile(filepath=first)
        cow_before = coordinates(bpy.data.objects["cow"].data)

        done = batch("--source", "cow", "--target", "triceratops", "--pairs", PAIRS_FILE, "--out", second,
                     "--space", "object", blend=first)
        assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
        # Baking the output again through --blend replaces the result.
        done = batch("--blend", second, "--source", "cow", "--target", "triceratops", "--pairs", PAIRS_FILE,
                     "--out", third, "--space", "object")
        assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
        bpy.ops.wm.open_mainfile(filepath=third)
        obj = check_result("cow", "triceratops", (1, 60))
        cow = bpy.data.objects["cow"]
        assert np.allclose(np.array(obj.matrix_world), np.array(cow.matrix_world))
        assert np.array_equal(coordinates(cow.data), cow_before) and cow.data.shape_keys is None
        assert tuple(cow.location) == (3.0, 0.0, 0.0)
        assert len(bpy.data.objects) == 3, [o.name for o in bpy.data.objects]


def world_diagonal(obj):
    """The bounding-box diagonal of what obj shows at the current frame (shape keys evaluated), in world space."""
    evaluated = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    points = coordinates(evaluated.data) @ np.array(obj.matrix_world)[:3, :3].T
    return float(np.linalg.norm(np.ptp(points, axis=0)))


def test_normalize_scale_on_a_target_17_times_larger():
    with tempfile.TemporaryDirectory() as folder:
        first, second = (os.path.join(folder, f"{name}.blend") for name in ("in", "out"))
        for path, name in ((COW, "cow"), (TRICERATOPS, "triceratops")):
            mesh = api.read_mesh(path)
            data = bpy.data.meshes.new(name)
            data.from_pydata(mesh.vertices.tolist(), [], mesh.faces.tolist())
            bpy.context.scene.collection.objects.link(bpy.data.objects.new(name, data))
        cow, triceratops = bpy.data.objects["cow"], bpy.data.objects["triceratops"]
        bpy.context.view_layer.update()
        factor = 17.0 * world_diagonal(cow) / world_diagonal(triceratops)
        triceratops.scale = (factor, factor, factor)
        triceratops.location = (40.0, 0.0, 0.0)
        bpy.context.view_layer.update()
        cow_size = world_diagonal(cow)
        assert abs(world_diagonal(triceratops) / cow_size - 17.0) < 1e-4
        bpy.ops.wm.save_as_mainfile(filepath=first)
        before = {obj.name: (coordinates(obj.data), np.array(obj.matrix_world)) for obj in (cow, triceratops)}

        done = batch("--source", "cow", "--target", "triceratops", "--pairs", PAIRS_FILE, "--out", second,
                     "--normalize-scale", blend=first)
        assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
        assert f"triceratops scaled by {1 / 17:.4g} about its bounding-box centre" in done.stdout, done.stdout[-3000:]
        assert "cow and triceratops hidden in renders" in done.stdout
        bpy.ops.wm.open_mainfile(filepath=second)
        obj = check_result("cow", "triceratops", (1, 60))
        for name, (vertices, matrix) in before.items():
            item = bpy.data.objects[name]
            assert item.hide_render and not item.hide_viewport, name
            assert np.array_equal(coordinates(item.data), vertices) and item.data.shape_keys is None, name
            assert np.allclose(np.array(item.matrix_world), matrix), name
        sizes = []
        for frame, subframe in ((1, 0.0), (30, 0.5), (60, 0.0)):
            bpy.context.scene.frame_set(frame, subframe=subframe)
            sizes.append(world_diagonal(obj) / cow_size)
        print("normalize-scale: result size / cow size at t = 0, .5, 1:", " ".join(f"{x:.3f}" for x in sizes))
        print(next(line for line in done.stdout.splitlines() if "--normalize-scale" in line))
        # Without the flag the end would be 17 times the cow and the middle about 9 times.
        assert abs(sizes[0] - 1.0) < 1e-3 and abs(sizes[2] - 1.0) < 0.05, sizes
        assert 0.8 < sizes[1] < 1.25, sizes
        # The target was shrunk about its own centre: the morph ends where the triceratops stands.
        evaluated = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
        vertices, matrix = before["triceratops"]
        standing = vertices @ matrix[:3, :3].T + matrix[:3, 3]
        centre = lambda points: 0.5 * (points.min(axis=0) + points.max(axis=0))
        gap = np.linalg.norm(centre(coordinates(evaluated.data)) - centre(standing))
        assert gap < 0.05 * cow_size, (gap, cow_size)
        # The input .blend is not written: the hide_render is the output's alone.
        bpy.ops.wm.open_mainfile(filepath=first)
        assert not any(item.hide_render for item in bpy.data.objects)


def test_bad_arguments_are_one_line_and_exit_status_1():
    with tempfile.TemporaryDirectory() as folder:
        out = os.path.join(folder, "out.blend")
        duplicate = os.path.join(folder, "duplicate.json")
        with open(duplicate, "w") as file:
            json.dump({"pairs": [{"source": 1, "target": 2}, {"source": 1, "target": 3}]}, file)
        first_vertices = os.path.join(folder, "first.json")
        with open(first_vertices, "w") as file:
            json.dump({"pairs": [{"source": 0, "target": 0}]}, file)
        torus = str(support.DATA_DIR / "3torus.off")
        cases = [
            ((), "required"),
            (("--source", COW, "--target", TRICERATOPS, "--pairs", PAIRS_FILE, "--out", out, "--space", "up"),
             "--space"),
            (("--source", COW, "--target", "nothing here", "--pairs", PAIRS_FILE, "--out", out), "nothing here"),
            (("--source", COW, "--target", TRICERATOPS, "--pairs", os.path.join(folder, "no.json"), "--out", out),
             "no.json"),
            (("--source", COW, "--target", TRICERATOPS, "--pairs", duplicate, "--out", out), "vertex 1"),
            (("--source", torus, "--target", TRICERATOPS, "--pairs", first_vertices, "--out", out),
             "3torus: unsupported"),
            (("--source", COW, "--target", TRICERATOPS, "--pairs", PAIRS_FILE, "--out", folder + "/x.txt"), ".blend"),
        ]
        for arguments, words in cases:
            done = batch(*arguments)
            lines = [line for line in done.stderr.splitlines() if line.strip()]
            assert done.returncode == 1, (arguments, done.returncode, done.stderr[-2000:])
            reasons = [line for line in lines if line.startswith("meshmorph batch: ")]
            assert len(reasons) == 1 and words in reasons[0], (arguments, lines)
            assert "Traceback" not in done.stderr + done.stdout, done.stderr
            assert not os.path.exists(out)


meshmorph.register()
try:
    support.run_tests(dict(globals()))
finally:
    meshmorph.unregister()
