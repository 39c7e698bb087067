"""api.transfer_corners: an input's per-corner UVs carried onto a morph's metamesh, one chart per face."""

import numpy as np
import pytest

from conftest import icosphere
from meshmorph import api


def latlong_uvs(vertices, faces):
    """(3 F, 2) lat-long UVs with a seam at longitude 0: a face over it gets its small u's raised by 1."""
    p = vertices[faces.ravel()]
    p = p / np.linalg.norm(p, axis=1, keepdims=True)
    u = (np.arctan2(p[:, 1], p[:, 0]) / (2 * np.pi)) % 1.0
    v = np.arccos(np.clip(p[:, 2], -1, 1)) / np.pi
    u = u.reshape(-1, 3)
    u = np.where(u.max(axis=1, keepdims=True) - u > 0.5, u + 1, u)
    return np.column_stack([u.ravel(), v])


@pytest.fixture(scope="module")
def identity_morph():
    vertices, faces = icosphere(3)
    result = api.morph(vertices, faces, vertices, faces, [(0, 0), (5, 5), (17, 17)])
    return vertices, faces, result


def test_morph_says_where_each_vertex_lies_on_both_inputs(identity_morph):
    vertices, faces, result = identity_morph
    for side, shape in (("on_source", "source"), ("on_target", "target")):
        on = result[side]
        assert on["face"].shape == (len(result[shape]),) and on["bary"].shape == (len(result[shape]), 3)
        located = np.einsum("nk,nkd->nd", on["bary"], vertices[faces[on["face"]]])
        assert np.abs(located - result[shape]).max() < 1e-6


def test_seamed_sphere_uvs_reproduced_without_smearing(identity_morph):
    vertices, faces, result = identity_morph
    uv = latlong_uvs(vertices, faces)
    out = api.transfer_corners(vertices, faces, uv, result["faces"], result["on_source"])
    values = out["values"].reshape(-1, 3, 2)
    assert values.shape[0] == len(result["faces"])
    assert out["charts"] == 1 and out["straddling_faces"] > 0
    span = values[:, :, 0].max(axis=1) - values[:, :, 0].min(axis=1)
    p = result["source"][result["faces"]]
    away_from_poles = np.abs(p[:, :, 2]).max(axis=1) < 0.9
    assert span[away_from_poles].max() < 0.1  # a face smeared across the seam would span about 1
    expected = np.arctan2(p[:, :, 1], p[:, :, 0]) / (2 * np.pi)
    error = np.abs(values[:, :, 0] - expected - np.round(values[:, :, 0] - expected))
    assert error[away_from_poles].max() < 0.02
    # The per-corner colour layout (F, 3, k) is accepted too and gives the same.
    again = api.transfer_corners(vertices, faces, uv.reshape(-1, 3, 2), result["faces"], result["on_source"])
    assert np.array_equal(again["values"], out["values"])


def test_bad_arrays_raise_value_error(identity_morph):
    vertices, faces, result = identity_morph
    uv = latlong_uvs(vertices, faces)
    with pytest.raises(ValueError, match="per face corner"):
        api.transfer_corners(vertices, faces, uv[:-3], result["faces"], result["on_source"])
    with pytest.raises(ValueError, match="finite"):
        api.transfer_corners(vertices, faces, np.full_like(uv, np.nan), result["faces"], result["on_source"])
    bad = {"face": result["on_source"]["face"].copy(), "bary": result["on_source"]["bary"]}
    bad["face"][0] = len(faces) + 5
    with pytest.raises(api.Error, match="face"):
        api.transfer_corners(vertices, faces, uv, result["faces"], bad)


def spherical_uvs(vertices, faces):
    """(3 F, 2) UVs of a spherical projection about the centroid, seamed at longitude 0 like latlong_uvs."""
    centred = vertices - vertices.mean(axis=0)
    return latlong_uvs(centred / np.linalg.norm(centred, axis=1, keepdims=True), faces)


def test_real_pair_keeps_every_face_within_the_inputs_widest_uv_span(data_dir):
    import json
    import pathlib

    cow, tri = api.read_mesh(data_dir / "cow.off"), api.read_mesh(data_dir / "triceratops.off")
    pairs = json.loads((pathlib.Path(__file__).resolve().parents[2] / "examples" / "cow_triceratops.json")
                       .read_text())["pairs"]
    result = api.morph(cow.vertices, cow.faces, tri.vertices, tri.faces, pairs)
    for side, mesh in (("source", cow), ("target", tri)):
        uv = spherical_uvs(mesh.vertices, mesh.faces)
        own = uv.reshape(-1, 3, 2)
        widest = (own[:, :, 0].max(axis=1) - own[:, :, 0].min(axis=1)).max()  # the input's own faces
        values = api.transfer_corners(mesh.vertices, mesh.faces, uv, result["faces"], result[f"on_{side}"])
        values = values["values"].reshape(-1, 3, 2)
        span = values[:, :, 0].max(axis=1) - values[:, :, 0].min(axis=1)
        on = result[f"on_{side}"]
        naive = np.einsum("nk,nkd->nd", on["bary"], own[on["face"]])[result["faces"].ravel()].reshape(-1, 3, 2)
        naive_span = naive[:, :, 0].max(axis=1) - naive[:, :, 0].min(axis=1)
        assert (span > widest).sum() == 0, (side, span.max(), widest)
        assert (naive_span > widest).sum() > 0  # each corner in its own face does smear some across the seam
