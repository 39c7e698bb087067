"""Issue 11's robustness bed: every examples/pairs/*.json morphs with the common method, fold-free, landmarks exact.

Runs the CLI (MESHMORPH_CLI, default build/native/meshmorph) on the real meshes; all eleven sets take about a
minute on two shared cores. Sets that fail today are listed in KNOWN_FAILING with the message they gave: they still
run, are reported as xfail with that message, and are strict (one that starts passing fails the test, so the
list is kept honest).
"""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
CLI = os.environ.get("MESHMORPH_CLI", str(ROOT / "build/native/meshmorph"))
PAIRS = sorted((ROOT / "examples" / "pairs").glob("*.json"))

# name -> the one-line message seen when it failed. Empty now: man_bull, refused by the landmark order check
# until that check asked whether an exchange of two targets explains the reversed triples (see
# check_landmark_order.h), morphs; camel_dino and armadillo_dino (dino as target) were refused by the landmark
# phase until its barrier measured spherical faces in their tangent planes (see correspond/barrier_newton.cpp).
KNOWN_FAILING = {}


def _param(path):
    if path.stem in KNOWN_FAILING:
        return pytest.param(path, id=path.stem, marks=pytest.mark.xfail(
            strict=True, reason=f"known failing (2026-12-16): {KNOWN_FAILING[path.stem]}"))
    return pytest.param(path, id=path.stem)


@pytest.mark.parametrize("pairs_file", [_param(p) for p in PAIRS])
def test_common_morph_is_fold_free_and_landmark_exact(pairs_file, data_dir, tmp_path):
    spec = json.loads(pairs_file.read_text())
    assert 7 <= len(spec["pairs"]) <= 25
    p = subprocess.run([CLI, "morph", str(data_dir / spec["source"]), str(data_dir / spec["target"]), "--pairs",
                        str(pairs_file), "--out", str(tmp_path), "--method", "common"],
                       capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        print(f"{pairs_file.stem}: {p.stderr.strip()}")
    assert p.returncode == 0, p.stderr.strip()
    r = json.loads((tmp_path / "report.json").read_text())
    c = r["correspondence"]
    assert c["fold_free"] == {"source_domain": True, "target_domain": True}
    assert c["distortion"]["landmark_error"] == 0
    assert r["alignment"]["landmark_gap"] == 0
