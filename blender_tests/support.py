"""Shared set-up for the tests that run inside Blender: the add-on on sys.path, a fresh file, and
a tiny check runner that fails the Blender process (exit code 1) on the first broken assertion."""

import os
import pathlib
import sys
import traceback

import bpy

ADDON_DIR = pathlib.Path(os.environ.get("MESHMORPH_ADDON_DIR", pathlib.Path(__file__).resolve().parents[1] / "addon"))
DATA_DIR = pathlib.Path(os.environ.get("MESHMORPH_DATA_DIR",
                                       pathlib.Path(__file__).resolve().parents[1] / ".cache" / "meshes"))

if str(ADDON_DIR) not in sys.path:
    sys.path.insert(0, str(ADDON_DIR))


def fresh_file():
    bpy.ops.wm.read_homefile(use_empty=True)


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
