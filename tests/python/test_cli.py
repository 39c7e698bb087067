"""The meshmorph command line: `info` on every real mesh against counts computed here independently,
`simplify`, and the one-line errors with exit statuses below 128."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

from conftest import DATA_DIR, icosphere, torus
from meshmorph import api

CLI = os.environ.get("MESHMORPH_CLI", str(pathlib.Path(__file__).resolve().parents[2] / "build/native/meshmorph"))


def run(*args):
    return subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, timeout=120)


def parse_off(path):
    """A plain OFF parser written for this test only: comments stripped, one entity per line,
    polygons fanned from their first corner."""
    lines = []
    for raw in pathlib.Path(path).read_text(errors="replace").splitlines():
        words = raw.split("#", 1)[0].split()
        if words:
            lines.append(words)
    header = lines.pop(0)
    counts = header[1:] if len(header) > 1 else lines.pop(0)
    n_vertices, n_faces = int(counts[0]), int(counts[1])
    vertices = np.array([[float(x) for x in words[:3]] for words in lines[:n_vertices]]).reshape(-1, 3)
    triangles = []
    for words in lines[n_vertices:n_vertices + n_faces]:
        corners = [int(x) for x in words[1:1 + int(words[0])]]
        triangles += [(corners[0], corners[k], corners[k + 1]) for k in range(1, len(corners) - 1)]
    return vertices, np.array(triangles, dtype=np.int64).reshape(-1, 3)


class Sets:
    def __init__(self, n):
        self.parent = list(range(n))

    def find(self, x):
        while self.parent[x] != x:
            self.parent[x] = self.parent[self.parent[x]]
            x = self.parent[x]
        return x

    def unite(self, a, b):
        self.parent[self.find(a)] = self.find(b)


def expected_counts(V, F):
    """Counts derived from first principles, for meshes whose faces index existing vertices."""
    n = len(V)
    proper = F[(F[:, 0] != F[:, 1]) & (F[:, 1] != F[:, 2]) & (F[:, 2] != F[:, 0])]
    directed = np.concatenate([proper[:, [0, 1]], proper[:, [1, 2]], proper[:, [2, 0]]])
    undirected = np.sort(directed, axis=1)
    keys, inverse, multiplicity = np.unique(undirected[:, 0] * n + undirected[:, 1], return_inverse=True,
                                            return_counts=True)
    # Orientation: an edge of two faces is consistent when they walk it in opposite directions.
    forward = (directed[:, 0] < directed[:, 1]).astype(int)
    forward_per_edge = np.bincount(inverse, weights=forward, minlength=len(keys))
    inconsistent = int(np.count_nonzero((multiplicity == 2) & (forward_per_edge != 1)))
    used = np.unique(F)
    pieces = Sets(n)
    for a, b, c in F:
        pieces.unite(a, b)
        pieces.unite(a, c)
    components = len({pieces.find(v) for v in used})
    loops = Sets(n)
    boundary_vertices = set()
    for key in keys[multiplicity == 1]:
        a, b = divmod(int(key), n)
        loops.unite(a, b)
        boundary_vertices |= {a, b}
    boundary_loops = len({loops.find(v) for v in boundary_vertices})
    # Fans: corners of a vertex joined across edges shared by exactly two faces.
    corner = Sets(3 * len(proper))
    edge_faces = {}
    for f, tri in enumerate(proper):
        for k in range(3):
            a, b = tri[k], tri[(k + 1) % 3]
            edge_faces.setdefault((min(a, b), max(a, b)), []).append((f, k, (k + 1) % 3))
    for (a, b), sides in edge_faces.items():
        if len(sides) == 2:
            (f, ka, kb), (g, la, lb) = sides
            ca = {proper[f][ka]: 3 * f + ka, proper[f][kb]: 3 * f + kb}
            cb = {proper[g][la]: 3 * g + la, proper[g][lb]: 3 * g + lb}
            corner.unite(ca[a], cb[a])
            corner.unite(ca[b], cb[b])
    fans = {}
    for f, tri in enumerate(proper):
        for k in range(3):
            fans.setdefault(int(tri[k]), set()).add(corner.find(3 * f + k))
    return {
        "vertices": n,
        "faces": len(F),
        "edges": len(keys),
        "components": components,
        "boundary_loops": boundary_loops,
        "euler_characteristic": len(used) - len(keys) + len(proper),
        "non_manifold_edges": int(np.count_nonzero(multiplicity > 2)),
        "non_manifold_vertices": sum(1 for s in fans.values() if len(s) > 1),
        "inconsistent_edges": inconsistent,
        "isolated_vertices": n - len(used),
    }


def expected_topology(counts, report):
    broken = (counts["non_manifold_edges"] or counts["non_manifold_vertices"] or counts["inconsistent_edges"]
              or counts["isolated_vertices"] or counts["components"] != 1 or report["degenerate_faces"]
              or report["non_finite_coordinates"] or counts["faces"] == 0)
    if broken:
        return "unsupported"
    genus = (2 - counts["euler_characteristic"] - counts["boundary_loops"]) // 2
    if genus == 0 and counts["boundary_loops"] == 0:
        return "sphere"
    if genus == 0 and counts["boundary_loops"] == 1:
        return "disk"
    return "unsupported"


ALL_MESHES = sorted(DATA_DIR.glob("*.off"))


def test_the_data_set_is_there(data_dir):
    assert len(ALL_MESHES) > 100


@pytest.mark.parametrize("path", ALL_MESHES, ids=[p.stem for p in ALL_MESHES])
def test_info_matches_independent_counts(path):
    result = run("info", path, "--json")
    assert result.returncode in (0, 4), result.stderr
    report = json.loads(result.stdout)
    V, F = parse_off(path)
    if len(F) and (F.min() < 0 or F.max() >= len(V)):
        assert report["invalid_indices"] > 0 and report["topology"] == "unsupported"
        return
    counts = expected_counts(V, F)
    for field, value in counts.items():
        assert report[field] == value, field
    assert report["topology"] == expected_topology(counts, report)
    if report["topology"] == "unsupported":
        assert result.returncode == 4 and report["reasons"]
        assert result.stderr.count("\n") == 1 and str(path) in result.stderr
    else:
        assert result.returncode == 0 and report["genus"] == 0


@pytest.mark.parametrize("name, topology", [
    ("cow", "sphere"), ("triceratops", "sphere"), ("dino", "sphere"), ("hand", "sphere"), ("homer", "sphere"),
    ("bull", "sphere"), ("camel", "sphere"), ("man", "sphere"), ("armadillo", "sphere"), ("bunny00", "sphere"),
    ("bear", "sphere"), ("diplodocus", "sphere"), ("blobby", "sphere"), ("cactus", "sphere"),
    ("mushroom", "disk"), ("nefertiti", "disk"), ("mannequin-devil", "disk"), ("lion-head", "disk"),
    ("elephant", "unsupported"), ("3torus", "unsupported"), ("blobby_3cc", "unsupported"), ("head", "unsupported"),
])
def test_named_meshes_classify_as_expected(data_dir, name, topology):
    report = json.loads(run("info", data_dir / f"{name}.off", "--json").stdout)
    assert report["topology"] == topology


def test_human_readable_info(data_dir):
    result = run("info", data_dir / "mushroom.off")
    assert result.returncode == 0
    assert "topology                disk" in result.stdout


def test_simplify_writes_a_mesh_of_the_same_topology(tmp_path, data_dir):
    out = tmp_path / "armadillo_1k.obj"
    log = tmp_path / "collapses.json"
    result = run("simplify", data_dir / "armadillo.off", "--vertices", 1000, "--out", out, "--keep", "1,2,3",
                 "--collapses", log, "--json")
    assert result.returncode == 0, result.stderr
    summary = json.loads(result.stdout)
    assert summary["vertices"] == 1000 and summary["collapses"] == 26002 - 1000
    mesh = api.read_mesh(out)
    report = api.info(mesh.vertices, mesh.faces)
    assert report["topology"] == "sphere" and report["vertices"] == 1000
    recorded = json.loads(log.read_text())
    assert {1, 2, 3} <= set(recorded["original_index"]) and len(recorded["collapses"]) == 25002


def write(tmp_path, name, V, F):
    """Writes OFF text directly, so that meshes OpenMesh's writer would refuse can be written too."""
    path = tmp_path / name
    path.write_text(f"OFF\n{len(V)} {len(F)} 0\n" + "".join(f"{x!r} {y!r} {z!r}\n" for x, y, z in V) +
                    "".join(f"3 {a} {b} {c}\n" for a, b, c in F))
    return path


