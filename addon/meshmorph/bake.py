"""Bake, the job: the morph of Scene.meshmorph.source into its target as a new object with shape keys.

prepare() reads and validates the scene on the main thread and copies the meshes into numpy arrays;
run() is the library calls and touches no Blender data, so the operator (bake_operators.py) runs it on
a worker thread (worker.py; the native code releases the GIL) while a modal timer shows progress;
finish() builds the result. bake() is the three in a row, for background mode, batch.py and tests. The
panel is bake_panel.py.
"""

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
    """The native module, imported on first use (the add-on's one way), so that registering is cheap and
    a missing build gives a report instead of a failed register."""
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
    method: str = "common"  # api.morph's method
    tolerance_percent: float = 0.25
    interpolation: str = "arap"  # api.interpolate's method
    in_betweens: int = 8  # shape keys between Basis and Target
    surfaces: dict = field(default_factory=dict)  # 'source', 'target': surface_data.Surface
    repair: str = "safe"  # api.morph's repair


def _mesh_arrays(obj, context, use_modifiers, messages):
    """(vertices in object space, triangles, matrix_world, surface_data.Surface) of obj, with modifiers
    applied when they keep the vertex indices the pairs refer to."""
    from .mesh_data import mesh_arrays
    from .surface_data import read_surface

    if use_modifiers and any(modifier.show_viewport for modifier in obj.modifiers):
        depsgraph = context.evaluated_depsgraph_get()
        evaluated = obj.evaluated_get(depsgraph)
        mesh = evaluated.to_mesh()
        try:
            if len(mesh.vertices) == len(obj.data.vertices):
                vertices, faces, notes = mesh_arrays(types.SimpleNamespace(data=mesh))
                messages.append(("INFO", f"{obj.name}: morphing the mesh with its modifiers applied"))
                messages.extend(("INFO", f"{obj.name}: {note}") for note in notes)
                return vertices, faces, evaluated.matrix_world.copy(), read_surface(obj, mesh)
            messages.append(("WARNING", f"{obj.name}: modifiers change the vertex count ({len(obj.data.vertices)} "
                                        f"to {len(mesh.vertices)}), so the pairs would not match; morphing the "
                                        "mesh without modifiers"))
        finally:
            evaluated.to_mesh_clear()
    vertices, faces, notes = mesh_arrays(obj)
    messages.extend(("INFO", f"{obj.name}: {note}") for note in notes)
    return vertices, faces, obj.matrix_world.copy(), read_surface(obj, obj.data)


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
    Vs, Fs, Ms, source_surface = _mesh_arrays(source, context, settings.use_modifiers, messages)
    Vt, Ft, Mt, target_surface = _mesh_arrays(target, context, settings.use_modifiers, messages)
    if settings.space == "WORLD":
        from mathutils import Matrix

        Vs, Vt, matrix = _world(Vs, Ms), _world(Vt, Mt), Matrix.Identity(4)
    else:
        matrix = source.matrix_world.copy()
    return BakeJob(source.name, target.name, Vs, Fs, Vt, Ft, pairs, settings.space, matrix,
                   settings.frame_start, settings.frame_end, messages, settings.method.lower(), settings.tolerance,
                   settings.interpolation.lower(), settings.in_betweens,
                   {"source": source_surface, "target": target_surface}, settings.repair.lower().replace("_", "-"))


def _named(message, job):
    """The library's message with "source"/"target" replaced by the object's name."""
    for side, name in (("source", job.source_name), ("target", job.target_name)):
        if message.startswith(side + ":"):
            return name + message[len(side):]
    return f"{job.source_name}: {message}"


def _inside_out(job):
    """The names of the closed inputs whose faces point inward (negative volume), as the library gets them."""
    api = _load_api()
    return [name for name, V, F in ((job.source_name, job.source_vertices, job.source_faces),
                                    (job.target_name, job.target_vertices, job.target_faces))
            if api.info(V, F)["topology"] == "sphere" and api.signed_volume(V, F) < 0]


def explained(error, job):
    """The library's error as the BakeError's message: named by object; an inside-out input named as such
    (with repair "none" the library sees only that the pairs cannot be aligned); and the job's warnings,
    since a dropped modifier is often why the morph failed."""
    message = _named(str(error), job)
    if job.repair == "none" and not isinstance(error, ValueError):
        inward = _inside_out(job)
        if inward:
            message = (f"{' and '.join(inward)}: the faces point inward (the mesh is inside out: flipped normals), "
                       "which is likely why it cannot be matched to the other mesh; recalculate the normals "
                       "outside (Edit Mode, Mesh > Normals > Recalculate Outside) or set Repair to Safe (the "
                       f"library: {message})")
    warnings = [text for level, text in job.messages if level == "WARNING"]
    return message + "".join(f"; note {text}" for text in warnings)


