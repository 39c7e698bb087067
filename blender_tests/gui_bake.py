"""The bake as an animator runs it, in Blender with a window (under xvfb-run): invoked from the 3D
viewport it runs modally on a worker thread while the window keeps drawing, makes one result, undo
removes it and redo brings it back; a second bake cannot start meanwhile; Esc (a real key press through
XTest) cancels, creates nothing and leaves the undo stack usable (gui_cancel.py times a cancel).

xvfb-run -a -s "-screen 0 1280x800x24" blender --factory-startup --python-exit-code 1 --python blender_tests/gui_bake.py
"""

import json
import os
import pathlib
import sys
import time
import traceback

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import support  # noqa: E402  (needs the path above)
from xinput import xtest  # noqa: E402

import meshmorph  # noqa: E402
from meshmorph import api, bake, worker  # noqa: E402

EXAMPLE = pathlib.Path(__file__).resolve().parents[1] / "examples" / "cow_triceratops.json"
PAIRS = json.loads(EXAMPLE.read_text())["pairs"]
TIMEOUT = 120.0


def view3d():
    window = bpy.context.window_manager.windows[0]
    area = next(a for a in window.screen.areas if a.type == "VIEW_3D")
    region = next(r for r in area.regions if r.type == "WINDOW")
    return {"window": window, "area": area, "region": region}


def results():
    return [obj for obj in bpy.data.objects if obj.meshmorph.role == "RESULT"]


def set_up():
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    objects = []
    for name in ("cow", "triceratops"):
        mesh = api.read_mesh(support.DATA_DIR / f"{name}.off")
        data = bpy.data.meshes.new(name)
        data.from_pydata(mesh.vertices.tolist(), [], mesh.faces.tolist())
        obj = bpy.data.objects.new(name, data)
        bpy.context.scene.collection.objects.link(obj)
        objects.append(obj)
    cow, triceratops = objects
    bpy.context.scene.meshmorph.source = cow
    cow.meshmorph.target = triceratops
    for pair in PAIRS:
        item = cow.meshmorph.pairs.add()
        item.source_vertex, item.target_vertex, item.name = pair["source"], pair["target"], pair["name"]


def wait_for(condition, what):
    """Yields (keeps the event loop running) until condition() holds."""
    start = time.monotonic()
    while not condition():
        if time.monotonic() - start > TIMEOUT:
            raise AssertionError(f"timed out waiting for {what}")
        yield 0.1


def invoke_bake():
    with bpy.context.temp_override(**view3d()):
        return bpy.ops.meshmorph.bake("INVOKE_DEFAULT")


def undo(kind="undo"):
    with bpy.context.temp_override(**view3d()):
        return getattr(bpy.ops.ed, kind)()


def steps():
    set_up()
    with bpy.context.temp_override(**view3d()):
        bpy.ops.ed.undo_push(message="meshmorph test: set up")
    yield 0.2
    objects = len(bpy.data.objects)

    started = time.monotonic()
    assert invoke_bake() == {"RUNNING_MODAL"}, "the bake did not run modally"
    ticks = 0
    for delay in wait_for(lambda: results(), "the modal bake's result"):
        ticks += 1  # the event loop runs while the worker bakes
        yield delay
    print(f"gui: modal bake took {time.monotonic() - started:.1f} s over {ticks} ticks")
    assert ticks >= 2, ticks
    yield 0.3
    assert len(results()) == 1 and results()[0].name == "cow to triceratops morph"
    assert len(bpy.data.objects) == objects + 1

    assert undo() == {"FINISHED"}
    yield 0.2
    assert not results(), "undo kept the result"
    cow = bpy.data.objects["cow"]
    assert cow.data.shape_keys is None and len(cow.meshmorph.pairs) == len(PAIRS)
    assert undo("redo") == {"FINISHED"}
    yield 0.2
    assert len(results()) == 1, "redo did not bring the result back"
    assert undo() == {"FINISHED"}
    yield 0.2
    assert not results()

    # Esc, pressed through the X server as a user would, cancels; nothing is created. Each progress call
    # is made to take 0.05 s longer on the worker, so that the key arrives while this small bake runs
    # (the timing of a cancel on a large pair is gui_cancel.py's).
    run = bake.run

    def slowly(job, progress=None):
        return run(job, lambda fraction, stage: time.sleep(0.05) is None and progress(fraction, stage))

    bake.run = slowly
    try:
        yield from support.settled()  # after the undo, so that the key is not kept waiting by a redraw
        before = len(bpy.data.objects), len(bpy.data.meshes)
        assert invoke_bake() == {"RUNNING_MODAL"}
        job = worker.running()[0]
        try:
            invoke_bake()
        except RuntimeError as error:  # the ERROR report, raised for the calling script
            assert "already running" in str(error), error
        else:
            raise AssertionError("a second bake started while one was running")
        yield 0.3
        context = view3d()
        xtest().move(context["window"], context["area"].x + 100, context["area"].y + 100)
        yield 0.2
        xtest().key("Escape")
        pressed = time.monotonic()
        for delay in wait_for(lambda: not worker.is_running(), "the bake to end after Esc"):
            yield delay
        waited = time.monotonic() - pressed
        print(f"gui: Esc ended the bake after {waited:.2f} s (in '{job.stage}'; the modal operator had the key after "
              f"{job.cancel_asked_at - pressed:.2f} s, the worker ended {job.ended_at - job.cancel_asked_at:.2f} s "
              "later)")
        # gui_cancel.py's bound: the library's 0.5 s (its polls come every few ms here, each 0.05 s longer)
        # and up to 0.5 s for the event loop, which has settled.
        assert waited < 1.0, waited
        yield 0.3
        assert (len(bpy.data.objects), len(bpy.data.meshes)) == before and not results()
    finally:
        bake.run = run
    assert undo() == {"FINISHED"}  # the stack still works after the cancel
    yield 0.2


def main():
    generator = steps()

    def tick():
        try:
            return next(generator)
        except StopIteration:
            print("gui_bake: all checks passed", flush=True)
            os._exit(0)
        except Exception:  # a failed check ends Blender with status 1
            traceback.print_exc()
            print("gui_bake: FAILED", flush=True)
            os._exit(1)

    bpy.app.timers.register(tick, first_interval=1.0)


if bpy.app.background:
    raise SystemExit("gui_bake.py needs a window: run it under xvfb-run without -b")
# No splash over the window (set before it opens; Blender 4.3 shows its Quick Setup splash otherwise, which stayed
# open through the test's Esc presses).
bpy.context.preferences.view.show_splash = False
meshmorph.register()
main()
