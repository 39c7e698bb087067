"""The add-on's one way of running native work in the background: a worker thread per job and a modal
operator mixin that shows its progress and cancels it on Esc. Bake Morph and Stage Previews use it.

The job is split as bake.py's is: prepare (main thread, reads Blender data), run (the worker, touches
no Blender data; the native code releases the GIL) and finish (main thread, builds the result). A
cancel is asked through the progress callback, which the library polls inside its long loops, so it
stops within 0.5 s (tests/morph/cancel_morph.cpp; the input repair at the start polls only at its end,
0.3-0.5 s on a 46k-vertex pair); the operator ends only once the worker has, so nothing runs on after a
cancel and quitting finds no native code in flight.
"""

import atexit
import threading
import time

import bpy

from . import bake

# After Esc, how long the operator waits for the worker before giving up on it. The library stops
# within 0.5 s; this is only for a bug there, so that the window is not held for ever.
GIVE_UP_AFTER_SECONDS = 5.0
# Quitting Blender with a worker in native code would end it mid-call (a crash on exit): wait this long.
JOIN_ON_EXIT_SECONDS = 5.0
TIMER_SECONDS = 0.05  # how often the operator looks at the worker; the bound on its part of the latency

_RUNNING = []  # the Worker of each job in progress (one at a time)


def is_running():
    """Whether a background job is running; the panel greys its buttons meanwhile."""
    return any(worker.thread.is_alive() for worker in _RUNNING)


def running():
    """The workers in progress (for tests that time a cancel)."""
    return [worker for worker in _RUNNING if worker.thread.is_alive()]


class Worker:
    """run(progress) on a thread of its own. progress(fraction, stage) says stop once cancel is set. The
    times (time.monotonic) are kept for the tests that time a cancel: when stop was asked (Esc), when
    the library was first told to stop, and when the thread ended."""

    def __init__(self, name, run):
        self._run = run
        self.cancel = threading.Event()
        self.fraction, self.stage = 0.0, "starting"
        self.result = self.error = None
        self.cancel_asked_at = self.stop_told_at = self.ended_at = None
        self.outcome = self.outcome_at = None  # what the operator returned ({'CANCELLED'}, ...) and when
        self.thread = threading.Thread(target=self._work, name=f"meshmorph {name}", daemon=True)

    def start(self):
        _RUNNING.append(self)
        self.thread.start()

    def request_cancel(self):
        if not self.cancel.is_set():
            self.cancel_asked_at = time.monotonic()
            self.cancel.set()

    def _progress(self, fraction, stage):
        # Called from inside the library's loops (every few ms): keep it cheap.
        self.fraction, self.stage = fraction, stage
        if self.cancel.is_set():
            if self.stop_told_at is None:
                self.stop_told_at = time.monotonic()
            return False
        return True

    def _work(self):
        try:
            self.result = self._run(self._progress)
        except BaseException as error:  # handed to the main thread, which reports it
            self.error = error
        finally:
            self.ended_at = time.monotonic()
            _RUNNING.remove(self)

    def stop(self, timeout):
        """Cancels and waits up to timeout seconds: whether the thread has ended."""
        self.request_cancel()
        self.thread.join(timeout)
        return not self.thread.is_alive()


@atexit.register
def _stop_all():
    # Python finalizes while Blender quits; a worker still in the library would be cut off there.
    for worker in list(_RUNNING):
        worker.stop(JOIN_ON_EXIT_SECONDS)


