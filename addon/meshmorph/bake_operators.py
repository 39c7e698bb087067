"""The bake's operators: Bake Morph (modal, on a worker thread, Esc cancels; plain execute in background
mode and from scripts) and Stage Previews. The job they run is bake.py's; they call it through the
module (bake.run, ...) so that tests can stand in for a part of it."""

import threading
import time

import bpy

from . import bake


class MESHMORPH_OT_bake(bpy.types.Operator):
    """Bake the morph of the scene's source into its target as a new object with shape keys Basis, the
    in-betweens and Target, played by its morph control over the frame range (Esc cancels)"""

    bl_idname = "meshmorph.bake"
    bl_label = "Bake Morph"
    bl_options = {"REGISTER", "UNDO"}

    def _report_all(self, messages):
        for level, text in messages:
            self.report({level}, text)

    def _fail(self, error):
        # A cancel is the user's choice, not a failure of the bake.
        self.report({"WARNING"} if isinstance(error, bake.BakeCancelled) else {"ERROR"}, str(error))
        return {"CANCELLED"}

    def execute(self, context):
        try:
            obj, job, _ = bake.bake(context, bake._print_progress if bpy.app.background else None)
            bake.include_frames(context.scene, job)
        except bake.BakeError as error:
            return self._fail(error)
        except Exception as error:  # a bug, or a module that does not match api.py: a report, not a traceback
            return self._fail(bake.unexpected(context, error))
        self._report_all(job.messages)
        return {"FINISHED"}

    def invoke(self, context, event):
        if bpy.app.background or context.window is None:
            return self.execute(context)
        if bake.is_running():
            self.report({"ERROR"}, "A bake is already running; wait for it or press Esc to cancel it")
            return {"CANCELLED"}
        try:
            self._job = bake.prepare(context)
        except bake.BakeError as error:
            return self._fail(error)
        except Exception as error:
            return self._fail(bake.unexpected(context, error))
        self._cancel = threading.Event()
        self._state = {"fraction": 0.0, "stage": "starting", "result": None, "error": None}
        self._worker = threading.Thread(target=self._work, name="meshmorph bake", daemon=True)
        self._worker.start()
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.progress_begin(0, 100)
        wm.modal_handler_add(self)
        bake._RUNNING.add(self._job.source_name)
        self._show(context)
        return {"RUNNING_MODAL"}

    def _work(self):
        def progress(fraction, stage):
            self._state["fraction"], self._state["stage"] = fraction, stage
            return not self._cancel.is_set()

        try:
            self._state["result"] = bake.run(self._job, progress)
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
        bake._RUNNING.discard(self._job.source_name)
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
            if self._cancel.is_set() and time.monotonic() - self._cancelled_at > bake.ABANDON_AFTER_SECONDS:
                # The library looks for a cancel between its stages only; rather than keep the user waiting
                # for a long stage, leave the worker to stop at the next one and drop whatever it returns.
                self._end(context)
                self.report({"WARNING"}, f"{self._job.source_name}: bake cancelled; nothing was created "
                                         "(the library ends its current stage in the background)")
                return {"CANCELLED"}
            self._show(context)
            return {"RUNNING_MODAL"}
        self._end(context)
        error = self._state["error"]
        if error is None and self._cancel.is_set():
            error = bake.BakeCancelled(f"{self._job.source_name}: bake cancelled; nothing was created")
        try:
            if error is not None:
                raise error
            bake.finish(context, self._job, self._state["result"])
            bake.include_frames(context.scene, self._job)
        except bake.BakeError as failure:
            return self._fail(failure)
        except Exception as failure:  # a bug must still end the modal operator cleanly
            return self._fail(bake.unexpected(context, failure))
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
        except bake.BakeError as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        except Exception as error:
            self.report({"ERROR"}, str(bake.unexpected(context, error)))
            return {"CANCELLED"}
        for level, text in messages:
            self.report({level}, text)
        return {"FINISHED"}


class MESHMORPH_OT_update_export_keys(bpy.types.Operator):
    """Key the baked result's shape keys again from its morph control, after the control was retimed:
    the drivers play in Blender, exporters (glTF) read these keys"""

    bl_idname = "meshmorph.update_export_keys"
    bl_label = "Update Export Keys"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.meshmorph.role == "RESULT" and obj.data.shape_keys is not None

    def execute(self, context):
        from . import shape_keys

        obj = context.active_object
        frames = shape_keys.rekey(obj)
        if frames is None:
            self.report({"ERROR"}, f"{obj.name}: the morph control has no keyframes to follow")
            return {"CANCELLED"}
        self.report({"INFO"}, f"{obj.name}: shape keys keyed from the morph control over frames "
                              f"{frames[0]}-{frames[1]}")
        return {"FINISHED"}


CLASSES = (MESHMORPH_OT_bake, MESHMORPH_OT_stage_previews, MESHMORPH_OT_update_export_keys)

register, unregister = bpy.utils.register_classes_factory(CLASSES)
