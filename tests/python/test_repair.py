"""api.repair_mesh and api.morph(repair=...): repairs with notes and index maps, from Python."""

import json
import pathlib

import numpy as np
import pytest

from conftest import icosphere
from meshmorph import api

ROOT = pathlib.Path(__file__).resolve().parents[2]
PAIRS = json.loads((ROOT / "examples" / "cow_triceratops.json").read_text())["pairs"]


@pytest.fixture(scope="module")
def meshes(data_dir):
    return api.read_mesh(data_dir / "cow.off"), api.read_mesh(data_dir / "triceratops.off")


def test_a_clean_mesh_comes_back_identical():
    V, F = icosphere(2)
    out = api.repair_mesh(V, F)
    assert not out["changed"] and out["report"]["notes"] == []
    assert np.array_equal(out["vertices"], V) and np.array_equal(out["faces"], F)
    assert np.array_equal(out["input_vertex"], np.arange(len(V)))
    assert np.array_equal(out["output_vertex"], np.arange(len(V)))


def test_an_inside_out_sphere_is_turned_outward():
    V, F = icosphere(2)
    out = api.repair_mesh(V, F[:, [0, 2, 1]])
    assert out["report"]["turned_outward"]
    assert api.signed_volume(out["vertices"], out["faces"]) > 0
    assert any("inside out" in note for note in out["report"]["notes"])


def test_holes_are_filled_only_when_asked_and_marked(meshes):
    cow, _ = meshes
    F = cow.faces[~np.isin(cow.faces, [0, 1000, 2000]).any(axis=1)]
    assert api.info(cow.vertices, F)["boundary_loops"] == 3
    assert api.repair_mesh(cow.vertices, F)["report"]["holes_filled"] == 0
    closed = api.repair_mesh(cow.vertices, F, level="fill-holes")
    assert api.info(closed["vertices"], closed["faces"])["topology"] == "sphere"
    assert closed["filled"].dtype == bool and closed["filled"].sum() == closed["report"]["fill_faces"] > 0
    disk = api.repair_mesh(cow.vertices, F, level="fill-holes", holes="all-but-largest")
    assert api.info(disk["vertices"], disk["faces"])["topology"] == "disk"
    # Every input vertex that stays sits where it was.
    kept = disk["output_vertex"] >= 0
    assert np.array_equal(disk["vertices"][disk["output_vertex"][kept]], cow.vertices[kept])
    with pytest.raises(ValueError, match="hole filling"):
        api.repair_mesh(cow.vertices, F, holes="some")
    with pytest.raises(ValueError, match="repair level"):
        api.repair_mesh(cow.vertices, F, level="all")


def test_morph_repairs_by_default_and_says_so(meshes):
    cow, tri = meshes
    inside_out = cow.faces[:, [0, 2, 1]]
    result = api.morph(cow.vertices, inside_out, tri.vertices, tri.faces, PAIRS)
    assert any("inside out" in note for note in result["report"]["notes"]["source"])
    assert result["report"]["notes"]["target"] == []
    # The pairs meet: the metamesh vertex at each target feature lies on its source feature.
    diagonal = np.linalg.norm(cow.vertices.max(0) - cow.vertices.min(0))
    for pair in PAIRS:
        v = np.argmin(np.linalg.norm(result["target"] - tri.vertices[pair["target"]], axis=1))
        assert np.linalg.norm(result["source"][v] - cow.vertices[pair["source"]]) < 1e-3 * diagonal, pair["name"]
    with pytest.raises(ValueError, match="repair level"):
        api.morph(cow.vertices, cow.faces, tri.vertices, tri.faces, PAIRS, repair="everything")


def test_morph_fills_holes_on_request(meshes):
    cow, tri = meshes
    F = cow.faces[~np.isin(cow.faces, [0, 1000, 2000]).any(axis=1)]
    with pytest.raises(api.InvalidMeshError, match="fill-holes"):
        api.morph(cow.vertices, F, tri.vertices, tri.faces, PAIRS)
    with pytest.raises(api.InvalidMeshError, match="boundary loops"):
        api.morph(cow.vertices, F, tri.vertices, tri.faces, PAIRS, repair="none")
    result = api.morph(cow.vertices, F, tri.vertices, tri.faces, PAIRS, repair="fill-holes")
    assert any("filled 3 of its 3 holes" in note for note in result["report"]["notes"]["source"])
    assert result["report"]["repair"]["source"]["holes_filled"] == 3


def test_cli_repairs_and_says_so(tmp_path, meshes):
    import os
    import subprocess

    cli = os.environ.get("MESHMORPH_CLI", str(ROOT / "build/native/meshmorph"))
    cow, tri = meshes
    inside_out = tmp_path / "inside_out.off"
    api.write_mesh(inside_out, cow.vertices, cow.faces[:, [0, 2, 1]])
    target = tmp_path / "tri.off"
    api.write_mesh(target, tri.vertices, tri.faces)
    pairs = ROOT / "examples" / "cow_triceratops.json"
    done = subprocess.run([cli, "morph", inside_out, target, "--pairs", pairs, "--out", tmp_path / "out"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert f"{inside_out}: the faces pointed inward" in done.stdout, done.stdout
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    assert any("inside out" in note for note in report["notes"]["source"])
    refused = subprocess.run([cli, "morph", inside_out, target, "--pairs", pairs, "--out", tmp_path / "out",
                              "--repair", "all"], capture_output=True, text=True)
    assert refused.returncode == 2 and len(refused.stderr.strip().splitlines()) == 1
    assert "--repair must be none, safe or fill-holes" in refused.stderr
