"""Issue 11's robustness bed: every examples/pairs/*.json morphs with the common method, fold-free, landmarks exact.

Runs the CLI (MESHMORPH_CLI, default build/native/meshmorph) on the real meshes. Sets that fail today are listed
in KNOWN_FAILING with the message they gave; they are reported (xfail, strict: one that starts passing fails the
test, so the list is kept honest).
"""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
CLI = os.environ.get("MESHMORPH_CLI", str(ROOT / "build/native/meshmorph"))
PAIRS = sorted((ROOT / "examples" / "pairs").glob("*.json"))

# name -> the one-line message seen on 2026-12-16 (library of /work/main at 0d28412)
KNOWN_FAILING = {}


@pytest.mark.parametrize("pairs_file", PAIRS, ids=[p.stem for p in PAIRS])
def test_common_morph_is_fold_free_and_landmark_exact(pairs_file, data_dir, tmp_path):
    if pairs_file.stem in KNOWN_FAILING:
        pytest.xfail(f"known failing: {KNOWN_FAILING[pairs_file.stem]}")
    spec = json.loads(pairs_file.read_text())
    assert 7 <= len(spec["pairs"]) <= 25
    p = subprocess.run([CLI, "morph", str(data_dir / spec["source"]), str(data_dir / spec["target"]), "--pairs",
                        str(pairs_file), "--out", str(tmp_path), "--method", "common"],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr.strip()
    r = json.loads((tmp_path / "report.json").read_text())
    c = r["correspondence"]
    assert c["fold_free"] == {"source_domain": True, "target_domain": True}
    assert c["distortion"]["landmark_error"] == 0
    assert r["alignment"]["landmark_gap"] == 0
