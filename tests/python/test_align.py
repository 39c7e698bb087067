"""Feature alignment (thesis §V.5): both maps warp until every pair meets, and neither folds."""

import numpy as np
import pytest

from conftest import grid_disk, icosphere
from meshmorph import api

# Cow and triceratops (libcgal-demo), found by their extremes in the files' own frames (both face +x,
# y up): snout, tail, the lowest vertex of each quarter (feet), the highest (horn).
COW_TRICERATOPS = [(1156, 409, "snout"), (2334, 2148, "tail"), (2125, 1366, "front right foot"),
                   (771, 1239, "front left foot"), (2255, 1342, "hind right foot"), (901, 1263, "hind left foot"),
                   (1294, 1181, "horn")]


def folds_on_sphere(S, F):
    a, b, c = S[F[:, 0]], S[F[:, 1]], S[F[:, 2]]
    return int(np.count_nonzero(np.einsum("ij,ij->i", np.cross(b - a, c - a), a) <= 0))


@pytest.fixture(scope="module")
def cow_and_triceratops(data_dir):
    cow, tri = api.read_mesh(data_dir / "cow.off"), api.read_mesh(data_dir / "triceratops.off")
    return cow, api.parameterize(cow.vertices, cow.faces)[0], tri, api.parameterize(tri.vertices, tri.faces)[0]


def test_real_pairs_meet_without_folds(cow_and_triceratops):
    cow, Sc, tri, St = cow_and_triceratops
    result = api.align_features(Sc, cow.faces, St, tri.faces, COW_TRICERATOPS)
    for which, faces in (("source", cow.faces), ("target", tri.faces)):
        S = result[which]
        assert np.allclose(np.linalg.norm(S, axis=1), 1.0)
        assert folds_on_sphere(S, faces) == 0
        assert 0 < result[f"{which}_warp"]["fss_min"] <= result[f"{which}_warp"]["fss_mean"] <= 1
    gaps = [np.linalg.norm(result["source"][s] - result["target"][t]) for s, t, _ in COW_TRICERATOPS]
    assert max(gaps) < 1e-9 and result["landmark_gap"] == pytest.approx(max(gaps), abs=1e-15)
    assert result["source_warp"]["dis_percent"] < 1e-9


def test_moving_only_the_source(cow_and_triceratops):
    cow, Sc, tri, St = cow_and_triceratops
    result = api.align_features(Sc, cow.faces, St, tri.faces, COW_TRICERATOPS[:3], meet_at_midpoint=False)
    assert np.array_equal(result["target"], St)
    for s, t, _ in COW_TRICERATOPS[:3]:
        assert np.linalg.norm(result["source"][s] - St[t]) < 1e-9
    assert folds_on_sphere(result["source"], cow.faces) == 0


def test_disk_maps_align_inside_the_disk():
    V, F = grid_disk(10)
    P, report = api.parameterize(V, F)
    bent = V.copy()
    bent[:, 2] += 0.3 * np.sin(3 * V[:, 0])
    Q, _ = api.parameterize(bent, F)
    # The same vertices on both: the bent copy's map differs, so they must move to meet.
    inner = [i for i in range(len(V)) if np.linalg.norm(P[i, :2]) < 0.7][::7]
    pairs = [(i, i, f"p{i}") for i in inner]
    assert len(pairs) >= 3 and max(np.linalg.norm(P[i] - Q[i]) for i in inner) > 0.01
    result = api.align_features(P, F, Q, F, pairs, domain="disk")
    for which in ("source", "target"):
        uv = result[which][:, :2]
        assert np.all(np.linalg.norm(uv, axis=1) <= 1 + 1e-12)
        a, b, c = uv[F[:, 0]], uv[F[:, 1]], uv[F[:, 2]]
        assert np.all((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0] > 0)
    assert result["landmark_gap"] < 1e-12


def test_bad_pairs_are_named():
    V, F = icosphere(2)
    with pytest.raises(api.InvalidPairsError, match="'nose': source vertex 999 does not exist"):
        api.align_features(V, F, V, F, [(999, 1, "nose")])
    with pytest.raises(api.InvalidPairsError, match="'a' and 'b' use the same source vertex 3"):
        api.align_features(V, F, V, F, [(3, 1, "a"), (3, 2, "b")])
    with pytest.raises(api.InvalidPairsError, match="pair 0 and pair 1 use the same target vertex 7"):
        api.align_features(V, F, V, F, [(1, 7), (2, 7)])
    with pytest.raises(api.InvalidPairsError, match="no feature pairs"):
        api.align_features(V, F, V, F, [])
    with pytest.raises(ValueError, match="vertex indices"):
        api.align_features(V, F, V, F, [("1", 2)])


def test_reversed_order_of_pairs_is_an_error_that_names_pairs(cow_and_triceratops):
    cow, Sc, tri, St = cow_and_triceratops
    # The feet of one side swapped with those of the other: a mirror image, which no fold-free warp
    # can reach.
    swapped = [COW_TRICERATOPS[0], COW_TRICERATOPS[1],
               (2125, 1239, "front right foot"), (771, 1366, "front left foot"),
               (2255, 1263, "hind right foot"), (901, 1342, "hind left foot")]
    with pytest.raises(api.InvalidPairsError, match="cannot be aligned|could not be aligned"):
        api.align_features(Sc, cow.faces, St, tri.faces, swapped)


def test_pseudo_metamesh_of_the_aligned_maps(cow_and_triceratops):
    cow, Sc, tri, St = cow_and_triceratops
    aligned = api.align_features(Sc, cow.faces, St, tri.faces, COW_TRICERATOPS)
    mm = api.pseudo_metamesh(cow.vertices, cow.faces, aligned["source"], tri.vertices, tri.faces, aligned["target"])
    F = mm["faces"]
    assert mm["source"].shape == mm["target"].shape == mm["param"].shape
    for shape in ("source", "target"):
        report = api.info(mm[shape], F)
        assert report["topology"] == "sphere", report["reasons"]
    assert folds_on_sphere(mm["param"], F) == 0
    assert np.array_equal(mm["target"][:len(tri.vertices)], tri.vertices)
    # About as many vertices as both inputs (the thesis, Table VI.1: "in most of the cases" no more).
    assert len(mm["param"]) <= 1.05 * (len(cow.vertices) + len(tri.vertices))
    for s, t, name in COW_TRICERATOPS:  # each feature pair corresponds through the metamesh
        assert np.linalg.norm(mm["source"][t] - cow.vertices[s]) < 1e-9, name
