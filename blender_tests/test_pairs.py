"""Pair editing in Debian's Blender, headless, on the real cow and triceratops: add from the Edit Mode selection,
remove and reorder, mirror (across X, and Auto on a cow symmetric across Y), JSON export and import, errors that
change nothing, pairs that survive a save and reload, the pick tool's ray casting and click logic, and no draw
handler in background mode."""

import json
import os
import sys
import tempfile
import types

import bmesh
import bpy
import numpy as np
from mathutils import Euler

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import support  # noqa: E402  (needs the path above)

import meshmorph  # noqa: E402
from meshmorph import batch, markers, pairs_json, pick  # noqa: E402

EXAMPLE = support.ADDON_DIR.parent / "examples" / "cow_triceratops.json"
meshmorph.register()


def import_off(name):
    """A real mesh as a Blender object, turned from the files' Y-up, symmetric-in-Z axes to Blender's (Z up,
    symmetry plane x = 0: the rotation (x, y, z) -> (z, x, y)); vertex indices stay the file's."""
    from meshmorph import api

    mesh = api.read_mesh(support.DATA_DIR / f"{name}.off")
    data = bpy.data.meshes.new(name)
    data.from_pydata(mesh.vertices[:, [2, 0, 1]].tolist(), [], mesh.faces.tolist())
    obj = bpy.data.objects.new(name, data)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def cow_and_triceratops():
    cow, triceratops = import_off("cow"), import_off("triceratops")
    # The target stands elsewhere, turned and scaled: pairs and mirroring work in each object's own space.
    triceratops.location = (3.0, -1.0, 0.5)
    triceratops.rotation_euler = Euler((0.3, -0.2, 1.1))
    triceratops.scale = (0.1, 0.1, 0.1)
    bpy.context.scene.meshmorph.source = cow
    cow.meshmorph.target = triceratops
    return cow, triceratops


def pairs_of(obj):
    return [(p.source_vertex, p.target_vertex, p.name) for p in obj.meshmorph.pairs]


def positions(obj):
    values = np.empty(len(obj.data.vertices) * 3)
    obj.data.vertices.foreach_get("co", values)
    return values.reshape(-1, 3)


def expect_error(operator, *fragments, **arguments):
    """Blender turns an operator's ERROR report into a RuntimeError for a script; the message must say what."""
    try:
        result = operator(**arguments)
    except RuntimeError as error:
        for fragment in fragments:
            assert fragment in str(error), (fragment, str(error))
        return str(error)
    raise AssertionError(f"expected an error report with {fragments}, got {result}")


def edit_both(source, target):
    """Multi-object Edit Mode on source and target, nothing selected."""
    bpy.ops.object.select_all(action="DESELECT")
    for obj in (source, target):
        obj.select_set(True)
    bpy.context.view_layer.objects.active = source
    bpy.ops.object.mode_set(mode="EDIT")
    assert source.mode == target.mode == "EDIT"
    for obj in (source, target):
        select_in_edit_mode(obj, [])


def select_in_edit_mode(obj, indices):
    # Through bmesh, as a click does: obj.data does not see it until the edit mesh is written back.
    bm = bmesh.from_edit_mesh(obj.data)
    bm.verts.ensure_lookup_table()
    for vertex in bm.verts:
        vertex.select_set(False)
    bm.select_flush(False)
    for i in indices:
        bm.verts[i].select_set(True)
    bmesh.update_edit_mesh(obj.data)