def warn_inside_out(job):
    """With repair "none" a morph with an inside-out input can still succeed (the thesis method does):
    says so in job.messages, since the result then faces inward too."""
    if job.repair == "none":
        job.messages.extend(("WARNING", f"{name}: the faces point inward (the mesh is inside out: flipped "
                                        "normals), and so do the result's; Repair Safe turns them outward")
                            for name in _inside_out(job))


MORPH_SHARE = 0.9  # of the progress bar; the in-betweens take the rest


def run(job, progress=None):
    """The library calls, the morph then its in-betweens; no Blender data is touched, so it may run on
    another thread. The library's result with "in_betweens": the shapes at t = i / (K + 1), i = 1..K; with
    "carried", the inputs' UVs, colours, materials and shading for the result."""
    from . import carry

    api = _load_api()
    morph_progress = None if progress is None else lambda f, stage: progress(MORPH_SHARE * f, stage)
    try:
        result = api.morph(job.source_vertices, job.source_faces, job.target_vertices, job.target_faces, job.pairs,
                           progress=morph_progress, method=job.method, tolerance_percent=job.tolerance_percent,
                           repair=job.repair)
        ts = [i / (job.in_betweens + 1) for i in range(1, job.in_betweens + 1)]
        started = time.perf_counter()
        stage = f"{job.interpolation} in-betweens"
        step_progress = None if progress is None else \
            lambda f: progress(MORPH_SHARE + (1 - MORPH_SHARE) * f, stage)
        if step_progress is not None and step_progress(0.0) is False:
            raise api.CancelledError("cancelled")
        result["in_betweens"] = api.interpolate(result["faces"], result["source"], result["target"], ts,
                                                method=job.interpolation, progress=step_progress) if ts else []
        result["report"]["seconds"]["in_betweens"] = time.perf_counter() - started
        inputs = {"source": (job.source_vertices, job.source_faces), "target": (job.target_vertices, job.target_faces)}
        result["carried"] = carry.carry(api, inputs, job.surfaces, result)  # UVs, colours, materials, shading
        warn_inside_out(job)
        if progress is not None:
            progress(1.0, "done")
        return result
    except api.CancelledError as error:
        raise BakeCancelled(f"{job.source_name}: bake cancelled; nothing was created") from error
    except (api.Error, ValueError) as error:
        raise BakeError(explained(error, job)) from error


def finish(context, job, result):
    """Makes the result object from run()'s arrays."""
    source, target = bpy.data.objects.get(job.source_name), bpy.data.objects.get(job.target_name)
    if source is None or target is None:
        raise BakeError(f"{job.source_name if source is None else job.target_name}: the object was removed "
                        "while baking")
    obj = bake_result.build_result(context, source, target, result["faces"], result["source"], result["target"],
                                   job.matrix, job.frame_start, job.frame_end, result.get("in_betweens", ()))
    carried = ""
    if "carried" in result:
        from .surface_data import apply_to_result

        result["report"]["carried"], carried, warnings = apply_to_result(
            obj, job.surfaces, result["carried"], {"source": job.source_name, "target": job.target_name})
        job.messages.extend(warnings)
    # What the repairs did, named by object ("Suzanne: morphing the largest of its 3 pieces; ...").
    for side, name in (("source", job.source_name), ("target", job.target_name), ("result", obj.name)):
        job.messages.extend(("INFO", f"{name}: {note}") for note in result["report"].get("notes", {}).get(side, []))
    metamesh, seconds = result["report"]["metamesh"], result["report"]["seconds"]
    between = (f", {job.in_betweens} {'ARAP' if job.interpolation == 'arap' else 'linear'} in-betweens "
               f"({seconds.get('in_betweens', 0.0):.1f} s)") if job.in_betweens else ", linear (no in-betweens)"
    job.messages.append(("INFO", f"{obj.name}: {metamesh['vertices']} vertices, {metamesh['faces']} triangles, "
                                 f"{seconds['total']:.1f} s{between}" + (f"; {carried}" if carried else "")))
    return obj


def include_frames(scene, job):
    """Widens the scene's frame range to hold the bake's frames, for playback in the GUI; a message says
    so when it changed."""
    start, end = min(scene.frame_start, job.frame_start), max(scene.frame_end, job.frame_end)
    if (start, end) != (scene.frame_start, scene.frame_end):
        # frame_end first: Blender moves the end when the start passes it.
        scene.frame_end, scene.frame_start = end, start
        job.messages.append(("INFO", f"{scene.name}: frame range set to {start}-{end} to include the morph's "
                                     f"frames {job.frame_start}-{job.frame_end}"))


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


_printed_stage = [None]


def _print_progress(fraction, stage):
    # The library calls this from inside its long loops (every few ms): print each stage once.
    if stage != _printed_stage[0]:
        _printed_stage[0] = stage
        print(f"meshmorph: {fraction:4.0%} {stage}", flush=True)
    return True
