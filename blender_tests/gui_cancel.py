"""Esc during Bake Morph and during Stage Previews, in Blender with a window (under xvfb-run), on a pair
large enough that the library is deep in its work when the key comes: cow and triceratops subdivided
1-to-4 twice (about 46,000 vertices each; the demo's pairs keep their indices).

Each time a real Esc (XTest) is pressed while the worker is in the library, and the test checks:
- the library stops within 0.5 s of its progress callback first answering stop (issue 12's bound, the
  native part; tests/morph/cancel_morph.cpp checks it without Blender);
- the operator returns CANCELLED within ESC_BOUND (1 s) of the key press (the native 0.5 s, plus the event
  loop: X delivers the key, Blender hands it to the modal operator, its timer sees the worker gone);
- the worker is gone then: no meshmorph thread in threading.enumerate() and no more threads in the
  process than before (the library's own std::async threads included);
- the process's CPU time grows by less than 0.2 s over the next second (while the library ran it grew by
  more than 0.5 s per second, which shows the measurement sees the worker); Mesa's software rasterizer
  threads (llvmpipe-N, Blender's drawing under Xvfb) are left out of both figures;
- nothing is left behind: the counts of objects, meshes and collections are as before.
Last a bake is started and Blender quit under it (the operator's cancel stops the worker); the harness
(quit_status.py) checks how Blender exits.

xvfb-run -a -s "-screen 0 1280x800x24" blender --factory-startup --python-exit-code 1 --python blender_tests/gui_cancel.py
"""

import atexit
import json
import os
import pathlib
import sys
import threading
import time
import traceback

import bpy
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import support  # noqa: E402  (needs the path above)
from xinput import xtest  # noqa: E402

import meshmorph  # noqa: E402
from meshmorph import api, bake_result, worker  # noqa: E402

EXAMPLE = pathlib.Path(__file__).resolve().parents[1] / "examples" / "cow_triceratops.json"
PAIRS = json.loads(EXAMPLE.read_text())["pairs"]
TIMEOUT = 300.0
NATIVE_BOUND = 0.5  # issue 12: the library returns within 0.5 s of being asked to stop
ESC_BOUND = 1.0  # key press to CANCELLED: the native 0.5 s and up to 0.5 s for the event loop under load
CPU_BOUND = 0.2  # s of CPU time over the second after the cancel
# Esc comes SECONDS_IN_STAGE into the parameterization, the longest stage of both (10-15 s here), which polls
# the cancel every 0.35 s at most. The repair before it polls only at its start (0.3-0.5 s on this pair
# on a quiet machine, 0.6-1.6 s under a load of 4-5 on 2 cores, when some stage ends of the thesis
# method went 3-4 s without a poll too): a cancel there can miss the 0.5 s bound. This test covers
# the parameterization only, and prints the stage the key came in.
IN_STAGE = "parameterize"
SECONDS_IN_STAGE = 1.5


def view3d():
    window = bpy.context.window_manager.windows[0]
    area = next(a for a in window.screen.areas if a.type == "VIEW_3D")
    region = next(r for r in area.regions if r.type == "WINDOW")
    return {"window": window, "area": area, "region": region}


def subdivided(mesh, levels=2):
    """1-to-4 at the edge midpoints; the input's vertices keep their indices, new ones are appended."""
    V, F = mesh.vertices, mesh.faces
    for _ in range(levels):
        edges = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
        unique, middle = np.unique(edges, axis=0, return_inverse=True)
        middle = middle.reshape(3, -1).T + len(V)  # per face: the midpoints of ab, bc, ca
        V = np.vstack([V, 0.5 * (V[unique[:, 0]] + V[unique[:, 1]])])
        a, b, c = F.T
        ab, bc, ca = middle.T
        F = np.concatenate([np.stack(t, axis=1) for t in ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))])
    return V, F