def test_add_pair_from_the_edit_mode_selection():
    cow, triceratops = cow_and_triceratops()
    before = positions(cow), positions(triceratops)
    edit_both(cow, triceratops)
    select_in_edit_mode(cow, [1156])
    select_in_edit_mode(triceratops, [409])
    assert bpy.ops.meshmorph.pair_add_selected() == {"FINISHED"}
    assert pairs_of(cow) == [(1156, 409, "Pair 1")] and cow.meshmorph.active_pair == 0

    select_in_edit_mode(cow, [2334])
    select_in_edit_mode(triceratops, [2148])
    assert bpy.ops.meshmorph.pair_add_selected() == {"FINISHED"}
    assert pairs_of(cow)[1] == (2334, 2148, "Pair 2") and cow.meshmorph.active_pair == 1

    select_in_edit_mode(cow, [1, 2])
    expect_error(bpy.ops.meshmorph.pair_add_selected, "'cow': 2 vertices are selected; select exactly one")
    select_in_edit_mode(cow, [])
    expect_error(bpy.ops.meshmorph.pair_add_selected, "'cow': 0 vertices are selected")
    select_in_edit_mode(cow, [1156])
    select_in_edit_mode(triceratops, [7])
    expect_error(bpy.ops.meshmorph.pair_add_selected, "'cow': vertex 1156 is already in pair 1 ('Pair 1')")
    select_in_edit_mode(cow, [8])
    select_in_edit_mode(triceratops, [2148])
    expect_error(bpy.ops.meshmorph.pair_add_selected, "'triceratops': vertex 2148 is already in pair 2")
    assert len(cow.meshmorph.pairs) == 2

    bpy.ops.object.mode_set(mode="OBJECT")
    for obj, old in zip((cow, triceratops), before):
        assert np.array_equal(positions(obj), old), f"{obj.name}'s mesh changed"
    # Only the source in Edit Mode: the report names the target that is not.
    bpy.ops.object.select_all(action="DESELECT")
    cow.select_set(True)
    bpy.context.view_layer.objects.active = cow
    bpy.ops.object.mode_set(mode="EDIT")
    assert triceratops.mode == "OBJECT"
    expect_error(bpy.ops.meshmorph.pair_add_selected, "'triceratops' is not in Edit Mode")
    bpy.ops.object.mode_set(mode="OBJECT")
    assert len(cow.meshmorph.pairs) == 2


def test_missing_source_or_target_is_reported():
    expect_error(bpy.ops.meshmorph.pair_add_selected, "No source object")
    cow = import_off("cow")
    bpy.context.scene.meshmorph.source = cow
    expect_error(bpy.ops.meshmorph.pairs_mirror, "'cow' has no target")
    expect_error(bpy.ops.meshmorph.pair_remove, "'cow' has no feature pairs")


def add_three(cow):
    for source_vertex, target_vertex, name in ((1, 10, "a"), (2, 20, "b"), (3, 30, "c")):
        meshmorph.pairs_ops.add_pair(cow, source_vertex, target_vertex, name)


def test_remove_and_reorder():
    cow, _triceratops = cow_and_triceratops()
    add_three(cow)
    cow.meshmorph.active_pair = 1
    assert bpy.ops.meshmorph.pair_move(direction="UP") == {"FINISHED"}
    assert [name for *_v, name in pairs_of(cow)] == ["b", "a", "c"] and cow.meshmorph.active_pair == 0
    assert bpy.ops.meshmorph.pair_move(direction="UP") == {"CANCELLED"}  # already first: nothing moves
    assert [name for *_v, name in pairs_of(cow)] == ["b", "a", "c"]
    cow.meshmorph.active_pair = 1
    assert bpy.ops.meshmorph.pair_move(direction="DOWN") == {"FINISHED"}
    assert pairs_of(cow) == [(2, 20, "b"), (3, 30, "c"), (1, 10, "a")] and cow.meshmorph.active_pair == 2

    assert bpy.ops.meshmorph.pair_remove() == {"FINISHED"}  # the last one: the active pair moves up
    assert pairs_of(cow) == [(2, 20, "b"), (3, 30, "c")] and cow.meshmorph.active_pair == 1
    cow.meshmorph.active_pair = 0
    assert bpy.ops.meshmorph.pair_remove() == {"FINISHED"}
    assert pairs_of(cow) == [(3, 30, "c")] and cow.meshmorph.active_pair == 0
    add_three(cow)
    assert bpy.ops.meshmorph.pairs_clear() == {"FINISHED"} and pairs_of(cow) == []
    expect_error(bpy.ops.meshmorph.pair_remove, "'cow' has no feature pairs")


