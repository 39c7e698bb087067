"""The add-on's pairs file and mirroring, without Blender: reading and writing the pairs JSON, the errors it
gives for bad files, and mirroring pairs across X on generated and real symmetric meshes."""

import json

import numpy as np
import pytest

from meshmorph import pairs_json
from meshmorph.pairs_json import PairsError

PAIRS = [{"source": 12, "target": 340, "name": "nose"}, {"source": 3, "target": 7, "name": ""}]


def write_text(tmp_path, text, name="pairs.json"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_round_trip_keeps_order_names_and_indices(tmp_path):
    path = tmp_path / "out.json"
    pairs = PAIRS + [{"source": 5, "target": 9, "name": 'quote " and ünïcode'}]
    pairs_json.write_pairs(path, pairs, source_name="cow", target_name="triceratops")
    assert pairs_json.read_pairs(path) == pairs
    data = json.loads(path.read_text(encoding="utf-8"))
    assert data["source"] == "cow" and data["target"] == "triceratops"


def test_written_file_has_one_pair_per_line(tmp_path):
    path = tmp_path / "out.json"
    pairs_json.write_pairs(path, PAIRS)
    lines = path.read_text(encoding="utf-8").splitlines()
    assert sum('"source": ' in line for line in lines) == len(PAIRS)


def test_empty_pair_list_round_trips(tmp_path):
    path = tmp_path / "empty.json"
    pairs_json.write_pairs(path, [])
    assert pairs_json.read_pairs(path) == []


def test_the_demo_pairs_file_reads():
    import pathlib

    example = pathlib.Path(__file__).resolve().parents[2] / "examples" / "cow_triceratops.json"
    pairs = pairs_json.read_pairs(example)
    assert pairs[0] == {"source": 1156, "target": 409, "name": "snout"} and len(pairs) == 7


def test_name_is_optional():
    assert pairs_json.parse_pairs({"pairs": [{"source": 1, "target": 2}]}) == [{"source": 1, "target": 2, "name": ""}]


@pytest.mark.parametrize("text, expected", [
    ("{not json", "not valid JSON (line 1, column 2"),
    ('[{"source": 1, "target": 2}]', 'expected {"pairs"'),
    ('{"pairs": {"source": 1}}', 'expected {"pairs"'),
    ('{"pairs": [7]}', "pair 1: expected an object"),
    ('{"pairs": [{"source": 1, "target": 2}, {"target": 2, "name": "hoof"}]}',
     "pair 2 ('hoof'): \"source\" vertex index is missing"),
    ('{"pairs": [{"source": 1, "target": -4}]}', "pair 1: \"target\" must be a vertex index (an integer >= 0), not -4"),
    ('{"pairs": [{"source": 1.5, "target": 2}]}', "not 1.5"),
    ('{"pairs": [{"source": true, "target": 2}]}', "not True"),
    ('{"pairs": [{"source": "12", "target": 2}]}', "not '12'"),
    ('{"pairs": [{"source": 1, "target": 2, "name": 5}]}', '"name" must be a string'),
    ('{"pairs": [{"source": 1, "target": 2}, {"source": 1, "target": 3, "name": "ear"}]}',
     "pair 1 and pair 2 ('ear') use the same source vertex 1"),
    ('{"pairs": [{"source": 1, "target": 2}, {"source": 4, "target": 2}]}', "use the same target vertex 2"),
])
def test_bad_files_name_the_file_the_pair_and_the_problem(tmp_path, text, expected):
    path = write_text(tmp_path, text)
    with pytest.raises(PairsError) as error:
        pairs_json.read_pairs(path)
    assert str(error.value).startswith(str(path) + ": "), error.value
    assert expected in str(error.value), error.value


def test_missing_and_binary_files_are_pairs_errors(tmp_path):
    with pytest.raises(PairsError, match="cannot read the pairs file"):
        pairs_json.read_pairs(tmp_path / "absent.json")
    binary = tmp_path / "binary.json"
    binary.write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(PairsError, match="not a text file"):
        pairs_json.read_pairs(binary)


def test_unwritable_path_is_a_pairs_error(tmp_path):
    with pytest.raises(PairsError, match="cannot write the pairs file"):
        pairs_json.write_pairs(tmp_path / "no" / "such" / "dir.json", PAIRS)


def test_check_indices_names_the_object_and_its_vertex_count():
    pairs_json.check_indices(PAIRS, 13, 341)
    with pytest.raises(PairsError, match=r"pair 1 \('nose'\): target vertex 340 does not exist on 'Tri' "
                                         r"\(it has 340 vertices\)"):
        pairs_json.check_indices(PAIRS, 13, 340, "Cow", "Tri")
    with pytest.raises(PairsError, match="source vertex 12 does not exist on 'Cow'"):
        pairs_json.check_indices(PAIRS, 12, 1000, "Cow", "Tri")


@pytest.mark.parametrize("name, mirrored", [
    ("Left ear", "Right ear"), ("right hoof", "left hoof"), ("FRONT LEFT FOOT", "FRONT RIGHT FOOT"),
    ("hand.L", "hand.R"), ("hand_r", "hand_l"), ("L.eye", "R.eye"), ("hoof-R", "hoof-L"), ("eye L", "eye R"),
    ("handLeft", "handRight"), ("nose", "nose (mirror)"), ("Lip", "Lip (mirror)"), ("leftover", "leftover (mirror)"),
    ("", "pair (mirror)"),
])
def test_mirror_names(name, mirrored):
    assert pairs_json.mirror_name(name) == mirrored


def grid_points():
    """A symmetric point set: x in {-2..2}, so vertex x = 0 lies on the plane; shuffled so that mirrors are not
    neighbours in index order."""
    points = np.array([(x, y, z) for x in range(-2, 3) for y in range(3) for z in range(2)], dtype=np.float64)
    order = np.random.default_rng(7).permutation(len(points))
    return points[order]


def index_of(points, position):
    return int(np.flatnonzero(np.all(points == np.asarray(position, dtype=np.float64), axis=1))[0])


def test_mirror_adds_the_pair_on_the_other_side():
    source, target = grid_points(), grid_points() * 3.0
    pair = {"source": index_of(source, (2, 1, 0)), "target": index_of(target, (3, 0, 3)), "name": "left ear"}
    result = pairs_json.mirror_pairs([pair], source, target)
    assert result.added == [1] and result.skipped == []
    mirrored = result.pairs[1]
    assert source[mirrored["source"]].tolist() == [-2, 1, 0]
    assert target[mirrored["target"]].tolist() == [-3, 0, 3]
    assert mirrored["name"] == "right ear"
    assert result.pairs[0] == pair


def test_mirror_snaps_to_the_nearest_vertex_and_leaves_the_input_alone():
    source = grid_points()
    source[index_of(source, (-2, 1, 0))] += (0.01, 0.004, 0)  # a slightly asymmetric mesh still mirrors
    pairs = [{"source": index_of(source, (2, 1, 0)), "target": index_of(source, (1, 2, 1)), "name": "hoof.L"}]
    before = [dict(p) for p in pairs]
    result = pairs_json.mirror_pairs(pairs, source, source)
    assert pairs == before
    assert result.pairs[1]["source"] == index_of(source, (-1.99, 1.004, 0))
    assert result.pairs[1]["name"] == "hoof.R"


def test_mirror_skips_pairs_on_the_plane_and_existing_mirrors():
    source, target = grid_points(), grid_points()
    on_plane = {"source": index_of(source, (0, 1, 1)), "target": index_of(target, (0, 2, 0)), "name": "nose"}
    left = {"source": index_of(source, (1, 0, 0)), "target": index_of(target, (2, 2, 1)), "name": "Left"}
    right = {"source": index_of(source, (-1, 0, 0)), "target": index_of(target, (-2, 2, 1)), "name": "Right"}
    half = {"source": index_of(source, (0, 0, 1)), "target": index_of(target, (1, 1, 1)), "name": "half"}
    result = pairs_json.mirror_pairs([on_plane, left, right, half], source, target)
    assert result.added == [] and result.pairs == [on_plane, left, right, half]
    reasons = dict(result.skipped)
    assert reasons[0] == "on the symmetry plane" and reasons[3] == "on the symmetry plane"
    assert reasons[1] == reasons[2] == "its mirror is already paired"


def test_mirroring_twice_adds_nothing_more():
    source, target = grid_points(), grid_points()
    pairs = [{"source": index_of(source, (2, 0, 0)), "target": index_of(target, (1, 1, 0)), "name": "a"}]
    once = pairs_json.mirror_pairs(pairs, source, target)
    twice = pairs_json.mirror_pairs(once.pairs, source, target)
    assert len(once.pairs) == 2 and twice.pairs == once.pairs and twice.added == []


def test_mirror_across_the_bounding_box_centre_of_a_mesh_off_the_origin():
    source, target = grid_points() + (5.0, 0, 0), grid_points()  # the source lies all on one side of x = 0
    pairs = [{"source": index_of(source, (6, 1, 1)), "target": index_of(target, (1, 1, 1)), "name": "x"}]
    result = pairs_json.mirror_pairs(pairs, source, target, axis="X")
    assert result.planes["source"] == (0, 5.0, 1.0) and result.planes["target"] == (0, 0.0, 1.0)
    assert source[result.pairs[1]["source"]].tolist() == [4, 1, 1]


def lopsided_points():
    """A point set symmetric across no axis-aligned plane: random points, not reflections of each other."""
    return np.random.default_rng(3).uniform(-1.0, 1.0, (60, 3)) * (1.0, 2.0, 3.0)


def test_mirror_refuses_a_mesh_that_is_not_symmetric():
    source, target = lopsided_points(), grid_points()
    pairs = [{"source": 4, "target": index_of(target, (1, 1, 1)), "name": "x"}]
    with pytest.raises(PairsError, match=r"^'Blob' is not symmetric across X, Y or Z \('Blob': at best \d+% of its "
                                         r"vertices have a mirror image"):
        pairs_json.mirror_pairs(pairs, source, target, source_name="Blob", target_name="Grid")
    with pytest.raises(PairsError, match=r"^neither mesh is symmetric across X, Y or Z \('A': .*; 'B': .*nothing to"):
        pairs_json.mirror_pairs(pairs, source, lopsided_points() * 2, source_name="A", target_name="B")
    blob = lopsided_points()
    symmetric_in_x = np.vstack([blob, blob * (-1, 1, 1)])  # symmetric across X, and only X
    with pytest.raises(PairsError, match=r"^'Half' is not symmetric across Z: \d+% of its vertices have a mirror "
                                         r"image, 80% needed; it is across X \(100%\): choose X or Auto$"):
        pairs_json.mirror_pairs(pairs, grid_points(), symmetric_in_x, axis="Z", source_name="Grid",
                                target_name="Half")
    with pytest.raises(PairsError, match="mirror axis 'W'"):
        pairs_json.mirror_pairs(pairs, grid_points(), grid_points(), axis="W")


def test_a_pair_without_a_symmetric_vertex_is_skipped_with_the_reason():
    source, target = grid_points(), grid_points()
    source = np.vstack([source, [(2.5, 1.0, 0.5)]])  # a lone vertex: the mesh is still symmetric overall
    pairs = [{"source": len(source) - 1, "target": index_of(target, (1, 1, 1)), "name": "wart"}]
    result = pairs_json.mirror_pairs(pairs, source, target, axis="X")
    assert result.added == [] and "source: no vertex within" in result.skipped[0][1]
    assert "symmetric across X" in result.skipped[0][1]


def test_mirror_checks_indices_first():
    with pytest.raises(PairsError, match="source vertex 99 does not exist"):
        pairs_json.mirror_pairs([{"source": 99, "target": 0, "name": ""}], grid_points(), grid_points())


def blender_axes(vertices):
    """OFF files of the data set are Y up with the animal along X and its symmetry plane z = 0; in Blender's
    convention (symmetry plane x = 0) the same mesh is (z, x, y), a rotation, so indices are unchanged."""
    return vertices[:, [2, 0, 1]]


def test_mirror_on_the_real_cow_and_triceratops(data_dir):
    from meshmorph import api

    cow = blender_axes(api.read_mesh(data_dir / "cow.off").vertices)
    triceratops = blender_axes(api.read_mesh(data_dir / "triceratops.off").vertices)
    example = data_dir.parents[1] / "examples" / "cow_triceratops.json"
    pairs = pairs_json.read_pairs(example)
    result = pairs_json.mirror_pairs(pairs, cow, triceratops)
    reasons = {pairs[k]["name"]: reason for k, reason in result.skipped}
    # Snout and tail lie on the symmetry plane, the feet come in left/right couples already; the one horn picked
    # gains its twin on the other side of the head.
    paired = "its mirror is already paired"
    assert reasons == {"snout": "on the symmetry plane", "tail": "on the symmetry plane", "front right foot": paired,
                       "front left foot": paired, "hind right foot": paired, "hind left foot": paired}
    assert [result.pairs[k]["name"] for k in result.added] == ["horn (mirror)"]
    horn, twin = pairs[-1], result.pairs[-1]
    assert cow[twin["source"]][0] * cow[horn["source"]][0] < 0 and triceratops[twin["target"]][0] > 0
    assert np.allclose(cow[twin["source"]], cow[horn["source"]] * (-1, 1, 1), atol=0.02)
    pairs_json.check_unique(result.pairs)
    # Mirroring a single foot recovers the vertex on the other side within the data set's symmetry.
    right = next(p for p in pairs if p["name"] == "front right foot")
    left = next(p for p in pairs if p["name"] == "front left foot")
    only = pairs_json.mirror_pairs([right], cow, triceratops)
    assert only.added == [1] and only.pairs[1]["name"] == "front left foot"
    mirrored = only.pairs[1]
    gap = np.linalg.norm(cow[mirrored["source"]] - cow[left["source"]]) / np.ptp(cow, axis=0).max()
    assert gap < 0.1, gap


def batch_axes(vertices):
    """The same files as batch.py and Blender's OBJ importer turn them, Y up to Z up, (x, y, z) -> (x, -z, y): the
    symmetry plane z = 0 of the file becomes y = 0, the cow as the add-on's users see it."""
    return vertices[:, [0, 2, 1]] * (1.0, -1.0, 1.0)


@pytest.mark.parametrize("turn, axis", [(blender_axes, 0), (batch_axes, 1), (lambda v: v, 2)])
def test_symmetry_plane_of_the_real_meshes(data_dir, turn, axis):
    from meshmorph import api

    for name in ("cow", "triceratops"):
        vertices = turn(api.read_mesh(data_dir / f"{name}.off").vertices)
        plane = pairs_json.symmetry_plane(vertices)
        assert plane.axis == axis and plane.score > 0.95, (name, plane)
        others = [pairs_json.symmetry_plane(vertices, a).score for a in range(3) if a != axis]
        assert max(others) < 0.5, (name, others)  # the margin the 80% threshold relies on


def test_mirror_on_the_cow_as_imported_and_a_target_symmetric_across_another_axis(data_dir):
    from meshmorph import api

    cow = batch_axes(api.read_mesh(data_dir / "cow.off").vertices)  # symmetric across Y
    triceratops = blender_axes(api.read_mesh(data_dir / "triceratops.off").vertices)  # across X
    example = {p["name"]: p for p in pairs_json.read_pairs(data_dir.parents[1] / "examples" / "cow_triceratops.json")}
    pairs = [example[name] for name in ("horn", "front right foot", "hind right foot")]
    with pytest.raises(PairsError, match=r"'cow' is not symmetric across X: .* it is across Y \(100%\)"):
        pairs_json.mirror_pairs(pairs, cow, triceratops, axis="X", source_name="cow", target_name="triceratops")
    result = pairs_json.mirror_pairs(pairs, cow, triceratops, axis="AUTO")
    assert (result.planes["source"].axis, result.planes["target"].axis) == (1, 0), result.planes
    assert result.added == [3, 4, 5] and result.skipped == [], result.skipped
    assert [result.pairs[k]["name"] for k in result.added] == ["horn (mirror)", "front left foot", "hind left foot"]
    for k, pair in enumerate(pairs):
        twin = result.pairs[result.added[k]]
        for points, vertex, mirror, flip in ((cow, pair["source"], twin["source"], (1, -1, 1)),
                                             (triceratops, pair["target"], twin["target"], (-1, 1, 1))):
            scale = np.linalg.norm(np.ptp(points, axis=0))
            assert points[vertex] @ (np.array(flip) - 1) != 0  # off the plane: a real twin, not the vertex itself
            assert np.linalg.norm(points[mirror] - points[vertex] * flip) < 0.02 * scale, (pair, twin)
    # The feet were left/right couples in the example: the mirrors found are the very vertices paired there.
    for name, twin_name in (("front right foot", "front left foot"), ("hind right foot", "hind left foot")):
        twin = next(result.pairs[k] for k in result.added if result.pairs[k]["name"] == twin_name)
        gap = np.linalg.norm(cow[twin["source"]] - cow[example[twin_name]["source"]]) / np.ptp(cow, axis=0).max()
        assert gap < 0.1, (name, gap)
