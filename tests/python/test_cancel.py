"""Cancelling api.morph through its progress callback (issue 12): a morph of two large meshes is asked
to stop at random moments; it must raise CancelledError within 0.5 s of the request, in every stage.
By default the meshes are cow and triceratops as they are and 6 moments; MESHMORPH_LONG_TESTS=1 takes
them 1-to-4 subdivided twice (~46,000 vertices each) and 20 moments; MESHMORPH_CANCEL_SOURCE, _TARGET and
_PAIRS give other inputs (the 150,000-vertex man and armadillo that meshmorph_bench_morph writes). Both
methods, the default (common) and the thesis's."""

import json
import os
import pathlib
import random
import threading
import time

import numpy as np
import pytest

from meshmorph import api

ROOT = pathlib.Path(__file__).resolve().parents[2]
PAIRS = json.loads((ROOT / "examples" / "cow_triceratops.json").read_text())["pairs"]
LONG = os.environ.get("MESHMORPH_LONG_TESTS") == "1"


def subdivide(vertices, faces):
    """1-to-4 at the edge midpoints; the input's vertices keep their indices."""
    edges = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), axis=1)
    unique, inverse = np.unique(edges, axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    mid = len(vertices) + inverse.reshape(3, -1).T  # midpoints of edges (0 1), (1 2), (2 0) per face
    V = np.vstack([vertices, 0.5 * (vertices[unique[:, 0]] + vertices[unique[:, 1]])])
    a, b, c = faces.T
    ab, bc, ca = mid.T
    F = np.concatenate([np.stack(t, axis=1) for t in ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))])
    return V, F.astype(np.int32)


def large(data_dir, name, levels):
    mesh = api.read_mesh(data_dir / f"{name}.off")
    V, F = mesh.vertices, mesh.faces
    for _ in range(levels):
        V, F = subdivide(V, F)
    return V, F


def inputs(data_dir, levels):
    """(Vs, Fs, Vt, Ft, pairs): the environment's files, or cow and triceratops subdivided `levels` times."""
    files = [os.environ.get(f"MESHMORPH_CANCEL_{k}") for k in ("SOURCE", "TARGET", "PAIRS")]
    if all(files):
        source, target = api.read_mesh(files[0]), api.read_mesh(files[1])
        pairs = json.loads(pathlib.Path(files[2]).read_text())["pairs"]
        return source.vertices, source.faces, target.vertices, target.faces, pairs
    return (*large(data_dir, "cow", levels), *large(data_dir, "triceratops", levels), PAIRS)


@pytest.mark.parametrize("method", ["common", "thesis"])
def test_cancel_returns_within_half_a_second_in_every_stage(data_dir, method):
    levels, trials = (2, 20) if LONG else (0, 6)
    Vs, Fs, Vt, Ft, pairs = inputs(data_dir, levels)
    assert api.info(Vs, Fs)["topology"] == "sphere"
    start = time.monotonic()
    full = api.morph(Vs, Fs, Vt, Ft, pairs, method=method)
    total = time.monotonic() - start
    seconds = full["report"]["seconds"]

    rng = random.Random(12)
    worst = {}
    for trial in range(trials):
        moment = rng.uniform(0.02, 0.9) * total
        state = {"stage": None, "asked": None, "asked_in": None}
        cancel = threading.Event()

        def progress(fraction, stage):
            state["stage"] = stage
            return not cancel.is_set()

        def ask():
            state["asked_in"], state["asked"] = state["stage"], time.monotonic()
            cancel.set()

        timer = threading.Timer(moment, ask)
        timer.start()
        try:
            api.morph(Vs, Fs, Vt, Ft, pairs, progress=progress, method=method)
            ended = "finished"
        except api.CancelledError:
            ended = "cancelled"
        returned = time.monotonic()
        timer.cancel()
        timer.join()
        if state["asked"] is None:
            continue  # the morph ran faster than the full one and ended before the moment
        latency = returned - state["asked"]
        # Asked in its last moments, the morph may finish instead; either way it ends in time.
        assert ended == "cancelled" or latency < 0.5, (trial, moment, state)
        worst[state["asked_in"]] = max(worst.get(state["asked_in"], 0.0), latency)
        assert latency < 0.5, (trial, state["asked_in"], latency)
    print(f"\n{method}: {len(Vs)} + {len(Vt)} vertices, full morph {total:.1f} s {seconds}; worst latency per stage:",
          {k: round(v, 3) for k, v in worst.items()})
    assert worst, "no cancel was asked"
