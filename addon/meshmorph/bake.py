"""Bake: the morph of Scene.meshmorph.source into its target as a new object with shape keys.

prepare() reads and validates the scene on the main thread and copies the meshes into numpy arrays;
run() is the library call and touches no Blender data, so the operator runs it on a worker thread
(the native code releases the GIL) while a modal timer shows progress; finish() builds the result.
bake() is the three in a row, for background mode, batch.py and tests.
"""

import threading
import time
import traceback
import types
from dataclasses import dataclass, field

import bpy
import numpy as np

from . import bake_result


class BakeError(Exception):
    """A reason the bake cannot go on, as one line naming the object ("cow: no target object")."""


class BakeCancelled(BakeError):
    pass


def _load_api():
    try:
        from . import api
    except ImportError as error:
        raise BakeError(f"meshmorph's compiled module is missing or does not load ({error}); "
                        "build it with the README's commands") from error
    return api


@dataclass
class BakeJob:
    source_name: str
    target_name: str
    source_vertices: np.ndarray
    source_faces: np.ndarray
    target_vertices: np.ndarray
    target_faces: np.ndarray
    pairs: list
    space: str
    matrix: object  # the result's matrix_world (mathutils.Matrix)
    frame_start: int
    frame_end: int
    messages: list = field(default_factory=list)  # (level, text) for self.report
    method: str = "thesis"  # api.morph's method
    tolerance_percent: float = 0.25


def _mesh_arrays(obj, context, use_modifiers, messages):
    """(vertices in object space, triangles, matrix_world) of obj, with modifiers applied when they
    keep the vertex indices the pairs refer to."""
    from .mesh_data import mesh_arrays

    if use_modifiers and any(modifier.show_viewport for modifier in obj.modifiers):
        depsgraph = context.evaluated_depsgraph_get()
        evaluated = obj.evaluated_get(depsgraph)
        mesh = evaluated.to_mesh()
        try:
            if len(mesh.vertices) == len(obj.data.vertices):
                vertices, faces, notes = mesh_arrays(types.SimpleNamespace(data=mesh))
                messages.append(("INFO", f"{obj.name}: morphing the mesh with its modifiers applied"))
                messages.extend(("INFO", f"{obj.name}: {note}") for note in notes)
                return vertices, faces, evaluated.matrix_world.copy()
            messages.append(("WARNING", f"{obj.name}: modifiers change the vertex count ({len(obj.data.vertices)} "
                                        f"to {len(mesh.vertices)}), so the pairs would not match; morphing the "
                                        "mesh without modifiers"))
        finally:
            evaluated.to_mesh_clear()
    vertices, faces, notes = mesh_arrays(obj)
    messages.extend(("INFO", f"{obj.name}: {note}") for note in notes)
    return vertices, faces, obj.matrix_world.copy()


def _world(vertices, matrix):
    M = np.array(matrix, dtype=np.float64)
    return vertices @ M[:3, :3].T + M[:3, 3]


def validate_pairs(source, target, pairs):
    """Raises BakeError for no pairs, indices out of range or a vertex used twice."""
    if len(pairs) < 1:
        raise BakeError(f"{source.name}: no feature pairs; add at least one pair in the Morph tab")
    for obj, column, side in ((source, 0, "source"), (target, 1, "target")):
        count = len(obj.data.vertices)
        seen = {}
        for k, pair in enumerate(pairs):
            index, label = pair[column], pair[2] or f"pair {k + 1}"
            if not 0 <= index < count:
                raise BakeError(f"{obj.name}: {label} uses {side} vertex {index}, but the mesh has {count} vertices")
            if index in seen:
                raise BakeError(f"{obj.name}: {seen[index]} and {label} both use {side} vertex {index}")
            seen[index] = label


def prepare(context, check_frames=True):
    """Reads the scene's settings, validates them and copies both meshes: a BakeJob."""
    settings = context.scene.meshmorph
    source = settings.source
    if source is None:
        raise BakeError(f"{context.scene.name}: no source object; choose one in the Morph tab")
    target = source.meshmorph.target
    if target is None:
        raise BakeError(f"{source.name}: no target object; choose the mesh it morphs into")
    for obj in (source, target):
        if obj.type != "MESH":
            raise BakeError(f"{obj.name}: not a mesh object")
    if target == source:
        raise BakeError(f"{source.name}: the target is the source itself; choose another object")
    if check_frames and settings.frame_end <= settings.frame_start:
        raise BakeError(f"{context.scene.name}: the morph's frame range {settings.frame_start}-{settings.frame_end} "
                        "is empty; the end must come after the start")
    pairs = [(p.source_vertex, p.target_vertex, p.name) for p in source.meshmorph.pairs]
    validate_pairs(source, target, pairs)

    messages = []
    Vs, Fs, Ms = _mesh_arrays(source, context, settings.use_modifiers, messages)
    Vt, Ft, Mt = _mesh_arrays(target, context, settings.use_modifiers, messages)
    if settings.space == "WORLD":
        from mathutils import Matrix

        Vs, Vt, matrix = _world(Vs, Ms), _world(Vt, Mt), Matrix.Identity(4)
    else:
        matrix = source.matrix_world.copy()
    return BakeJob(source.name, target.name, Vs, Fs, Vt, Ft, pairs, settings.space, matrix,
                   settings.frame_start, settings.frame_end, messages, settings.method.lower(), settings.tolerance)