def test_errors_are_one_line_with_small_exit_codes(tmp_path):
    garbage = tmp_path / "garbage.off"
    garbage.write_text("OFF\n3 1 0\n0 0 0\n1 oops\n")
    V, F = icosphere(2)
    nan = V.copy()
    nan[3, 2] = np.nan
    nan_path = write(tmp_path, "nan.off", nan, F)
    flipped = F.copy()
    flipped[0] = flipped[0, ::-1]
    spike = np.vstack([V, [[0, 0, 3.0]]])
    a, b = F[0, 0], F[0, 1]
    cases = [
        (["info", write(tmp_path, "empty.off", np.zeros((0, 3)), np.zeros((0, 3), int))], 4, "no faces"),
        (["info", write(tmp_path, "holes.off", V, F[2:-2])], 4, "2 boundary loops"),
        (["info", write(tmp_path, "pair.off", np.vstack([V, V + 3]), np.vstack([F, F + len(V)]))], 4,
         "2 separate pieces"),
        (["info", write(tmp_path, "fin.off", spike, np.vstack([F, [[a, b, len(V)]]]))], 4, "more than two faces"),
        (["info", write(tmp_path, "flipped.off", V, flipped)], 4, "opposite orientation"),
        (["info", tmp_path / "missing.off"], 3, "missing.off: no such file"),
        (["info", garbage], 3, "garbage.off"),
        (["info", write(tmp_path, "torus.off", *torus())], 4, "genus 1"),
        (["info", nan_path], 4, "not finite"),
        (["simplify", write(tmp_path, "torus2.off", *torus()), "--vertices", 10, "--out", tmp_path / "o.off"], 4,
         "torus2.off: unsupported mesh"),
        (["simplify", write(tmp_path, "ball.off", V, F), "--vertices", "many", "--out", tmp_path / "o.off"], 2,
         "expects an integer"),
        (["frobnicate"], 2, "unknown command"),
    ]
    for args, status, words in cases:
        result = run(*args)
        assert result.returncode == status, (args, result.stderr)
        first_line = result.stderr.splitlines()[0]
        assert words in first_line, (args, result.stderr)
        assert result.stderr.count("\n") == 1, (args, result.stderr)


