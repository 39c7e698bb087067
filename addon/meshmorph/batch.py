"""Headless bake, for batch and render-farm jobs: the add-on's own bake from the command line.

    blender -b --factory-startup --python-exit-code 1 --python addon/meshmorph/batch.py -- \\
        --source S --target T --pairs P.json --out OUT.blend \\
        [--frame-start A --frame-end B] [--space world|object] [--up y|z] [--blend IN.blend] \\
        [--interpolation arap|linear] [--in-betweens K] [--repair none|safe|fill-holes] [--normalize-scale]

S and T are mesh files (.off .obj .ply .stl, read with meshmorph.api.read_mesh) or names of mesh
objects in the opened .blend (`blender -b IN.blend --python ...` or --blend IN.blend). A file becomes
a new object named after the file; its vertices are turned from Y-up (the convention of OBJ and of
the libcgal-demo meshes) to Blender's Z-up, (x, y, z) -> (x, -z, y), as Blender's OBJ importer does,
unless --up z. Vertex order is kept, so the pairs' indices stay valid. Without a .blend the job
starts from an empty file and sets the scene's frame range to the morph's. The in-betweens (default 8,
ARAP, as in the add-on) are shape keys chained on the morph control; 0 gives a linear morph.

--normalize-scale scales the target to the source's size (bounding-box diagonal, in the bake's space) about
its bounding-box centre before morphing, so that a target many times larger does not dominate the blend; it
scales the bake's copies of the vertices, never the objects, and says by how much. The result's t = 0 is
the source as it stands.

The pairs, the target and the settings are stored on the source object and the scene, exactly as the
Morph tab stores them, and the bake is the add-on's (meshmorph.bake.bake). OUT.blend is saved at its
absolute path, with the source and target hidden in renders (hide_render, in the saved file only:
an input .blend is not written) so that rendering it shows the morph alone. Any error ends Blender
with exit status 1 and one line on stderr.
"""

import argparse
import pathlib
import sys

import bpy
import numpy as np

MESH_SUFFIXES = {".off", ".obj", ".ply", ".stl"}