def _named(message, job):
    """The library's message with "source"/"target" replaced by the object's name."""
    for side, name in (("source", job.source_name), ("target", job.target_name)):
        if message.startswith(side + ":"):
            return name + message[len(side):]
    return f"{job.source_name}: {message}"


def run(job, progress=None):
    """The library call; no Blender data is touched, so it may run on another thread."""
    api = _load_api()
    try:
        return api.morph(job.source_vertices, job.source_faces, job.target_vertices, job.target_faces, job.pairs,
                         progress=progress, method=job.method, tolerance_percent=job.tolerance_percent)
    except api.CancelledError as error:
        raise BakeCancelled(f"{job.source_name}: bake cancelled; nothing was created") from error
    except (api.Error, ValueError) as error:
        raise BakeError(_named(str(error), job)) from error


def finish(context, job, result):
    """Makes the result object from run()'s arrays."""
    source, target = bpy.data.objects.get(job.source_name), bpy.data.objects.get(job.target_name)
    if source is None or target is None:
        raise BakeError(f"{job.source_name if source is None else job.target_name}: the object was removed "
                        "while baking")
    obj = bake_result.build_result(context, source, target, result["faces"], result["source"], result["target"],
                                   job.matrix, job.frame_start, job.frame_end)
    metamesh = result["report"]["metamesh"]
    job.messages.append(("INFO", f"{obj.name}: {metamesh['vertices']} vertices, {metamesh['faces']} triangles, "
                                 f"{result['report']['seconds']['total']:.1f} s"))
    return obj


def bake(context, progress=None):
    """prepare, run and finish on this thread: (result object, job, library result)."""
    job = prepare(context)
    result = run(job, progress)
    return finish(context, job, result), job, result


def unexpected(context, error):
    """A BakeError for an error that is not one of the bake's reasons (a bug, a stale compiled module);
    the traceback goes to the console for the bug report."""
    traceback.print_exception(type(error), error, error.__traceback__)
    source = context.scene.meshmorph.source
    name = source.name if source is not None else context.scene.name
    first = str(error).splitlines()[0] if str(error) else ""
    return BakeError(f"{name}: bake failed ({type(error).__name__}: {first}); see the console")


_RUNNING = set()  # the modal bakes in progress (one at a time)
# After Esc, how long the modal bake waits for the library to stop; it polls the progress callback
# inside every long loop and stops within 0.5 s (tests/morph/cancel_morph.cpp), so this is a fallback.
ABANDON_AFTER_SECONDS = 1.0


def is_running():
    """Whether a modal bake is running; the panel greys its Bake button meanwhile."""
    return bool(_RUNNING)


_printed_stage = [None]


def _print_progress(fraction, stage):
    # The library calls this from inside its long loops (every few ms): print each stage once.
    if stage != _printed_stage[0]:
        _printed_stage[0] = stage
        print(f"meshmorph: {fraction:4.0%} {stage}", flush=True)
    return True