def test_mirror_across_x_on_the_real_meshes():
    cow, triceratops = cow_and_triceratops()
    before = positions(cow), positions(triceratops)
    assert bpy.ops.meshmorph.pairs_import(filepath=str(EXAMPLE)) == {"FINISHED"}
    assert len(cow.meshmorph.pairs) == 7
    assert bpy.ops.meshmorph.pairs_mirror() == {"FINISHED"}
    pairs = pairs_of(cow)
    # Snout and tail lie on the symmetry plane, the feet are in left/right couples: only the horn gains a twin.
    assert len(pairs) == 8 and pairs[-1][2] == "horn (mirror)", pairs
    horn, twin = pairs[6], pairs[7]
    cow_points, triceratops_points = before
    assert np.allclose(cow_points[twin[0]], cow_points[horn[0]] * (-1, 1, 1), atol=0.02)
    assert triceratops_points[twin[1]][0] * triceratops_points[horn[1]][0] < 0  # the other side, in object space
    assert cow.meshmorph.active_pair == 7
    assert bpy.ops.meshmorph.pairs_mirror() == {"FINISHED"}
    assert pairs_of(cow) == pairs  # mirroring again adds nothing
    for obj, old in zip((cow, triceratops), before):
        assert np.array_equal(positions(obj), old)


def mirror_report(axis):
    """The mirror operator's INFO report, which a script cannot read back from a real call: execute on a stand-in
    for the operator instance, with the same context."""
    reports = []
    operator = types.SimpleNamespace(axis=axis, report=lambda level, text: reports.append((level, text)),
                                     skip_summary=meshmorph.pairs_ops.MESHMORPH_OT_pairs_mirror.skip_summary)
    finished = meshmorph.pairs_ops.MESHMORPH_OT_pairs_mirror.execute(operator, bpy.context)
    return finished, reports


def test_mirror_auto_on_the_cow_as_imported():
    # The cow as batch.py (and Blender's OBJ importer) turns the Y-up file: symmetric across Y, not X; the target
    # from import_off is symmetric across X, and stands turned and scaled elsewhere.
    cow = batch.mesh_object_from_file(bpy.context, str(support.DATA_DIR / "cow.off"), "y")
    triceratops = import_off("triceratops")
    triceratops.rotation_euler = Euler((0.3, -0.2, 1.1))
    triceratops.scale = (0.1, 0.1, 0.1)
    bpy.context.scene.meshmorph.source = cow
    cow.meshmorph.target = triceratops
    before = positions(cow), positions(triceratops)
    example = {p["name"]: p for p in pairs_json.read_pairs(EXAMPLE)}
    for name in ("horn", "front right foot", "hind right foot"):
        meshmorph.pairs_ops.add_pair(cow, example[name]["source"], example[name]["target"], name)
    expect_error(bpy.ops.meshmorph.pairs_mirror, "'cow' is not symmetric across X", "it is across Y", axis="X")
    assert len(cow.meshmorph.pairs) == 3  # the refusal added nothing

    finished, reports = mirror_report("AUTO")
    assert finished == {"FINISHED"}, reports
    assert reports == [({"INFO"}, "'cow': 3 mirrored pairs added, 0 skipped; 'cow' across Y, 'triceratops' "
                                  "across X")], reports
    pairs = pairs_of(cow)
    assert [name for *_v, name in pairs[3:]] == ["horn (mirror)", "front left foot", "hind left foot"], pairs
    cow_points, triceratops_points = before
    for (source_vertex, target_vertex, _name), (source_twin, target_twin, _twin) in zip(pairs[:3], pairs[3:]):
        assert abs(cow_points[source_vertex][1]) > 0.05  # off the plane: a real twin
        assert np.allclose(cow_points[source_twin], cow_points[source_vertex] * (1, -1, 1), atol=0.02)
        assert np.allclose(triceratops_points[target_twin], triceratops_points[target_vertex] * (-1, 1, 1),
                           atol=0.02 * np.ptp(triceratops_points, axis=0).max())
    assert bpy.ops.meshmorph.pairs_mirror(axis="AUTO") == {"FINISHED"}  # again: nothing more
    assert pairs_of(cow) == pairs
    for obj, old in zip((cow, triceratops), before):
        assert np.array_equal(positions(obj), old)


