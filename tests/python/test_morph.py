"""The morph as one call, from Python and from the command line, on cow and triceratops."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

from conftest import grid_disk
from meshmorph import api

ROOT = pathlib.Path(__file__).resolve().parents[2]
PAIRS = ROOT / "examples" / "cow_triceratops.json"
CLI = os.environ.get("MESHMORPH_CLI", str(ROOT / "build/native/meshmorph"))


@pytest.fixture(scope="module")
def meshes(data_dir):
    return api.read_mesh(data_dir / "cow.off"), api.read_mesh(data_dir / "triceratops.off")


def test_morph_gives_one_mesh_in_both_shapes(meshes):
    cow, tri = meshes
    pairs = json.loads(PAIRS.read_text())["pairs"]
    stages = []
    result = api.morph(cow.vertices, cow.faces, tri.vertices, tri.faces, pairs, method="thesis",
                       progress=lambda fraction, stage: stages.append((fraction, stage)))
    F = result["faces"]
    for shape in ("source", "target"):
        report = api.info(result[shape], F)
        assert report["topology"] == "sphere" and report["degenerate_faces"] == 0, report["reasons"]
    # t = 1 is the target itself: its vertices come first, unchanged, the rest on its edges.
    assert np.array_equal(result["target"][:len(tri.vertices)], tri.vertices)
    # Feature pairs correspond: the metamesh vertex of each target feature sits on the source feature.
    for p in pairs:
        assert np.linalg.norm(result["source"][p["target"]] - cow.vertices[p["source"]]) < 1e-9, p["name"]
    r = result["report"]
    assert r["domain"] == "sphere" and r["alignment"]["landmark_gap"] < 1e-9
    # About as many vertices as both inputs (the thesis, Table VI.1: "in most of the cases" no more).
    assert r["metamesh"]["vertices"] == len(result["source"]) <= 1.05 * (len(cow.vertices) + len(tri.vertices))
    assert set(r["seconds"]) >= {"validate", "parameterize", "align", "metamesh", "total"}
    assert r["parameterization"]["source"]["flipped_faces"] == 0
    assert r["approximation"]["target_hausdorff_percent"] < 1e-6  # t = 1 is the target surface
    assert 0 < r["approximation"]["source_hausdorff_percent"] <= r["metamesh"]["max_error_percent"] + 1e-9 <= 0.5
    # The repairs come first (a clean mesh is left as it is; asked between its steps), then validation.
    order = [s for k, (_, s) in enumerate(stages) if k == 0 or stages[k - 1][1] != s]
    assert order[:2] == ["repair", "validate"] and stages[-1] == (1.0, "done")
    assert [f for f, _ in stages] == sorted(f for f, _ in stages)


def test_common_method_is_fold_free_and_landmark_exact(meshes):
    cow, tri = meshes
    pairs = json.loads(PAIRS.read_text())["pairs"]
    result = api.morph(cow.vertices, cow.faces, tri.vertices, tri.faces, pairs,  # the default method
                       tolerance_percent=0.25, stages=True)
    F = result["faces"]
    for shape in ("source", "target"):
        report = api.info(result[shape], F)
        assert report["topology"] == "sphere", report["reasons"]
    r = result["report"]
    assert r["method"] == "common"
    # No bigger than both inputs together (the size target).
    assert len(result["source"]) <= 1.5 * (len(cow.vertices) + len(tri.vertices))
    c = r["correspondence"]
    assert c["fold_free"] == {"source_domain": True, "target_domain": True}
    assert c["approximation"]["source_max_error_percent"] <= 0.25 + 1e-9
    assert c["approximation"]["target_max_error_percent"] <= 0.25 + 1e-9
    for p in pairs:  # one vertex of T is on both features
        at = np.argmin(np.linalg.norm(result["source"] - cow.vertices[p["source"]], axis=1))
        assert np.linalg.norm(result["source"][at] - cow.vertices[p["source"]]) < 1e-12, p["name"]
        assert np.linalg.norm(result["target"][at] - tri.vertices[p["target"]]) < 1e-12, p["name"]
    assert {"common_source_domain", "common_target_domain"} <= set(result["stages"])
    with pytest.raises(ValueError, match="unknown morph method"):
        api.morph(cow.vertices, cow.faces, tri.vertices, tri.faces, pairs, method="rbf")


def test_morph_can_be_cancelled_and_rejects_bad_input(meshes, data_dir):
    cow, tri = meshes
    pairs = json.loads(PAIRS.read_text())["pairs"]
    with pytest.raises(api.CancelledError):
        api.morph(cow.vertices, cow.faces, tri.vertices, tri.faces, pairs, method="thesis",
                  progress=lambda f, s: s != "align")
    mushroom = api.read_mesh(data_dir / "mushroom.off")
    with pytest.raises(api.InvalidMeshError, match="sphere-like but the target is disk-like"):
        api.morph(cow.vertices, cow.faces, mushroom.vertices, mushroom.faces, [(0, 0)])
    with pytest.raises(api.InvalidPairsError, match="target vertex 99999 does not exist"):
        api.morph(cow.vertices, cow.faces, tri.vertices, tri.faces, [(0, 99999, "nose")])
    V, F = grid_disk(4)
    with pytest.raises(api.InvalidMeshError, match="source: unsupported mesh"):  # without the repairs
        api.morph(V, np.vstack([F, F[:1]]), V, F, [(0, 0)], repair="none")


def test_cli_morph_writes_the_outputs(tmp_path, data_dir):
    out = tmp_path / "morph"
    done = subprocess.run([CLI, "morph", data_dir / "cow.off", data_dir / "triceratops.off", "--pairs", PAIRS,
                           "--out", out, "--frames", "3"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    source, target = api.read_mesh(out / "metamesh_source.obj"), api.read_mesh(out / "metamesh_target.obj")
    assert np.array_equal(source.faces, target.faces)
    middle = api.read_mesh(out / "frame_0001.obj")
    assert np.allclose(middle.vertices, 0.5 * (source.vertices + target.vertices), atol=1e-12)
    report = json.loads((out / "report.json").read_text())
    assert report["metamesh"]["vertices"] == len(source.vertices)
    missing = subprocess.run([CLI, "morph", data_dir / "cow.off", data_dir / "triceratops.off", "--pairs",
                              tmp_path / "none.json", "--out", out], capture_output=True, text=True)
    assert missing.returncode == 3 and "none.json: cannot open the pairs file" in missing.stderr
    mixed = subprocess.run([CLI, "morph", data_dir / "cow.off", data_dir / "mushroom.off", "--pairs", PAIRS,
                            "--out", out], capture_output=True, text=True)
    assert mixed.returncode == 4 and "disk-like" in mixed.stderr


def test_morph_keeps_its_stages_on_request(meshes):
    cow, tri = meshes
    pairs = json.loads(PAIRS.read_text())["pairs"]
    plain = api.morph(cow.vertices, cow.faces, tri.vertices, tri.faces, pairs, method="thesis")
    assert "stages" not in plain
    result = api.morph(cow.vertices, cow.faces, tri.vertices, tri.faces, pairs, stages=True, method="thesis")
    stages = result["stages"]
    assert list(stages) == [f"{side}_{stage}" for side in ("source", "target")
                            for stage in ("simplified", "map", "aligned")]
    assert np.array_equal(result["faces"], plain["faces"])  # keeping the stages changes nothing
    for side, mesh in (("source", cow), ("target", tri)):
        small = stages[f"{side}_simplified"]
        index = small["original_index"]
        assert 900 <= len(index) <= 1100 and np.all(np.diff(index) > 0)
        assert np.array_equal(small["vertices"], mesh.vertices[index])  # collapses keep positions
        report = api.info(small["vertices"], small["faces"])
        assert report["topology"] == "sphere" and report["degenerate_faces"] == 0
        for name in ("map", "aligned"):
            stage = stages[f"{side}_{name}"]
            assert np.array_equal(stage["faces"], mesh.faces)
            assert np.allclose(np.linalg.norm(stage["vertices"], axis=1), 1.0)
    # Before alignment the pairs are apart on the sphere; after it they meet.
    gap = lambda name: max(np.linalg.norm(stages[f"source_{name}"]["vertices"][p["source"]] -
                                          stages[f"target_{name}"]["vertices"][p["target"]]) for p in pairs)
    assert gap("map") > 0.1 and gap("aligned") < 1e-9


def test_disk_morph_stages_have_no_simplified_mesh():
    V, F = grid_disk(8)
    W = V * [1.5, 0.8, 1.0] + [0, 0, 0.2]
    result = api.morph(V, F, W, F, [(0, 0), (40, 40)], stages=True, method="thesis")
    assert sorted(result["stages"]) == ["source_aligned", "source_map", "target_aligned", "target_map"]
    assert np.allclose(result["stages"]["source_map"]["vertices"][:, 2], 0.0)


def test_cli_morph_writes_the_stages(tmp_path, data_dir):
    out = tmp_path / "morph"
    done = subprocess.run([CLI, "morph", data_dir / "cow.off", data_dir / "triceratops.off", "--pairs", PAIRS,
                           "--out", out, "--stages", out / "stages", "--max-error", "0.3", "--method", "thesis"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    cow = api.read_mesh(data_dir / "cow.off")
    aligned = api.read_mesh(out / "stages" / "source_aligned.obj")
    assert np.array_equal(aligned.faces, cow.faces)
    small = api.read_mesh(out / "stages" / "source_simplified.obj")
    index = np.loadtxt(out / "stages" / "source_simplified_index.txt", dtype=int)
    assert np.array_equal(small.vertices, cow.vertices[index])
    report = json.loads((out / "report.json").read_text())
    assert report["metamesh"]["max_error_percent"] == 0.3
    assert report["approximation"]["source_hausdorff_percent"] <= 0.3 + 1e-9
    bad = subprocess.run([CLI, "morph", data_dir / "cow.off", data_dir / "triceratops.off", "--pairs", PAIRS,
                          "--out", out, "--max-error", "-1"], capture_output=True, text=True)
    assert bad.returncode == 2 and "--max-error" in bad.stderr


def test_cli_writes_arap_frames(tmp_path, data_dir):
    out = tmp_path / "arap"
    subprocess.run([CLI, "morph", str(data_dir / "cow.off"), str(data_dir / "triceratops.off"), "--pairs", str(PAIRS),
                    "--out", str(out), "--frames", "3", "--interpolation", "arap"], check=True, capture_output=True)
    source, target = api.read_mesh(out / "metamesh_source.obj"), api.read_mesh(out / "metamesh_target.obj")
    frames = [api.read_mesh(out / f"frame_{k:04d}.obj").vertices for k in range(3)]
    assert np.allclose(frames[0], source.vertices, atol=1e-9) and np.allclose(frames[2], target.vertices, atol=1e-9)
    linear = 0.5 * (source.vertices + target.vertices)
    assert np.abs(frames[1] - linear).max() > 1e-3  # not the blend
    assert json.loads((out / "report.json").read_text())["interpolation"] == "arap"


def without_timings(value):
    """The report with every timing ("seconds" keys, at any depth) left out."""
    if isinstance(value, dict):
        return {k: without_timings(v) for k, v in value.items() if k != "seconds" and not k.startswith("seconds_")}
    if isinstance(value, list):
        return [without_timings(v) for v in value]
    return value


def test_cli_morph_writes_the_same_bytes_twice(tmp_path, data_dir):
    """Determinism (issue 12): the same morph twice writes byte-identical meshes and frames, and the same
    report but for its timings."""
    written = []
    for run in ("a", "b"):
        out = tmp_path / run
        done = subprocess.run([CLI, "morph", data_dir / "cow.off", data_dir / "triceratops.off", "--pairs", PAIRS,
                               "--out", out, "--frames", "2", "--method", "thesis"], capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        report = without_timings(json.loads((out / "report.json").read_text()))
        files = {p.name: p.read_bytes() for p in sorted(out.iterdir()) if p.suffix == ".obj"}
        written.append((files, report))
    assert set(written[0][0]) == {"metamesh_source.obj", "metamesh_target.obj", "frame_0000.obj", "frame_0001.obj"}
    for name, data in written[0][0].items():
        assert data == written[1][0][name], name
    assert written[0][1] == written[1][1]