class BatchError(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, not argparse's usage block
        raise BatchError(message)


def parse_arguments(argv):
    parser = _Parser(prog="meshmorph batch.py", add_help=False)
    parser.add_argument("--source", required=True)
    parser.add_argument("--target", required=True)
    parser.add_argument("--pairs", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--frame-start", type=int)
    parser.add_argument("--frame-end", type=int)
    parser.add_argument("--space", choices=("world", "object"), default="world")
    parser.add_argument("--up", choices=("y", "z"), default="y")
    parser.add_argument("--repair", choices=("none", "safe", "fill-holes"), default="safe")
    parser.add_argument("--blend")
    parser.add_argument("--interpolation", choices=("arap", "linear"), default="arap")
    parser.add_argument("--in-betweens", type=int, default=8)
    parser.add_argument("--normalize-scale", action="store_true")
    args = parser.parse_args(argv)
    if not 0 <= args.in_betweens <= 64:
        raise BatchError(f"--in-betweens {args.in_betweens}: must be from 0 to 64")
    if not args.out.endswith(".blend"):
        raise BatchError(f"--out {args.out}: must name a .blend file")
    return args


def _script_arguments():
    return sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []


def ensure_registered():
    import meshmorph

    if not hasattr(bpy.types, "MESHMORPH_OT_bake"):
        meshmorph.register()


def mesh_object_from_file(context, path, up):
    """A new object holding the mesh file, named after it, linked to the scene collection."""
    from . import api, bake_result

    try:
        mesh = api.read_mesh(path)
    except api.Error as error:
        raise BatchError(str(error)) from error
    vertices = mesh.vertices
    if up == "y":
        vertices = vertices[:, [0, 2, 1]] * [1.0, -1.0, 1.0]
    name = pathlib.Path(path).stem
    obj = bpy.data.objects.new(name, bake_result.new_mesh(name, vertices, mesh.faces))
    context.scene.collection.objects.link(obj)
    return obj


def find_input(context, value, role, up):
    """The object for --source/--target: a mesh file read into a new object, or an object by name."""
    path = pathlib.Path(value)
    if path.suffix.lower() in MESH_SUFFIXES:
        if not path.is_file():
            raise BatchError(f"--{role} {value}: no such mesh file")
        return mesh_object_from_file(context, str(path), up)
    obj = bpy.data.objects.get(value)
    opened = bpy.data.filepath or "the opened file"
    if obj is None:
        raise BatchError(f"--{role} {value}: neither a mesh file ({', '.join(sorted(MESH_SUFFIXES))}) "
                         f"nor an object in {opened}")
    if obj.type != "MESH":
        raise BatchError(f"--{role} {value}: the object is a {obj.type.lower()}, not a mesh")
    return obj


def _diagonal(vertices):
    return float(np.linalg.norm(vertices.max(axis=0) - vertices.min(axis=0))) if len(vertices) else 0.0


def normalize_scale(job):
    """Scales the job's target vertices (the bake's own copy) to the source's bounding-box diagonal, about the
    target's bounding-box centre, so that it stays where it stands; returns the sentence for the report."""
    source_size, target_size = _diagonal(job.source_vertices), _diagonal(job.target_vertices)
    for name, size in ((job.source_name, source_size), (job.target_name, target_size)):
        if not size > 0.0:
            raise BatchError(f"--normalize-scale: {name}: the mesh has no extent (bounding-box diagonal {size:g})")
    factor = source_size / target_size
    V = job.target_vertices
    centre = 0.5 * (V.min(axis=0) + V.max(axis=0))
    job.target_vertices = centre + (V - centre) * factor
    return (f"--normalize-scale: {job.target_name} scaled by {factor:.4g} about its bounding-box centre "
            f"(diagonal {target_size:.4g} to {source_size:.4g}, the size of {job.source_name}) in "
            f"{job.space.lower()} space, for the morph only; {job.source_name} as it is")


def run(argv, context=None):
    """The whole job; returns the result object. Raises BatchError with a one-line reason."""
    from . import bake, pairs_json

    args = parse_arguments(argv)
    out = pathlib.Path(args.out).resolve()  # Blender saves to absolute paths only
    try:
        pairs = pairs_json.read_pairs(args.pairs)
    except pairs_json.PairsError as error:
        raise BatchError(str(error)) from error
    if args.blend:
        if not pathlib.Path(args.blend).is_file():
            raise BatchError(f"--blend {args.blend}: no such file")
        bpy.ops.wm.open_mainfile(filepath=str(pathlib.Path(args.blend).resolve()))
    elif not bpy.data.filepath:
        bpy.ops.wm.read_homefile(use_empty=True)
    ensure_registered()
    context = bpy.context

    source = find_input(context, args.source, "source", args.up)
    target = find_input(context, args.target, "target", args.up)
    settings = context.scene.meshmorph
    settings.source = source
    source.meshmorph.target = target
    source.meshmorph.pairs.clear()
    for pair in pairs:
        item = source.meshmorph.pairs.add()
        item.source_vertex, item.target_vertex, item.name = pair["source"], pair["target"], pair.get("name", "")
    if args.frame_start is not None:
        settings.frame_start = args.frame_start
    if args.frame_end is not None:
        settings.frame_end = args.frame_end
    settings.space = args.space.upper()
    settings.interpolation, settings.in_betweens = args.interpolation.upper(), args.in_betweens
    settings.repair = args.repair.upper().replace("-", "_")
    if not bpy.data.filepath:
        context.scene.frame_start, context.scene.frame_end = settings.frame_start, settings.frame_end

    try:
        job = bake.prepare(context)
        if args.normalize_scale:
            print(f"meshmorph: {normalize_scale(job)}", flush=True)
        obj = bake.finish(context, job, bake.run(job, progress=bake._print_progress))
    except bake.BakeError as error:
        raise BatchError(str(error)) from error
    for level, text in job.messages:
        print(f"meshmorph: {level.lower()}: {text}")
    # The saved file renders the morph alone; in the GUI the inputs stay visible for editing.
    for item in (source, target):
        item.hide_render = True
    print(f"meshmorph: {source.name} and {target.name} hidden in renders (hide_render) in the saved file")

    out.parent.mkdir(parents=True, exist_ok=True)
    bpy.ops.wm.save_as_mainfile(filepath=str(out))
    if not out.is_file():
        raise BatchError(f"--out {out}: Blender did not write the file")
    print(f"meshmorph: saved {out} with {obj.name!r} (frames {settings.frame_start}-{settings.frame_end})")
    return obj


def main(argv=None):
    try:
        run(_script_arguments() if argv is None else argv)
    except BatchError as error:
        print(f"meshmorph batch: {error}", file=sys.stderr, flush=True)
        sys.exit(1)
    except Exception as error:  # a bug or a stale compiled module: still one line and status 1
        first = str(error).splitlines()[0] if str(error) else ""
        print(f"meshmorph batch: failed ({type(error).__name__}: {first})", file=sys.stderr, flush=True)
        sys.exit(1)


if __name__ == "__main__":
    # Run as a script from the source tree: the package's parent folder on sys.path, then the package's
    # own copy of this module, so that its relative imports work.
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))
    from meshmorph import batch

    batch.main()