def test_mirror_refuses_meshes_that_are_not_symmetric():
    cow, triceratops = cow_and_triceratops()
    meshmorph.pairs_ops.add_pair(cow, 1, 2, "a")
    # Squash each mesh's far side: no axis-aligned plane mirrors it any more (on copies of the meshes).
    for obj in (cow, triceratops):
        obj.data = obj.data.copy()
        points = positions(obj)
        points[points[:, 0] > 0] *= (1.4, 1.3, 0.7)
        points[points[:, 2] > np.median(points[:, 2])] += (0.0, 0.3 * np.ptp(points[:, 1]), 0.0)
        obj.data.vertices.foreach_set("co", points.astype(np.float32).ravel())
    expect_error(bpy.ops.meshmorph.pairs_mirror, "neither mesh is symmetric across X, Y or Z", "'cow': at best",
                 "'triceratops': at best", "nothing to mirror")
    assert pairs_of(cow) == [(1, 2, "a")]


def test_json_export_import_round_trip():
    cow, triceratops = cow_and_triceratops()
    assert bpy.ops.meshmorph.pairs_import(filepath=str(EXAMPLE)) == {"FINISHED"}
    cow.meshmorph.pairs[2].name = 'front "right" foot / ünïcode'
    cow.meshmorph.pairs[3].name = ""
    exported = pairs_of(cow)
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "cow pairs.json")
        assert bpy.ops.meshmorph.pairs_export(filepath=path) == {"FINISHED"}
        with open(path, encoding="utf-8") as stream:
            data = json.load(stream)
        assert data["source"] == "cow" and data["target"] == "triceratops"
        assert data["pairs"][0] == {"source": 1156, "target": 409, "name": "snout"}
        bpy.ops.meshmorph.pairs_clear()
        assert bpy.ops.meshmorph.pairs_import(filepath=path) == {"FINISHED"}
        assert pairs_of(cow) == exported
        # Append refuses pairs that reuse a vertex of the current ones, and changes nothing.
        expect_error(bpy.ops.meshmorph.pairs_import, "cow pairs.json", "use the same source vertex 1156",
                     filepath=path, mode="APPEND")
        assert pairs_of(cow) == exported
        other = os.path.join(folder, "more.json")
        pairs_json.write_pairs(other, [{"source": 5, "target": 6, "name": "extra"}])
        assert bpy.ops.meshmorph.pairs_import(filepath=other, mode="APPEND") == {"FINISHED"}
        assert pairs_of(cow) == exported + [(5, 6, "extra")]


BAD_FILES = {
    "broken.json": ('{"pairs": [{"source": 1,', ["broken.json", "not valid JSON"]),
    "shape.json": ('{"source": 1, "target": 2}', ["shape.json", 'expected {"pairs"']),
    "negative.json": ('{"pairs": [{"source": 1, "target": -2}]}', ["negative.json", "pair 1", "vertex index"]),
    "range_target.json": ('{"pairs": [{"source": 1, "target": 2}, {"source": 2, "target": 99999, "name": "tail"}]}',
                          ["range_target.json", "pair 2 ('tail')",
                           "target vertex 99999 does not exist on 'triceratops'", "it has 2832 vertices"]),
    "range_source.json": ('{"pairs": [{"source": 2904, "target": 2}]}',
                          ["source vertex 2904 does not exist on 'cow'", "it has 2904 vertices"]),
    "twice.json": ('{"pairs": [{"source": 1, "target": 2}, {"source": 1, "target": 3}]}',
                   ["twice.json", "use the same source vertex 1"]),
}


