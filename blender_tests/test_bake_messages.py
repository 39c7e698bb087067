"""Messages that point the right way when a bake or Stage Previews fails (issue 12): an inside-out input
with repair None is named as inside out (the library alone says only that the pairs cannot be aligned),
and the warning that a modifier was left out (a Mirror modifier on half a model) is still in the error
when the bake then fails. The user's objects are never changed."""

import hashlib
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import support  # noqa: E402  (needs the path above)

import meshmorph  # noqa: E402
from meshmorph import api, bake, stages  # noqa: E402
from meshmorph.mesh_data import mesh_arrays  # noqa: E402


def mesh_object(name, vertices, faces, location=(0, 0, 0)):
    data = bpy.data.meshes.new(name)
    data.from_pydata(np.asarray(vertices).tolist(), [], [list(map(int, face)) for face in faces])
    obj = bpy.data.objects.new(name, data)
    obj.location = location
    bpy.context.scene.collection.objects.link(obj)
    return obj


def uv_sphere_arrays():
    bpy.ops.mesh.primitive_uv_sphere_add(segments=32, ring_count=16)
    sphere = bpy.context.active_object
    vertices, faces, _ = mesh_arrays(sphere)
    bpy.data.objects.remove(sphere)
    return vertices, faces


def extreme_pairs(source, target):
    """Three pairs: on each mesh the vertex farthest up, to the front (-y) and to the right (+x)."""
    Vs, Vt = mesh_arrays(source)[0], mesh_arrays(target)[0]
    pairs = []
    for name, direction in (("top", (0, 0, 1)), ("front", (0, -1, 0)), ("right", (1, 0, 0))):
        d = np.array(direction, dtype=float)
        pairs.append((int(np.argmax((Vs - Vs.mean(0)) @ d)), int(np.argmax((Vt - Vt.mean(0)) @ d)), name))
    return pairs


def fingerprint(obj):
    vertices, faces, _ = mesh_arrays(obj)
    return (hashlib.sha1(vertices.tobytes()).hexdigest(), hashlib.sha1(faces.tobytes()).hexdigest(),
            tuple(modifier.name for modifier in obj.modifiers), len(obj.data.vertices))


def error_of(operator):
    """The ERROR report of an operator that fails (raised as RuntimeError for scripts)."""
    try:
        operator()
    except RuntimeError as error:
        return str(error).strip()
    raise AssertionError(f"{operator} did not fail")


def inside_out_pair():
    """A stretched UV sphere (the source) and an inside-out one (the target)."""
    vertices, faces = uv_sphere_arrays()
    source = mesh_object("Egg", vertices * np.array([1.0, 1.0, 1.6]), faces)
    target = mesh_object("Inside Out", vertices, faces[:, ::-1], location=(4, 0, 0))
    assert api.signed_volume(*mesh_arrays(target)[:2]) < 0
    return source, target


INWARD = "Inside Out: the faces point inward (the mesh is inside out: flipped normals)"


def test_inside_out_with_repair_none_is_named_inside_out():
    source, target = inside_out_pair()
    support.set_up_pairs(source, target, extreme_pairs(source, target), repair="NONE")
    before = fingerprint(source), fingerprint(target)
    # Either method may refuse (the pairs cannot be aligned without folding) or bake a result that faces
    # inward (seen both ways with the common method on this pair); either way the message says why.
    runs = [("COMMON", lambda: bake.bake(bpy.context)[1].messages),
            ("THESIS", lambda: bake.bake(bpy.context)[1].messages),
            ("THESIS", lambda: stages.make_previews(bpy.context)[1])]
    for method, make in runs:
        bpy.context.scene.meshmorph.method = method
        try:
            messages = make()
        except bake.BakeError as error:
            print(f"  {method}: refused: {error}")
            assert str(error).startswith(INWARD) and "Repair to Safe" in str(error), str(error)
        else:
            print(f"  {method}: made, with a warning")
            warning = ("WARNING", f"{INWARD}, and so do the result's; Repair Safe turns them outward")
            assert warning in messages, messages
    assert (fingerprint(source), fingerprint(target)) == before


