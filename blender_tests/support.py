"""Shared set-up for the tests that run inside Blender: the add-on on sys.path, a fresh file, a tiny
check runner that fails the Blender process (exit code 1) on the first broken assertion, and for the
GUI tests a wait for Blender's main loop to settle."""

import os
import pathlib
import sys
import time
import traceback

import bpy

ADDON_DIR = pathlib.Path(os.environ.get("MESHMORPH_ADDON_DIR", pathlib.Path(__file__).resolve().parents[1] / "addon"))
DATA_DIR = pathlib.Path(os.environ.get("MESHMORPH_DATA_DIR",
                                       pathlib.Path(__file__).resolve().parents[1] / ".cache" / "meshes"))

if str(ADDON_DIR) not in sys.path:
    sys.path.insert(0, str(ADDON_DIR))


def fresh_file():
    bpy.ops.wm.read_homefile(use_empty=True)


def select_only(obj):
    """obj selected and active, nothing else selected (what edit-mode operators act on)."""
    for other in bpy.context.view_layer.objects:
        other.select_set(False)
    obj.select_set(True)
    bpy.context.view_layer.objects.active = obj


def set_up_pairs(source, target, pairs, repair="SAFE"):
    """The scene's morph settings: source, target, repair level, object space, and (source vertex,
    target vertex, name) pairs."""
    settings = bpy.context.scene.meshmorph
    settings.source, settings.repair, settings.space = source, repair, "OBJECT"
    source.meshmorph.target = target
    source.meshmorph.pairs.clear()
    for s, t, name in pairs:
        item = source.meshmorph.pairs.add()
        item.source_vertex, item.target_vertex, item.name = s, t, name


def run_tests(namespace):
    """Runs every test_* function of the calling script; prints 'N passed, M failed'."""
    tests = [(name, fn) for name, fn in namespace.items() if name.startswith("test_") and callable(fn)]
    failed = 0
    for name, fn in tests:
        fresh_file()
        try:
            fn()
            print(f"PASS {name}")
        except Exception:  # a broken test must not stop the others; it fails the run below
            failed += 1
            print(f"FAIL {name}")
            traceback.print_exc()
    print(f"{len(tests) - failed} passed, {failed} failed")
    if failed or not tests:
        raise SystemExit(1)


def settled(timeout=60.0):
    """For GUI tests driven by a timer generator: yields until Blender's main loop keeps time (a timer
    every 0.02 s, none late by more than 0.1 s over a second). After large meshes are made or an undo,
    Blender is busy for seconds, and a key pressed then waits for it."""
    ticks = []

    def tick():
        ticks.append(time.monotonic())
        return 0.02

    bpy.app.timers.register(tick, first_interval=0.02)
    start = time.monotonic()
    try:
        while True:
            yield 1.0
            recent = [t for t in ticks if t > time.monotonic() - 1.0]
            if len(recent) > 10 and max(b - a for a, b in zip(recent, recent[1:])) < 0.1:
                return
            if time.monotonic() - start > timeout:
                raise AssertionError(f"Blender's main loop did not settle within {timeout:.0f} s")
    finally:
        bpy.app.timers.unregister(tick)