def test_bad_json_is_an_error_and_changes_nothing():
    cow, _triceratops = cow_and_triceratops()
    add_three(cow)
    before = pairs_of(cow)
    with tempfile.TemporaryDirectory() as folder:
        for name, (text, fragments) in BAD_FILES.items():
            path = os.path.join(folder, name)
            with open(path, "w", encoding="utf-8") as stream:
                stream.write(text)
            expect_error(bpy.ops.meshmorph.pairs_import, *fragments, filepath=path)
            assert pairs_of(cow) == before, name
        expect_error(bpy.ops.meshmorph.pairs_import, "absent.json", "cannot read",
                     filepath=os.path.join(folder, "absent.json"))
        expect_error(bpy.ops.meshmorph.pairs_export, "cannot write",
                     filepath=os.path.join(folder, "no", "such", "folder.json"))
    assert pairs_of(cow) == before


def test_pairs_survive_save_and_reload():
    cow, _triceratops = cow_and_triceratops()
    assert bpy.ops.meshmorph.pairs_import(filepath=str(EXAMPLE)) == {"FINISHED"}
    cow.meshmorph.active_pair = 3
    bpy.context.scene.meshmorph.show_markers = False
    expected = pairs_of(cow)
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.abspath(os.path.join(folder, "pairs.blend"))
        bpy.ops.wm.save_as_mainfile(filepath=path)
        bpy.ops.wm.read_homefile(use_empty=True)
        assert "cow" not in bpy.data.objects
        bpy.ops.wm.open_mainfile(filepath=path)
    scene = bpy.context.scene
    source = scene.meshmorph.source
    assert source is not None and source.name == "cow"
    assert source.meshmorph.target.name == "triceratops"
    assert pairs_of(source) == expected and source.meshmorph.active_pair == 3
    assert scene.meshmorph.show_markers is False


def test_markers_add_no_handler_in_background_and_follow_transforms():
    assert bpy.app.background and markers.handler_count() == 0
    markers.unregister()
    markers.register()
    assert markers.handler_count() == 0
    cow, triceratops = cow_and_triceratops()
    cow.location = (1.0, 2.0, 3.0)
    cow.scale = (2.0, 2.0, 2.0)
    assert bpy.ops.meshmorph.pairs_import(filepath=str(EXAMPLE)) == {"FINISHED"}
    bpy.context.view_layer.update()
    layout, pending = markers.marker_layout(bpy.context)
    assert len(layout) == 7 and pending is None
    number, source_point, target_point, active = layout[0]
    assert number == 1 and active
    assert (source_point - cow.matrix_world @ cow.data.vertices[1156].co).length < 1e-6
    assert (target_point - triceratops.matrix_world @ triceratops.data.vertices[409].co).length < 1e-6
    assert (source_point - cow.data.vertices[1156].co).length > 1  # world space, not object space
    # In Edit Mode the markers follow the edit mesh, which obj.data does not show until it is written back.
    edit_both(cow, triceratops)
    bm = bmesh.from_edit_mesh(cow.data)
    bm.verts.ensure_lookup_table()
    bm.verts[1156].co.z += 0.5
    bmesh.update_edit_mesh(cow.data)
    moved = markers.marker_layout(bpy.context)[0][0][1]
    assert abs((moved - source_point).z - 1.0) < 1e-6, (moved, source_point)  # 0.5 up, scaled by 2
    bpy.ops.object.mode_set(mode="OBJECT")
    # A pair past the end of an edited mesh has no marker instead of an error.
    meshmorph.pairs_ops.add_pair(cow, 99999, 1, "stale")
    assert markers.marker_layout(bpy.context)[0][-1][1] is None
    bpy.context.scene.meshmorph.show_markers = False
    assert markers.marker_layout(bpy.context) == ([], None)