def set_up():
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    objects = []
    for name in ("cow", "triceratops"):
        V, F = subdivided(api.read_mesh(support.DATA_DIR / f"{name}.off"))
        obj = bpy.data.objects.new(name, bake_result.new_mesh(name, V, F))
        bpy.context.scene.collection.objects.link(obj)
        objects.append(obj)
    cow, triceratops = objects
    bpy.context.scene.meshmorph.source = cow
    cow.meshmorph.target = triceratops
    for pair in PAIRS:
        item = cow.meshmorph.pairs.add()
        item.source_vertex, item.target_vertex, item.name = pair["source"], pair["target"], pair["name"]
    print(f"gui_cancel: {len(cow.data.vertices)} and {len(triceratops.data.vertices)} vertices", flush=True)


def counts():
    return len(bpy.data.objects), len(bpy.data.meshes), len(bpy.data.collections)


def cpu_seconds():
    """User + system CPU time of the whole process from /proc (every thread, ended ones too), less that of the
    rasterizer threads of Mesa's software OpenGL (llvmpipe-N): under Xvfb Blender draws its window on the CPU,
    and in Blender 4.3 the redraws after a cancel (two 46,000-vertex meshes) took 0.7 s of the next second
    there, none of it the worker's. (Were a rasterizer thread to end, its time would count again: only ever
    against the test.)"""
    def ticks(stat):
        fields = stat.read_text().rsplit(")", 1)[1].split()
        return int(fields[11]) + int(fields[12])

    total = ticks(pathlib.Path("/proc/self/stat"))
    for task in pathlib.Path("/proc/self/task").iterdir():
        try:
            if (task / "comm").read_text().startswith("llvmpipe-"):
                total -= ticks(task / "stat")
        except OSError:  # the thread ended meanwhile
            pass
    return total / os.sysconf("SC_CLK_TCK")


def process_threads():
    return len(os.listdir("/proc/self/task"))


def our_threads():
    return [thread for thread in threading.enumerate() if thread.name.startswith("meshmorph")]


def wait_for(condition, what, step=0.01):
    """Yields (keeps the event loop running) until condition() holds."""
    start = time.monotonic()
    while not condition():
        if time.monotonic() - start > TIMEOUT:
            raise AssertionError(f"timed out waiting for {what}")
        yield step


def invoke(operator):
    with bpy.context.temp_override(**view3d()):
        return operator("INVOKE_DEFAULT")