# Argument lines a user can type, each with its exit status and the words of its one stderr line
# (issue 12: each used to print the usage text, run for minutes, or say "internal error").
MORPH_OPTION_LINES = [
    (["--steps", "0"], "--steps must be from 1 to 1000"),
    (["--steps", "1001"], "--steps must be from 1 to 1000"),
    (["--steps", "99999999999999999999"], "--steps expects an integer from 1 to 1000"),
    (["--steps", "2.5"], "--steps expects an integer"),
    (["--radius", "nan"], "--radius must be a finite number"),
    (["--radius", "inf"], "--radius must be a finite number"),
    (["--radius", "1e-300"], "--radius must be from 0.01 to 4"),
    (["--radius", "0"], "--radius must be from 0.01 to 4"),
    (["--radius", "-1"], "--radius must be from 0.01 to 4"),
    (["--radius", "1e999"], "--radius must be a finite number"),
    (["--radius", "2x"], "--radius expects a number"),
    (["--max-error", "nan"], "--max-error must be a finite number"),
    (["--max-error", "-inf"], "--max-error must be a finite number"),
    (["--max-error", "1e-300"], "--max-error must be 0 (off) or a percentage from 0.01 to 100"),
    (["--max-error", "0.001"], "--max-error must be 0 (off) or a percentage from 0.01 to 100"),
    (["--max-error", "101"], "--max-error must be 0 (off) or a percentage from 0.01 to 100"),
    (["--max-error", "-1"], "--max-error must be 0 (off) or a percentage from 0.01 to 100"),
    (["--frames", "1"], "--frames must be 0 (none) or 2 to 1000"),
    (["--frames", "1001"], "--frames must be from 0 to 1000"),
    (["--frames", "-2"], "--frames must be from 0 to 1000"),
    (["--frames", "nan"], "--frames expects an integer"),
]