def ray_at_vertex(obj, index, distance=0.3):
    """A world-space ray that starts outside obj at distance along the vertex normal and points at the vertex."""
    vertex = obj.data.vertices[index]
    point = obj.matrix_world @ vertex.co
    normal = (obj.matrix_world.to_3x3().inverted().transposed() @ vertex.normal).normalized()
    return point + normal * distance, -normal


def test_pick_ray_cast_snaps_to_the_vertex_and_survives_misses():
    cow, triceratops = cow_and_triceratops()
    cow.rotation_euler = Euler((0.0, 0.4, -0.7))
    cow.location = (-2.0, 0.5, 0.0)
    bpy.context.view_layer.update()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    for obj, index in ((cow, 1156), (cow, 901), (triceratops, 409), (triceratops, 1263)):
        origin, direction = ray_at_vertex(obj, index, 0.05 * max(obj.dimensions))
        hit = pick.hit_vertex(obj, depsgraph, origin, direction)
        assert hit is not None and hit[0] == index, (obj.name, index, hit)
    origin, direction = ray_at_vertex(cow, 1156)
    assert pick.hit_vertex(cow, depsgraph, origin, -direction) is None  # pointing away: a miss, no error
    assert pick.nearest_hit((cow, triceratops), depsgraph, origin, -direction) == (None, None)
    # A subdivided source: the pick still lands on a base-mesh vertex, the index the pairs use.
    cow.modifiers.new("subdivide", "SUBSURF")
    bpy.context.view_layer.update()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    assert len(cow.evaluated_get(depsgraph).data.vertices) > len(cow.data.vertices)
    origin, direction = ray_at_vertex(cow, 1156, 0.05)
    assert pick.hit_vertex(cow, depsgraph, origin, direction, {})[0] == 1156


def test_pick_session_clicks_and_takes_back():
    cow, triceratops = cow_and_triceratops()
    session = pick.PickSession(cow, triceratops)
    assert "click a point on the source 'cow'" in session.prompt()
    assert "click the source 'cow' first" in session.click(triceratops, 409)
    assert "target 'triceratops'" in session.click(cow, 1156) and pick.PENDING == {"object": "cow", "vertex": 1156}
    assert "Pair 1 added" in session.click(triceratops, 409) and pick.PENDING == {}
    assert pairs_of(cow) == [(1156, 409, "Pair 1")]
    assert "already in pair 1" in session.click(cow, 1156) and session.pending is None
    session.click(cow, 2334)
    assert "already in pair 1" in session.click(triceratops, 409) and session.pending == 2334
    assert "Source pick dropped" in session.undo() and session.pending is None
    assert "Missed: click on the surface of 'cow'" in session.miss()
    meshmorph.pairs_ops.add_pair(cow, 7, 8, "made elsewhere")
    assert "Pair 1 removed" in session.undo()  # the session's own pair, not the one added meanwhile
    assert pairs_of(cow) == [(7, 8, "made elsewhere")]
    assert "No pair picked in this session" in session.undo() and len(cow.meshmorph.pairs) == 1


def test_pick_tool_refuses_to_run_without_a_viewport():
    cow_and_triceratops()
    expect_error(bpy.ops.meshmorph.pick_pairs, "interactive")


def test_unregister_and_register_again():
    names = ("MESHMORPH_PT_main", "MESHMORPH_UL_pairs", "MESHMORPH_OT_pick_pairs", "MESHMORPH_OT_pairs_import")
    meshmorph.unregister()
    assert not any(hasattr(bpy.types, name) for name in names)
    meshmorph.register()
    assert all(hasattr(bpy.types, name) for name in names)


support.run_tests(dict(globals()))