def cancel_with_esc(operator, label):
    before, threads_before = counts(), process_threads()
    started = time.monotonic()
    assert invoke(operator) == {"RUNNING_MODAL"}, f"{label} did not run modally"
    job = worker.running()[0]
    if label == "bake":
        try:  # a second job cannot start meanwhile
            invoke(operator)
        except RuntimeError as error:  # the ERROR report, raised for the calling script
            assert "already running" in str(error), error
        else:
            raise AssertionError("a second job started while one was running")
    # The library at work: the worker in its stage and the process's CPU time growing.
    for delay in wait_for(lambda: job.stage == IN_STAGE or not job.thread.is_alive(), f"{label}: {IN_STAGE}"):
        yield delay
    yield SECONDS_IN_STAGE - 1.0
    cpu_running = cpu_seconds()
    yield 1.0
    cpu_running = cpu_seconds() - cpu_running
    assert job.thread.is_alive() and job.stage == IN_STAGE, (label, job.stage)
    stage = job.stage
    if os.environ.get("MESHMORPH_ARTIFACT_DIR"):  # the status bar's progress, for a person to look at
        path = os.path.join(os.environ["MESHMORPH_ARTIFACT_DIR"], f"cancel_{label.replace(' ', '_')}.png")
        os.makedirs(os.path.dirname(path), exist_ok=True)
        if bpy.app.version >= (4, 0, 0):  # its own screenshot is black under Xvfb and llvmpipe: the X server's
            xtest().screenshot(view3d()["window"], path)
        else:
            with bpy.context.temp_override(**view3d()):
                bpy.ops.screen.screenshot(filepath=path)
    context = view3d()
    xtest().move(context["window"], context["area"].x + 100, context["area"].y + 100)
    xtest().key("Escape")
    pressed = time.monotonic()
    for delay in wait_for(lambda: job.outcome is not None, f"{label} to end after Esc"):
        yield delay
    ended = time.monotonic()
    alive, ours, threads_at_end = job.thread.is_alive(), our_threads(), process_threads()
    cpu_after = cpu_seconds()
    yield 1.0
    cpu_after = cpu_seconds() - cpu_after
    # Counted again a second later: a worker's helper thread that has handed over its result may still be
    # ending at the moment the outcome is seen (19 against 17 once, with ctest running other tests
    # beside it); one left behind is still there.
    threads_after = process_threads()

    esc = job.outcome_at - pressed
    print(f"gui_cancel: {label}: Esc at {pressed - started:.1f} s in '{stage}' ({job.fraction:.0%}); "
          f"key to modal {job.cancel_asked_at - pressed:.3f} s, modal to library told "
          f"{job.stop_told_at - job.cancel_asked_at:.3f} s, library told to worker ended "
          f"{job.ended_at - job.stop_told_at:.3f} s (cancel set to worker ended "
          f"{job.ended_at - job.cancel_asked_at:.3f} s), worker ended to {sorted(job.outcome)[0]} "
          f"{job.outcome_at - job.ended_at:.3f} s; key to {sorted(job.outcome)[0]} {esc:.3f} s "
          f"(seen by the test after {ended - pressed:.3f} s); threads {threads_before} before, {threads_at_end} "
          f"at the end, {threads_after} a second after; CPU {cpu_running:.2f} s in the second before Esc, "
          f"{cpu_after:.2f} s in the second after",
          flush=True)
    assert job.outcome == {"CANCELLED"}, job.outcome
    assert job.stop_told_at is not None, "the library was never told to stop"
    # From the request (the cancel set), not from the callback's first answer: a stage that polls late
    # must count against the library.
    assert job.ended_at - job.cancel_asked_at < NATIVE_BOUND, job.ended_at - job.cancel_asked_at
    assert esc < ESC_BOUND, esc
    assert not alive and not ours, (alive, ours)
    assert threads_after <= threads_before, (threads_before, threads_after)
    assert cpu_running > 0.5, f"the library did not seem to run ({cpu_running:.2f} s CPU in a second)"
    assert cpu_after < CPU_BOUND, cpu_after
    assert counts() == before, (before, counts())
    assert isinstance(job.error, meshmorph.bake.BakeCancelled), repr(job.error)


def steps():
    print(f"gui_cancel: Blender {bpy.app.version_string}", flush=True)  # for quit_status.py
    set_up()
    yield from support.settled()
    print("gui_cancel: Blender's main loop keeps time", flush=True)
    yield from cancel_with_esc(bpy.ops.meshmorph.bake, "bake")
    yield from cancel_with_esc(bpy.ops.meshmorph.stage_previews, "stage previews")
    print("gui_cancel: all checks passed", flush=True)

    # Quit while a bake runs: Blender cancels the modal operator, which stops the worker first.
    assert invoke(bpy.ops.meshmorph.bake) == {"RUNNING_MODAL"}
    job = worker.running()[0]
    for delay in wait_for(lambda: job.stage == IN_STAGE, f"the last bake: {IN_STAGE}"):
        yield delay
    atexit.register(lambda: print(f"gui_cancel: at exit the worker is {'alive' if job.thread.is_alive() else 'gone'}"
                                  f" (asked to stop {job.cancel_asked_at is not None})", flush=True))
    print("gui_cancel: quitting during the bake", flush=True)
    with bpy.context.temp_override(**view3d()):  # quit needs a window (timers run without one)
        bpy.ops.wm.quit_blender()
    yield 30.0
    raise AssertionError("Blender did not quit")


def main():
    generator = steps()

    def tick():
        try:
            return next(generator)
        except Exception:  # a failed check ends Blender with status 1
            traceback.print_exc()
            print("gui_cancel: FAILED", flush=True)
            os._exit(1)

    bpy.app.timers.register(tick, first_interval=1.0)


if bpy.app.background:
    raise SystemExit("gui_cancel.py needs a window: run it under xvfb-run without -b")
# No splash over the window (set before it opens; Blender 4.3 shows its Quick Setup splash otherwise, which stayed
# open through the test's Esc presses).
bpy.context.preferences.view.show_splash = False
meshmorph.register()
main()
