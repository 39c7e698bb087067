"""Disk maps (thesis §IV.2): convex-combination maps of the real disk-like meshes never fold."""

import json

import numpy as np
import pytest

from conftest import DATA_DIR, grid_disk, icosphere
from meshmorph import api

DISKS = ["mushroom", "nefertiti", "mannequin-devil", "lion-head", "three_peaks", "cylinder", "patch-01", "plane"]


def signed_areas(uv, faces):
    a, b, c = uv[faces[:, 0]], uv[faces[:, 1]], uv[faces[:, 2]]
    return 0.5 * ((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0])


@pytest.mark.parametrize("method", ["elrp", "tutte", "mvc"])
@pytest.mark.parametrize("name", DISKS)
def test_convex_combination_maps_are_embeddings(data_dir, name, method):
    mesh = api.read_mesh(data_dir / f"{name}.off")
    result = api.map_to_disk(mesh.vertices, mesh.faces, method)
    uv, boundary = result["uv"], result["boundary"]
    areas = signed_areas(uv, mesh.faces)
    assert result["flipped_faces"] == int(np.count_nonzero(areas < 0)) == 0
    assert result["degenerate_faces"] == 0
    # Orientation and degree: the faces tile the disk exactly once.
    assert np.isclose(areas.sum(), np.abs(signed_areas(uv[boundary], np.array(
        [[0, k, k + 1] for k in range(1, len(boundary) - 1)]))).sum(), rtol=1e-9)
    assert np.allclose(np.linalg.norm(uv[boundary], axis=1), 1.0)
    interior = np.setdiff1d(np.arange(len(uv)), boundary)
    assert np.all(np.linalg.norm(uv[interior], axis=1) < 1.0)
    report = api.info(mesh.vertices, mesh.faces)
    assert len(boundary) == len(set(boundary)) and report["boundary_loops"] == 1


def test_elrp_interior_vertices_are_length_weighted_averages():
    V, F = grid_disk(6)
    rng = np.random.default_rng(3)
    V = V + np.c_[rng.normal(scale=0.02, size=(len(V), 2)), rng.normal(scale=0.1, size=len(V))]
    result = api.map_to_disk(V, F, "elrp")
    uv, boundary = result["uv"], set(result["boundary"])
    neighbours = {}
    for f in F:
        for k in range(3):
            neighbours.setdefault(f[k], set()).update({f[(k + 1) % 3], f[(k + 2) % 3]})
    for i, ring in neighbours.items():
        if i in boundary:
            continue
        ring = sorted(ring)
        w = np.linalg.norm(V[ring] - V[i], axis=1)
        assert np.allclose(uv[i], (w[:, None] * uv[ring]).sum(0) / w.sum(), atol=1e-10)  # IV.44


def test_disk_map_is_scale_and_rotation_invariant(data_dir):
    mesh = api.read_mesh(data_dir / "nefertiti.off")
    a = api.map_to_disk(mesh.vertices, mesh.faces)["uv"]
    b = api.map_to_disk(7.5 * mesh.vertices[:, [1, 2, 0]] + 3.0, mesh.faces)["uv"]
    assert np.allclose(a, b, atol=1e-9)


def test_harmonic_weights_can_fold_on_real_meshes(data_dir):
    # Cotangent weights go negative on obtuse triangles (IV.19), so this baseline is not a bijection:
    # the counts must show it rather than hide it.
    mesh = api.read_mesh(data_dir / "three_peaks.off")
    result = api.map_to_disk(mesh.vertices, mesh.faces, "harmonic")
    assert result["flipped_faces"] == int(np.count_nonzero(signed_areas(result["uv"], mesh.faces) < 0)) > 0


def test_disk_map_rejects_other_inputs():
    V, F = icosphere(1)
    with pytest.raises(api.InvalidMeshError, match="one boundary loop"):
        api.map_to_disk(V, F)
    with pytest.raises(ValueError, match="unknown disk map method"):
        api.map_to_disk(*grid_disk(2), "lscm")