@pytest.mark.parametrize("option,words", MORPH_OPTION_LINES, ids=[" ".join(o) for o, _ in MORPH_OPTION_LINES])
def test_morph_options_are_range_checked_in_one_line(tmp_path, option, words):
    result = run("morph", "a.off", "b.off", "--pairs", "p.json", "--out", tmp_path / "out", *option)
    assert result.returncode == 2, result.stderr
    assert result.stderr.count("\n") == 1, result.stderr
    assert words in result.stderr and result.stderr.endswith("(see 'meshmorph --help')\n"), result.stderr
    assert not (tmp_path / "out").exists()


def test_argument_lines_give_one_line_and_no_internal_error(tmp_path):
    V, F = icosphere(2)
    ball = write(tmp_path, "ball.off", V, F)
    folder = tmp_path / "folder.json"
    folder.mkdir()
    long_name = tmp_path / ("a" * 300 + ".obj")
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    cases = [
        (["simplify", ball, "--vertices", "3", "--out", tmp_path / "o.off"], 2, "--vertices must be from 4 to"),
        (["simplify", ball, "--vertices", "1e3", "--out", tmp_path / "o.off"], 2, "--vertices expects an integer"),
        (["simplify", ball, "--vertices", "10", "--out", tmp_path / "o.txt"], 2, "--out must name a .off, .obj"),
        (["simplify", ball, "--vertices", "10", "--keep", "-1", "--out", tmp_path / "o.off"], 2, "--keep: vertex index"),
        (["simplify", ball, "--vertices", "10", "--keep", "99999999999", "--out", tmp_path / "o.off"], 2,
         "--keep: vertex index '99999999999' is not in 0 to 2147483647"),
        (["simplify", ball, "--vertices", "10", "--keep", "1,x", "--out", tmp_path / "o.off"], 2, "--keep expects"),
        (["simplify", ball, "--vertices", "10", "--out", long_name], 3, "File name too long"),
        (["param", ball, "--out", long_name], 3, "File name too long"),
        (["param", ball, "--out", tmp_path / "map.obj", "--report", tmp_path / "nowhere" / "r.json"], 3,
         "r.json: cannot open the file for writing (No such file or directory)"),
        (["morph", ball, ball, "--pairs", folder, "--out", tmp_path / "m"], 3, "folder.json: is a folder, not a pairs file"),
        (["morph", ball, ball, "--pairs", "p.json", "--out", tmp_path / ("b" * 300)], 3, "cannot create the folder"),
        (["morph", ball, ball, "--pairs", "p.json", "--out", a_file / "sub"], 3, "cannot create the folder"),
        (["info", ball, "--frobnicate"], 2, "unknown option '--frobnicate'"),
        (["info"], 2, "info takes exactly one mesh file"),
        ([], 2, "no command given"),
    ]
    for args, status, words in cases:
        result = run(*args)
        assert result.returncode == status, (args, result.stderr)
        assert result.stderr.count("\n") == 1, (args, result.stderr)
        assert words in result.stderr and "internal error" not in result.stderr, (args, result.stderr)
        if status == 2:
            assert result.stderr.endswith("(see 'meshmorph --help')\n"), (args, result.stderr)
    assert len([p for p in tmp_path.iterdir() if p.name.startswith("aaaa")]) == 0
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".meshmorph-")] == []


def test_regression_files_through_the_cli(tmp_path):
    """Every mesh of tests/data/regressions/ gives its expected outcome on the command line too: one line."""
    folder = pathlib.Path(__file__).resolve().parents[1] / "data" / "regressions"
    for line in (folder / "expected.txt").read_text().splitlines():
        if not line or line.startswith("#"):
            continue
        name, outcome = line.split("  ", 1)
        if name.endswith(".json"):
            continue
        result = run("info", folder / name, "--json")
        if outcome.startswith("error "):
            assert result.returncode == 3, (name, result.stderr)
            assert result.stderr.startswith(f"meshmorph: {folder / name}: the file "), (name, result.stderr)
            assert outcome[6:] in result.stderr and result.stderr.count("\n") == 1, (name, result.stderr)
        else:
            assert result.returncode in (0, 4), (name, result.stderr)  # read; the mesh may be unsupported
            _, vertices, faces = outcome.split()
            report = json.loads(result.stdout)
            assert (report["vertices"], report["faces"]) == (int(vertices), int(faces)), (name, report)
