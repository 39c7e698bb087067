"""Repairs in Debian's Blender: meshes every Blender user has bake, each with a note, with a few pairs
(thesis method, the default): Suzanne with her eyes (3 pieces, holes), an inside-out UV sphere, a sphere
with duplicated seam vertices and one with a zero-area face; Make Morphable repairs a copy and leaves
the original untouched."""

import hashlib
import os
import sys

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import support  # noqa: E402  (needs the path above)

import meshmorph  # noqa: E402
from meshmorph import api, bake, make_morphable  # noqa: E402
from meshmorph.mesh_data import mesh_arrays  # noqa: E402


def mesh_object(name, vertices, faces):
    data = bpy.data.meshes.new(name)
    data.from_pydata(np.asarray(vertices).tolist(), [], [list(map(int, face)) for face in faces])
    obj = bpy.data.objects.new(name, data)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def uv_sphere():
    bpy.ops.mesh.primitive_uv_sphere_add(segments=32, ring_count=16)
    return bpy.context.active_object


def ico_target():
    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=3, location=(4, 0, 0))
    target = bpy.context.active_object
    target.name = "Target"
    return target


def extreme_pairs(source, target, allowed=None):
    """Three pairs: on each mesh the vertex farthest up, to the front (-y) and to the right (+x) of its
    centre; on the source only among `allowed` vertices (Blender indices)."""
    Vs, _, _ = mesh_arrays(source)
    Vt, _, _ = mesh_arrays(target)
    candidates = np.arange(len(Vs)) if allowed is None else np.asarray(allowed)
    pairs = []
    for name, direction in (("top", (0, 0, 1)), ("front", (0, -1, 0)), ("right", (1, 0, 0))):
        d = np.array(direction, dtype=float)
        s = int(candidates[np.argmax((Vs[candidates] - Vs[candidates].mean(0)) @ d)])
        t = int(np.argmax((Vt - Vt.mean(0)) @ d))
        pairs.append((s, t, name))
    return pairs


def fingerprint(obj):
    """What neither the bake nor Make Morphable may change on the user's object."""
    vertices, faces, _ = mesh_arrays(obj)
    return (hashlib.sha1(vertices.tobytes()).hexdigest(), hashlib.sha1(faces.tobytes()).hexdigest(),
            len(obj.data.attributes), obj.name, tuple(map(tuple, obj.matrix_world)))


def bake_with_note(source, target, pairs, words, repair="SAFE"):
    """Bakes, checks the note and that the pairs meet: the result's vertex at each target feature (Target
    key) sits on its source feature (Basis)."""
    support.set_up_pairs(source, target, pairs, repair)
    before = fingerprint(source), fingerprint(target)
    obj, job, result = bake.bake(bpy.context)
    messages = [text for _, text in job.messages]
    assert any(text.startswith(source.name + ":") and words in text for text in messages), messages
    assert (fingerprint(source), fingerprint(target)) == before
    keys = obj.data.shape_keys.key_blocks
    basis = np.array([v.co for v in keys["Basis"].data])
    morphed = np.array([v.co for v in keys["Target"].data])
    size = np.linalg.norm(basis.max(0) - basis.min(0))
    for s, t, name in pairs:
        at = int(np.argmin(np.linalg.norm(morphed - np.array(target.data.vertices[t].co), axis=1)))
        assert np.linalg.norm(basis[at] - np.array(source.data.vertices[s].co)) < 0.01 * size, name
    print("  notes:", [m for m in messages if m.startswith(source.name)])
    return result


def suzanne():
    bpy.ops.mesh.primitive_monkey_add()
    return bpy.context.active_object


def test_suzanne_with_her_eyes_bakes_with_holes_filled():
    monkey = suzanne()
    vertices, faces, _ = mesh_arrays(monkey)
    report = api.info(vertices, faces)
    assert report["components"] == 3 and report["boundary_loops"] == 4, report
    target = ico_target()
    head = np.nonzero(api.repair_mesh(vertices, faces)["output_vertex"] >= 0)[0]  # the largest piece
    pairs = extreme_pairs(monkey, target, allowed=head)
    # The safe repairs keep the head and leave its eye holes; the refusal says how to fill them.
    support.set_up_pairs(monkey, target, pairs, "SAFE")
    try:
        bake.bake(bpy.context)
    except bake.BakeError as error:
        assert "Suzanne" in str(error) and "fill-holes" in str(error), str(error)
    else:
        raise AssertionError("Suzanne's head with its eye holes baked without filling them")
    result = bake_with_note(monkey, target, pairs, "2 smaller pieces", repair="FILL_HOLES")
    assert result["report"]["repair"]["source"]["holes_filled"] == 2, result["report"]["repair"]


def test_inside_out_uv_sphere_bakes():
    sphere = uv_sphere()
    vertices, faces, _ = mesh_arrays(sphere)
    inside_out = mesh_object("Inside Out", vertices, faces[:, ::-1])
    bpy.data.objects.remove(sphere)
    assert api.signed_volume(*mesh_arrays(inside_out)[:2]) < 0
    target = ico_target()
    bake_with_note(inside_out, target, extreme_pairs(inside_out, target), "inside out")


