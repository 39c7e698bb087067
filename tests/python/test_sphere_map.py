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
