"""Sphere maps (thesis §IV.3): the curvature-driven map is an embedding on every real closed mesh,
checked here independently of the library's own validity count."""

import numpy as np
import pytest

from conftest import grid_disk, icosphere, torus
from meshmorph import api


def independent_check(S, F):
    """Flips by the sign of det(p0, p1, p2) and coverage by the sum of signed solid angles."""
    a, b, c = S[F[:, 0]], S[F[:, 1]], S[F[:, 2]]
    det = np.einsum("ij,ij->i", np.cross(b - a, c - a), a)
    solid = 2 * np.arctan2(det, 1 + np.einsum("ij,ij->i", a, b) + np.einsum("ij,ij->i", b, c) +
                           np.einsum("ij,ij->i", c, a))
    return int(np.count_nonzero(det <= 0)), float(solid.sum())


@pytest.mark.parametrize("name", ["cow", "triceratops", "hand", "homer", "cactus", "blobby", "bull"])
def test_curvature_map_is_an_embedding(data_dir, name):
    mesh = api.read_mesh(data_dir / f"{name}.off")
    result = api.map_to_sphere(mesh.vertices, mesh.faces)
    S = result["S"]
    assert S.shape == mesh.vertices.shape
    assert np.allclose(np.linalg.norm(S, axis=1), 1.0)
    assert result["valid"] and result["flipped_faces"] == 0 and result["degenerate_faces"] == 0
    not_positive, area = independent_check(S, mesh.faces)
    assert not_positive == 0
    assert area == pytest.approx(4 * np.pi, abs=1e-6)
    assert result["inserted_by_candidates"] + result["inserted_by_bisector"] > 0
    assert result["route"]


def test_small_mesh_needs_no_simplification():
    V, F = icosphere(2)
    result = api.map_to_sphere(V * [2.0, 1.0, 0.5], F, coarse_vertices=1000)
    assert result["valid"] and result["coarse_vertices"] == len(V)
    assert independent_check(result["S"], F)[0] == 0


def test_alexa_baseline_reports_its_folds(data_dir):
    mesh = api.read_mesh(data_dir / "dino.off")
    result = api.map_to_sphere(mesh.vertices, mesh.faces, "alexa", allow_folds=True)
    not_positive, _ = independent_check(result["S"], mesh.faces)
    assert result["flipped_faces"] + result["degenerate_faces"] == not_positive
    if not_positive:  # a folded baseline is an error unless folds are allowed
        with pytest.raises(api.Error, match="no valid spherical map"):
            api.map_to_sphere(mesh.vertices, mesh.faces, "alexa")


def test_sphere_map_rejects_other_inputs():
    with pytest.raises(api.InvalidMeshError, match="closed genus-0"):
        api.map_to_sphere(*grid_disk(3))
    with pytest.raises(api.InvalidMeshError, match="genus 1"):
        api.map_to_sphere(*torus())
    with pytest.raises(ValueError, match="unknown sphere map method"):
        api.map_to_sphere(*icosphere(1), method="conformal")


def test_parameterize_chooses_the_domain_and_reports(data_dir):
    mesh = api.read_mesh(data_dir / "mushroom.off")
    P, report = api.parameterize(mesh.vertices, mesh.faces)
    assert report["method"] == "elrp" and report["domain"] == "disk" and report["valid"]
    assert np.all(P[:, 2] == 0) and np.linalg.norm(P[:, :2], axis=1).max() <= 1 + 1e-12
    assert set(report["distortion"]) == {"D_A", "D_S", "D_L_squared"}
    cow = api.read_mesh(data_dir / "cow.off")
    S, report = api.parameterize(cow.vertices, cow.faces)
    assert report["method"] == "curvature" and report["domain"] == "sphere" and report["valid"]
    assert report["distortion"]["AD"] > 0 and report["distortion"]["SD"] > 0
    assert independent_check(S, cow.faces)[0] == 0
    with pytest.raises(api.InvalidMeshError, match="but this mesh is closed"):
        api.parameterize(cow.vertices, cow.faces, "elrp")


def test_cli_param_writes_the_map_in_input_order(tmp_path, data_dir):
    import json
    import os
    import subprocess
    cli = os.environ.get("MESHMORPH_CLI", "build/native/meshmorph")
    out, report = tmp_path / "cow_sphere.obj", tmp_path / "r.json"
    done = subprocess.run([cli, "param", data_dir / "cow.off", "--out", out, "--report", report],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    written = api.read_mesh(out)
    cow = api.read_mesh(data_dir / "cow.off")
    assert np.array_equal(written.faces, cow.faces)
    assert np.allclose(np.linalg.norm(written.vertices, axis=1), 1.0)
    assert json.loads(report.read_text())["flipped_faces"] == 0
    folded = subprocess.run([cli, "param", data_dir / "three_peaks.off", "--method", "harmonic", "--out",
                             tmp_path / "tp.obj"], capture_output=True, text=True)
    assert folded.returncode == 5 and "folds" in folded.stderr