def test_seam_duplicates_bake():
    sphere = uv_sphere()
    V, F, _ = mesh_arrays(sphere)
    bpy.data.objects.remove(sphere)
    # The faces with x > 0 get their own copies of the vertices they share with the others.
    right = V[F].mean(axis=1)[:, 0] > 0
    seam = set(F[right].ravel()) & set(F[~right].ravel())
    copies, extra = {}, []
    F = F.copy()
    for f in np.nonzero(right)[0]:
        for k in range(3):
            v = int(F[f, k])
            if v in seam:
                if v not in copies:
                    copies[v] = len(V) + len(extra)
                    extra.append(V[v])
                F[f, k] = copies[v]
    seams = mesh_object("Seams", np.vstack([V, extra]), F)
    assert api.info(*mesh_arrays(seams)[:2])["components"] == 2
    target = ico_target()
    # Pairs on seam vertices are given on their copies: they must land where the originals are.
    pairs = [(copies.get(s, s), t, name) for s, t, name in extreme_pairs(seams, target)]
    assert any(s >= len(V) for s, _, _ in pairs), pairs
    bake_with_note(seams, target, pairs, f"welded {len(copies)} duplicate vertices")
    # Stage previews of the repaired mesh mark the pairs on its map (the map is in the repaired numbering,
    # with each vertex's input index). A pair given on a welded copy is not marked there (known gap: the
    # stage names only the survivor's index).
    from meshmorph import stages
    collection, _ = stages.make_previews(bpy.context)
    markers = collection.objects[f"{seams.name} map pairs"]
    on_survivors = sum(1 for s, _, _ in pairs if s < len(V))
    assert on_survivors > 0 and len(markers.data.vertices) == 6 * on_survivors, (len(markers.data.vertices), pairs)


def test_one_zero_area_face_bakes():
    sphere = uv_sphere()
    V, F, _ = mesh_arrays(sphere)
    bpy.data.objects.remove(sphere)
    V = V.copy()
    V[F[100, 1]] = V[F[100, 0]]  # one edge of length zero: its two faces have no area
    flat = mesh_object("Flat Face", V, F)
    assert api.info(*mesh_arrays(flat)[:2])["degenerate_faces"] > 0
    target = ico_target()
    bake_with_note(flat, target, extreme_pairs(flat, target), "zero-area")


def test_cow_with_three_holes_bakes_with_holes_filled():
    import json
    import pathlib

    cow = api.read_mesh(support.DATA_DIR / "cow.off")
    tri = api.read_mesh(support.DATA_DIR / "triceratops.off")
    holed = mesh_object("Holed Cow", cow.vertices, cow.faces[~np.isin(cow.faces, [0, 1000, 2000]).any(axis=1)])
    target = mesh_object("triceratops", tri.vertices, tri.faces)
    example = pathlib.Path(__file__).resolve().parents[1] / "examples" / "cow_triceratops.json"
    pairs = [(p["source"], p["target"], p["name"]) for p in json.loads(example.read_text())["pairs"]]
    result = bake_with_note(holed, target, pairs, "filled 3 of its 3 holes", repair="FILL_HOLES")
    assert result["report"]["repair"]["dropped_faces"] == 0  # the triceratops has no hole


def test_make_morphable_repairs_a_copy_and_leaves_the_original():
    if True:
        monkey = suzanne()
        before = fingerprint(monkey)
        objects = len(bpy.data.objects)
        assert bpy.ops.meshmorph.make_morphable(level="FILL_HOLES", holes="ALL") == {"FINISHED"}
        assert fingerprint(monkey) == before
        assert len(bpy.data.objects) == objects + 1
        copy = bpy.data.objects["Suzanne (morphable)"]
        report = api.info(*mesh_arrays(copy)[:2])
        assert report["topology"] == "sphere", report
        filled = np.zeros(len(copy.data.polygons), dtype=bool)
        copy.data.attributes[make_morphable.FILLED].data.foreach_get("value", filled)
        assert filled.any() and not filled.all()
        original = np.zeros(len(copy.data.vertices), dtype=np.int32)
        copy.data.attributes[make_morphable.ORIGINAL_INDEX].data.foreach_get("value", original)
        kept = original >= 0
        assert np.allclose(np.array([v.co for v in copy.data.vertices])[kept],
                           np.array([monkey.data.vertices[i].co for i in original[kept]]))
        # A copy of something that needs nothing is said to be the same.
        bpy.ops.mesh.primitive_ico_sphere_add()
        _, notes = make_morphable.make_morphable(bpy.context, bpy.context.active_object)
        assert any("needed no repair" in note for note in notes), notes


meshmorph.register()
try:
    support.run_tests(dict(globals()))
finally:
    meshmorph.unregister()
