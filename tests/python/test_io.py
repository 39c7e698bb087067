"""Reading and writing mesh files from Python, and the errors of bad files."""

import numpy as np
import pytest

from conftest import icosphere
from meshmorph import api


@pytest.mark.parametrize("extension", ["off", "obj", "ply", "stl"])
def test_round_trip(tmp_path, extension):
    V, F = icosphere(2)
    path = tmp_path / f"sphere.{extension}"
    api.write_mesh(path, V, F)
    mesh = api.read_mesh(path)
    assert mesh.faces.shape == F.shape
    report = api.info(mesh.vertices, mesh.faces)
    assert report["topology"] == "sphere"
    if extension != "stl":  # STL stores triangles, not a vertex list, and single precision
        assert np.allclose(mesh.vertices, V, atol=1e-6)
        assert np.array_equal(mesh.faces, F)


def test_quads_are_triangulated_with_a_note(tmp_path):
    path = tmp_path / "cube.off"
    path.write_text("OFF\n8 6 0\n" + "".join(f"{x} {y} {z}\n" for x in (0, 1) for y in (0, 1) for z in (0, 1)) +
                    "4 0 1 3 2\n4 4 6 7 5\n4 0 4 5 1\n4 2 3 7 6\n4 0 2 6 4\n4 1 5 7 3\n")
    mesh = api.read_mesh(path)
    assert mesh.faces.shape == (12, 3)
    assert mesh.notes == ["6 polygons with more than three corners were split into triangles"]
    assert api.info(mesh.vertices, mesh.faces)["topology"] == "sphere"


def test_bad_files_raise_mesh_io_error_naming_the_file(tmp_path, data_dir):
    missing = tmp_path / "missing.off"
    with pytest.raises(api.MeshIOError, match="missing.off: no such file"):
        api.read_mesh(missing)
    empty = tmp_path / "empty.off"
    empty.write_text("")
    with pytest.raises(api.MeshIOError, match="empty.off: the file is empty"):
        api.read_mesh(empty)
    garbage = tmp_path / "garbage.ply"
    garbage.write_bytes(b"\x00\x01 this is not a mesh")
    with pytest.raises(api.MeshIOError, match="garbage.ply"):
        api.read_mesh(garbage)
    text = (data_dir / "cow.off").read_text()
    truncated = tmp_path / "truncated.off"
    truncated.write_text(text[: len(text) // 2])
    with pytest.raises(api.MeshIOError, match="truncated.off: the file is truncated"):
        api.read_mesh(truncated)
    unknown = tmp_path / "mesh.xyz"
    unknown.write_text("1 2 3\n")
    with pytest.raises(api.MeshIOError, match="unknown mesh format"):
        api.read_mesh(unknown)
