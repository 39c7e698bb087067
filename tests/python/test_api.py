"""The Python interface on numpy arrays: validation, normalization, simplification, I/O, errors."""

import numpy as np
import pytest

from conftest import canonical_faces, grid_disk, icosphere, torus
from meshmorph import api


def test_icosphere_is_a_sphere():
    V, F = icosphere(2)
    report = api.info(V, F)
    assert report["topology"] == "sphere"
    assert report["vertices"] == 162 and report["faces"] == 320
    assert report["euler_characteristic"] == 2 and report["genus"] == 0
    assert report["manifold"] and report["consistently_oriented"]
    assert report["reasons"] == []


def test_grid_is_a_disk():
    V, F = grid_disk(6)
    report = api.info(V, F)
    assert report["topology"] == "disk"
    assert report["boundary_loops"] == 1 and report["euler_characteristic"] == 1


@pytest.mark.parametrize("make, field, expected, reason_word", [
    (lambda: torus(), "genus", 1, "genus"),
    (lambda: (icosphere(1)[0], np.vstack([icosphere(1)[1][:1][:, ::-1], icosphere(1)[1][1:]])),
     "inconsistent_edges", 3, "orientation"),
    (lambda: (np.vstack([icosphere(1)[0], icosphere(1)[0] + 3]),
              np.vstack([icosphere(1)[1], icosphere(1)[1] + 42])), "components", 2, "pieces"),
    (lambda: (np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1.0]]),
              np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])), "non_manifold_edges", 1, "more than two faces"),
])
def test_unsupported_meshes_say_why(make, field, expected, reason_word):
    V, F = make()
    report = api.info(V, F)
    assert report["topology"] == "unsupported"
    assert report[field] == expected
    assert any(reason_word in reason for reason in report["reasons"]), report["reasons"]
    with pytest.raises(api.InvalidMeshError, match="thing: unsupported mesh"):
        api.require_supported(report, "thing")


def test_sphere_with_two_holes_is_unsupported():
    V, F = icosphere(2)
    report = api.info(V, F[2:-2])  # one hole at each end of the face list, far apart
    assert report["boundary_loops"] == 2
    assert report["topology"] == "unsupported"


def test_non_finite_and_empty_input():
    V, F = icosphere(1)
    V = V.copy()
    V[5, 1] = np.nan
    V[7, 0] = np.inf
    report = api.info(V, F)
    assert report["non_finite_coordinates"] == 2
    assert report["topology"] == "unsupported"
    empty = api.info(np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int32))
    assert empty["topology"] == "unsupported" and "the mesh has no faces" in empty["reasons"]


def test_shape_and_dtype_errors_are_value_errors():
    V, F = icosphere(1)
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        api.info(V[:, :2], F)
    with pytest.raises(ValueError, match="integer"):
        api.info(V, F.astype(float))
    with pytest.raises(ValueError):
        api.simplify(V, F, 2)


def test_normalization_round_trip_and_frame():
    rng = np.random.default_rng(7)
    V, _ = icosphere(2)
    V = V * np.array([3.0, 1.5, 0.5]) + rng.normal(scale=0.01, size=V.shape)
    norm = api.normalize(V)
    Vn = norm.apply(V)
    assert np.allclose(Vn.mean(axis=0), 0, atol=1e-12)
    assert np.isclose(np.linalg.norm(Vn, axis=1).max(), 1.0)
    cov = np.cov(Vn.T, bias=True)
    assert np.allclose(cov - np.diag(np.diag(cov)), 0, atol=1e-12)
    assert np.all(np.diff(np.diag(cov)) <= 0)
    assert np.isclose(np.linalg.det(norm.rotation), 1.0)
    assert np.allclose(norm.invert(Vn), V, atol=1e-12)


def test_normalization_ignores_a_rigid_motion(data_dir):
    mesh = api.read_mesh(data_dir / "cow.off")
    angle = 0.7
    R = np.array([[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0], [0, 0, 1]])
    moved = 4.0 * mesh.vertices @ R.T + np.array([10.0, -2.0, 5.0])
    a = api.normalize(mesh.vertices).apply(mesh.vertices)
    b = api.normalize(moved).apply(moved)
    assert np.allclose(a, b, atol=1e-9)


def test_normalization_errors():
    with pytest.raises(api.InvalidMeshError):
        api.normalize(np.zeros((0, 3)))
    with pytest.raises(api.InvalidMeshError, match="one point"):
        api.normalize(np.ones((4, 3)))


@pytest.mark.parametrize("name, target", [("cow.off", 600), ("armadillo.off", 1000), ("mushroom.off", 500)])
def test_simplify_real_mesh_keeps_topology_and_features(data_dir, name, target):
    mesh = api.read_mesh(data_dir / name)
    before = api.info(mesh.vertices, mesh.faces)
    keep = [0, 17, len(mesh.vertices) // 2, len(mesh.vertices) - 1]
    result = api.simplify(mesh.vertices, mesh.faces, target, keep=keep)
    assert len(result.vertices) == target and result.reached_target
    after = api.info(result.vertices, result.faces)
    for field in ("topology", "euler_characteristic", "boundary_loops", "genus", "manifold", "consistently_oriented"):
        assert after[field] == before[field], field
    assert set(keep) <= set(result.original_index.tolist())
    assert np.all(np.diff(result.original_index) > 0)
    assert np.array_equal(result.vertices, mesh.vertices[result.original_index])
    assert len(result.collapses) == len(mesh.vertices) - target
    assert canonical_faces(api.replay_vertex_splits(result)) == canonical_faces(mesh.faces)


def test_partial_replay_is_a_valid_mesh_with_more_vertices(data_dir):
    mesh = api.read_mesh(data_dir / "triceratops.off")
    result = api.simplify(mesh.vertices, mesh.faces, 300)
    faces = api.replay_vertex_splits(result, count=200)
    used = np.unique(faces)
    assert len(used) == 500
    report = api.info(mesh.vertices[used], np.searchsorted(used, faces))
    assert report["topology"] == "sphere"


def test_progress_is_called_and_can_cancel():
    V, F = icosphere(4)
    seen = []
    api.simplify(V, F, 500, progress=lambda fraction: seen.append(fraction))
    assert seen and all(0 <= f <= 1 for f in seen) and seen == sorted(seen)
    with pytest.raises(api.CancelledError):
        api.simplify(V, F, 500, progress=lambda fraction: fraction < 0.3)

    def broken(fraction):
        raise KeyError("from the callback")

    with pytest.raises(KeyError, match="from the callback"):
        api.simplify(V, F, 500, progress=broken)


def test_simplify_rejects_bad_input():
    V, F = torus()
    with pytest.raises(api.InvalidMeshError, match="genus 1"):
        api.simplify(V, F, 50)
    V, F = icosphere(2)
    with pytest.raises(api.InvalidMeshError, match="does not exist"):
        api.simplify(V, F, 50, keep=[10_000])