class MESHMORPH_OT_bake(bpy.types.Operator):
    """Bake the morph of the scene's source into its target as a new object with shape keys Basis and
    Target, keyframed over the frame range (Esc cancels)"""

    bl_idname = "meshmorph.bake"
    bl_label = "Bake Morph"
    bl_options = {"REGISTER", "UNDO"}

    def _report_all(self, messages):
        for level, text in messages:
            self.report({level}, text)

    def _fail(self, error):
        # A cancel is the user's choice, not a failure of the bake.
        self.report({"WARNING"} if isinstance(error, BakeCancelled) else {"ERROR"}, str(error))
        return {"CANCELLED"}

    def execute(self, context):
        try:
            obj, job, _ = bake(context, _print_progress if bpy.app.background else None)
        except BakeError as error:
            return self._fail(error)
        except Exception as error:  # a bug, or a module that does not match api.py: a report, not a traceback
            return self._fail(unexpected(context, error))
        self._report_all(job.messages)
        return {"FINISHED"}

    def invoke(self, context, event):
        if bpy.app.background or context.window is None:
            return self.execute(context)
        if is_running():
            self.report({"ERROR"}, "A bake is already running; wait for it or press Esc to cancel it")
            return {"CANCELLED"}
        try:
            self._job = prepare(context)
        except BakeError as error:
            return self._fail(error)
        except Exception as error:
            return self._fail(unexpected(context, error))
        self._cancel = threading.Event()
        self._state = {"fraction": 0.0, "stage": "starting", "result": None, "error": None}
        self._worker = threading.Thread(target=self._work, name="meshmorph bake", daemon=True)
        self._worker.start()
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.progress_begin(0, 100)
        wm.modal_handler_add(self)
        _RUNNING.add(self._job.source_name)
        self._show(context)
        return {"RUNNING_MODAL"}

    def _work(self):
        def progress(fraction, stage):
            self._state["fraction"], self._state["stage"] = fraction, stage
            return not self._cancel.is_set()

        try:
            self._state["result"] = run(self._job, progress)
        except BaseException as error:  # handed to the main thread, which reports it
            self._state["error"] = error

    def _show(self, context):
        percent = int(100 * self._state["fraction"])
        stage = "cancelling" if self._cancel.is_set() else self._state["stage"]
        text = f"Baking morph {self._job.source_name} to {self._job.target_name}: {stage} {percent}%  (Esc to cancel)"
        if text == getattr(self, "_shown", None):
            return  # redraw only on news; the viewport may be slow to draw
        self._shown = text
        context.window_manager.progress_update(percent)
        if context.workspace is not None:
            context.workspace.status_text_set(text)
        elif context.area is not None:
            context.area.header_text_set(text)

    def _end(self, context):
        _RUNNING.discard(self._job.source_name)
        wm = context.window_manager
        wm.event_timer_remove(self._timer)
        wm.progress_end()
        if context.workspace is not None:
            context.workspace.status_text_set(None)
        elif context.area is not None:
            context.area.header_text_set(None)

    def modal(self, context, event):
        if event.type == "ESC" and event.value == "PRESS" and not self._cancel.is_set():
            self._cancel.set()
            self._cancelled_at = time.monotonic()
        if event.type != "TIMER":
            return {"RUNNING_MODAL"}
        if self._worker.is_alive():
            if self._cancel.is_set() and time.monotonic() - self._cancelled_at > ABANDON_AFTER_SECONDS:
                # The library should have stopped by now; rather than keep the user waiting, leave the
                # worker to end in the background and drop whatever it returns.
                self._end(context)
                self.report({"WARNING"}, f"{self._job.source_name}: bake cancelled; nothing was created "
                                         "(the library ends its current stage in the background)")
                return {"CANCELLED"}
            self._show(context)
            return {"RUNNING_MODAL"}
        self._end(context)
        error = self._state["error"]
        if error is None and self._cancel.is_set():
            error = BakeCancelled(f"{self._job.source_name}: bake cancelled; nothing was created")
        try:
            if error is not None:
                raise error
            finish(context, self._job, self._state["result"])
        except BakeError as failure:
            return self._fail(failure)
        except Exception as failure:  # a bug must still end the modal operator cleanly
            return self._fail(unexpected(context, failure))
        self._report_all(self._job.messages)
        return {"FINISHED"}


class MESHMORPH_OT_stage_previews(bpy.types.Operator):
    """Show the morph's stages side by side: each input simplified, its sphere or disk map, and the map
    after aligning the feature pairs (pairs marked)"""

    bl_idname = "meshmorph.stage_previews"
    bl_label = "Stage Previews"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        from . import stages

        try:
            collection, messages = stages.make_previews(context)
        except BakeError as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        except Exception as error:
            self.report({"ERROR"}, str(unexpected(context, error)))
            return {"CANCELLED"}
        for level, text in messages:
            self.report({level}, text)
        return {"FINISHED"}


class MESHMORPH_PT_bake(bpy.types.Panel):
    bl_label = "Bake"
    bl_idname = "MESHMORPH_PT_bake"
    bl_parent_id = "MESHMORPH_PT_main"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Morph"

    def draw(self, context):
        layout = self.layout
        settings = context.scene.meshmorph
        layout.use_property_split = True
        layout.use_property_decorate = False
        column = layout.column(align=True)
        column.prop(settings, "frame_start", text="Frame Start")
        column.prop(settings, "frame_end", text="End")
        layout.prop(settings, "space")
        layout.prop(settings, "use_modifiers")
        layout.prop(settings, "method")
        if settings.method == "COMMON":
            layout.prop(settings, "tolerance")
        row = layout.row(align=True)
        row.scale_y = 1.4
        row.enabled = not is_running()
        row.operator(MESHMORPH_OT_bake.bl_idname, icon="SHAPEKEY_DATA", text="Baking..." if is_running() else None)
        layout.operator(MESHMORPH_OT_stage_previews.bl_idname, icon="SPHERE")
        obj = context.active_object
        if obj is not None and obj.meshmorph.role == "RESULT" and bake_result.CONTROL in obj:
            layout.prop(obj, bake_result.CONTROL_PATH, text="Morph", slider=True)


OPERATORS = (MESHMORPH_OT_bake, MESHMORPH_OT_stage_previews)
CLASSES = OPERATORS + (MESHMORPH_PT_bake,)


def register():
    for cls in OPERATORS:
        bpy.utils.register_class(cls)
    # The sub-panel needs its parent, the Morph tab's main panel (panel.py); without it (an older
    # checkout, a partial install) the operators still work from scripts and F3.
    if hasattr(bpy.types, "MESHMORPH_PT_main"):
        bpy.utils.register_class(MESHMORPH_PT_bake)


def unregister():
    if MESHMORPH_PT_bake.is_registered:
        bpy.utils.unregister_class(MESHMORPH_PT_bake)
    for cls in reversed(OPERATORS):
        bpy.utils.unregister_class(cls)