class ModalJob:
    """Mixin for an operator that runs a job modally. Subclasses give:

    - job_prepare(context) -> job (raises bake.BakeError), with job.source_name and job.messages
    - job_run(job, progress) -> result, on the worker
    - job_finish(context, job, result), on the main thread; messages go to job.messages
    - job_title(job) -> "Baking morph cow to triceratops", for the status bar
    - job_cancelled(job) -> the message of a cancel
    execute() (background mode, scripts) runs the three on this thread.
    """

    def _report_all(self, messages):
        for level, text in messages:
            self.report({level}, text)

    def _fail(self, error):
        # A cancel is the user's choice, not a failure.
        self.report({"WARNING"} if isinstance(error, bake.BakeCancelled) else {"ERROR"}, str(error))
        return {"CANCELLED"}

    def execute(self, context):
        try:
            job = self.job_prepare(context)
            result = self.job_run(job, bake._print_progress if bpy.app.background else None)
            self.job_finish(context, job, result)
        except bake.BakeError as error:
            return self._fail(error)
        except Exception as error:  # a bug, or a module that does not match api.py: a report, not a traceback
            return self._fail(bake.unexpected(context, error))
        self._report_all(job.messages)
        return {"FINISHED"}

    def invoke(self, context, event):
        if bpy.app.background or context.window is None:
            return self.execute(context)
        if is_running():
            self.report({"ERROR"}, "A bake or stage preview is already running; wait for it or press Esc to "
                                   "cancel it")
            return {"CANCELLED"}
        try:
            self._job = self.job_prepare(context)
        except bake.BakeError as error:
            return self._fail(error)
        except Exception as error:
            return self._fail(bake.unexpected(context, error))
        job = self._job
        self._worker = Worker(self.bl_idname, lambda progress: self.job_run(job, progress))
        self._worker.start()
        wm = context.window_manager
        self._timer = wm.event_timer_add(TIMER_SECONDS, window=context.window)
        wm.progress_begin(0, 100)
        wm.modal_handler_add(self)
        self._show(context)
        return {"RUNNING_MODAL"}

    def _show(self, context):
        worker = self._worker
        percent = int(100 * worker.fraction)
        stage = "cancelling" if worker.cancel.is_set() else worker.stage
        text = f"{self.job_title(self._job)}: {stage} {percent}%  (Esc to cancel)"
        if text == getattr(self, "_shown", None):
            return  # redraw only on news; the viewport may be slow to draw
        self._shown = text
        context.window_manager.progress_update(percent)
        if context.workspace is not None:
            context.workspace.status_text_set(text)
        elif context.area is not None:
            context.area.header_text_set(text)

    def _end(self, context):
        wm = context.window_manager
        wm.event_timer_remove(self._timer)
        wm.progress_end()
        if context.workspace is not None:
            context.workspace.status_text_set(None)
        elif context.area is not None:
            context.area.header_text_set(None)

    def modal(self, context, event):
        answer = self._step(context, event)
        if answer != {"RUNNING_MODAL"}:
            self._worker.outcome, self._worker.outcome_at = answer, time.monotonic()
        return answer

    def _step(self, context, event):
        worker = self._worker
        if event.type == "ESC" and event.value == "PRESS":
            worker.request_cancel()
        if event.type != "TIMER":
            return {"RUNNING_MODAL"}
        if worker.thread.is_alive():
            if worker.cancel.is_set() and time.monotonic() - worker.cancel_asked_at > GIVE_UP_AFTER_SECONDS:
                # Only a library bug gets here; the worker's result is dropped whenever it ends.
                self._end(context)
                self.report({"ERROR"}, f"{self.job_cancelled(self._job)} (the library did not stop within "
                                       f"{GIVE_UP_AFTER_SECONDS:.0f} s and ends in the background)")
                return {"CANCELLED"}
            self._show(context)
            return {"RUNNING_MODAL"}
        self._end(context)
        error = worker.error
        if error is None and worker.cancel.is_set():  # the job ended just as Esc came: still a cancel
            error = bake.BakeCancelled(self.job_cancelled(self._job))
        try:
            if error is not None:
                raise error
            self.job_finish(context, self._job, worker.result)
        except bake.BakeError as failure:
            return self._fail(failure)
        except Exception as failure:  # a bug must still end the modal operator cleanly
            return self._fail(bake.unexpected(context, failure))
        self._report_all(self._job.messages)
        return {"FINISHED"}

    def cancel(self, context):
        # Blender calls this when the window closes under the running operator (quit, a file loaded):
        # stop the worker before Blender and Python go away.
        if not self._worker.stop(JOIN_ON_EXIT_SECONDS):
            print(f"meshmorph: the {self.bl_label} worker did not stop within {JOIN_ON_EXIT_SECONDS:.0f} s",
                  flush=True)
        try:
            self._end(context)
        except Exception as error:  # the window manager may be half gone; the worker is what mattered
            print(f"meshmorph: ending the {self.bl_label} progress display: {error}", flush=True)