def test_inside_out_refusal_is_named_inside_out():
    # The refusal of the run above, made certain: the library stands in with the error it gives there.
    source, target = inside_out_pair()
    support.set_up_pairs(source, target, extreme_pairs(source, target), repair="NONE")
    morph = api.morph

    def refuses(*args, **kwargs):
        raise api.InvalidPairsError("source: the feature pairs 'top', 'front', 'right' could not be brought "
                                    "together without folding the map (279 steps, 472 edge splits)")

    api.morph = refuses
    try:
        for operator in (bpy.ops.meshmorph.bake, bpy.ops.meshmorph.stage_previews):
            message = error_of(operator)
            assert message.startswith(f"Error: {INWARD}") and "Repair to Safe" in message, message
            assert message.endswith("(the library: Egg: the feature pairs 'top', 'front', 'right' could not be "
                                    "brought together without folding the map (279 steps, 472 edge splits))"), message
        bpy.context.scene.meshmorph.repair = "SAFE"  # then the library turns it outward: its message as it is
        message = error_of(bpy.ops.meshmorph.bake)
        assert "inward" not in message and message.startswith("Error: Egg: the feature pairs"), message
    finally:
        api.morph = morph


def test_inside_out_with_repair_safe_bakes():
    source, target = inside_out_pair()
    support.set_up_pairs(source, target, extreme_pairs(source, target), repair="SAFE")
    assert bpy.ops.meshmorph.bake() == {"FINISHED"}
    assert [obj.name for obj in bpy.data.objects if obj.meshmorph.role == "RESULT"] == ["Egg to Inside Out morph"]


def half_sphere_with_mirror():
    """The half of a UV sphere with x >= 0 (a disk-like mesh) and a Mirror modifier making it whole."""
    vertices, faces = uv_sphere_arrays()
    keep = vertices[:, 0] >= -1e-6
    kept = faces[keep[faces].all(axis=1)]
    index = -np.ones(len(vertices), dtype=int)
    index[keep] = np.arange(keep.sum())
    half = mesh_object("Half", vertices[keep], index[kept])
    mirror = half.modifiers.new("Mirror", "MIRROR")
    mirror.use_clip = True
    return half


def test_mirror_modifier_warning_stays_in_the_failed_bake_report():
    half = half_sphere_with_mirror()
    vertices, faces = uv_sphere_arrays()
    target = mesh_object("Ball", vertices, faces, location=(4, 0, 0))
    support.set_up_pairs(half, target, extreme_pairs(half, target))
    before = fingerprint(half), fingerprint(target)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    assert len(half.evaluated_get(depsgraph).data.vertices) > len(half.data.vertices)  # the mirror adds some
    # The modifier is left out (the pairs would not match), so a disk is morphed into a sphere and fails;
    # the warning that says why is in the error itself, for the bake and for Stage Previews.
    for operator in (bpy.ops.meshmorph.bake, bpy.ops.meshmorph.stage_previews):
        message = error_of(operator)
        print(f"  {message}")
        assert "disk-like" in message, message
        assert "Half: modifiers change the vertex count" in message, message
    # Refused with repair None too, and both face outward: no word of normals.
    bpy.context.scene.meshmorph.repair = "NONE"
    message = error_of(bpy.ops.meshmorph.bake)
    assert "disk-like" in message and "inward" not in message and "inside out" not in message, message
    try:
        bake.bake(bpy.context)  # the same through the Python entry (batch.py's)
    except bake.BakeError as error:
        assert "modifiers change the vertex count" in str(error), str(error)
    else:
        raise AssertionError("half a sphere baked into a whole one")
    assert (fingerprint(half), fingerprint(target)) == before
    assert not [obj for obj in bpy.data.objects if obj.meshmorph.role in ("RESULT", "PREVIEW")]


meshmorph.register()
support.run_tests(globals())
