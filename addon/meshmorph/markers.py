"""Pair markers in the 3D viewport: a numbered point at each paired vertex on the source and on the target, a line
between the two, the active pair highlighted, and the half-picked source of the pick tool.

Drawn with the gpu module from two draw handlers (points and lines in the view, labels in pixels). Nothing is drawn
and no handler is added in background mode, where there is no viewport and no GPU context.
"""

import bpy
from mathutils import Vector

# Colours (RGBA, linear): warm for the source, cool for the target, the active pair and a pending pick stand out.
SOURCE_COLOR = (1.0, 0.45, 0.05, 1.0)
TARGET_COLOR = (0.05, 0.75, 1.0, 1.0)
LINK_COLOR = (0.95, 0.95, 0.95, 0.6)
ACTIVE_COLOR = (1.0, 0.95, 0.1, 1.0)
PENDING_COLOR = (1.0, 0.1, 0.9, 1.0)
# Markers behind a surface are drawn again faintly, so that pairs on the far side are not lost.
HIDDEN_ALPHA = 0.3
POINT_SIZE = 9.0
ACTIVE_POINT_SIZE = 13.0
LINE_WIDTH = 1.5
LABEL_SIZE = 13

_handles = []


def handler_count():
    """How many draw handlers this module has added (0 in background mode); for tests."""
    return len(_handles)


# --- Shaders that exist on Blender 3.4 and 4.x ---------------------------------------------------------------------

_shaders = {}


def _builtin_shader(*names):
    """The first built-in shader of names that this Blender knows: 3.4 has both "UNIFORM_COLOR" and the older
    "3D_UNIFORM_COLOR", 4.0 removed the "3D_" names, and "POINT_UNIFORM_COLOR" (round points) arrived in 4.0."""
    import gpu

    key = names[0]
    if key not in _shaders:
        for name in names:
            try:
                _shaders[key] = gpu.shader.from_builtin(name)
                break
            except ValueError:  # an unknown name
                continue
        else:
            raise RuntimeError(f"none of the built-in shaders {names} exists in Blender {bpy.app.version_string}")
    return _shaders[key]


def point_shader():
    return _builtin_shader("POINT_UNIFORM_COLOR", "UNIFORM_COLOR", "3D_UNIFORM_COLOR")


def line_shader():
    return _builtin_shader("POLYLINE_UNIFORM_COLOR", "3D_POLYLINE_UNIFORM_COLOR")


# --- What to draw --------------------------------------------------------------------------------------------------

def _vertex_source(obj, depsgraph):
    """The mesh whose vertex positions are shown: the evaluated one when it keeps the base mesh's vertex order
    (deforming modifiers, shape keys), so markers sit on the surface as seen; the base mesh otherwise."""
    if obj.mode == "EDIT":
        import bmesh

        bm = bmesh.from_edit_mesh(obj.data)
        bm.verts.ensure_lookup_table()
        return bm.verts
    mesh_eval = obj.evaluated_get(depsgraph).data
    return mesh_eval.vertices if len(mesh_eval.vertices) == len(obj.data.vertices) else obj.data.vertices


def world_positions(obj, vertices, indices):
    """World positions of obj's vertices at indices; None for an index past the end (the mesh was edited)."""
    matrix = obj.matrix_world
    count = len(vertices)
    return [matrix @ vertices[i].co if 0 <= i < count else None for i in indices]


def marker_layout(context):
    """Per pair: (number, source point or None, target point or None, is active); plus the pending pick point.
    Empty when markers are off or no source and target are chosen."""
    from . import pick

    props = context.scene.meshmorph
    source = props.source
    if not props.show_markers or source is None:
        return [], None
    depsgraph = context.evaluated_depsgraph_get()
    pairs = source.meshmorph.pairs
    source_vertices = _vertex_source(source, depsgraph)
    pending = None
    if pick.PENDING.get("object") == source.name:
        pending = world_positions(source, source_vertices, [pick.PENDING["vertex"]])[0]
    if not source.visible_get():
        return [], pending
    target = source.meshmorph.target
    source_points = world_positions(source, source_vertices, [p.source_vertex for p in pairs])
    if target is not None and target.visible_get():
        target_points = world_positions(target, _vertex_source(target, depsgraph), [p.target_vertex for p in pairs])
    else:
        target_points = [None] * len(pairs)
    active = source.meshmorph.active_pair
    markers = [(k + 1, s, t, k == active) for k, (s, t) in enumerate(zip(source_points, target_points))]
    return markers, pending


# --- Drawing -------------------------------------------------------------------------------------------------------

def _draw_batch(shader, kind, points, color, uniforms=()):
    from gpu_extras.batch import batch_for_shader

    if not points:
        return
    batch = batch_for_shader(shader, kind, {"pos": [tuple(p) for p in points]})
    shader.bind()
    shader.uniform_float("color", color)
    for name, value in uniforms:
        shader.uniform_float(name, value)
    batch.draw(shader)


def _with_alpha(color, alpha):
    return color[:3] + (color[3] * alpha,)


def toward_viewer(point, rv3d, fraction=0.01):
    """point moved a little toward the eye: a marker exactly on the surface would fight with it in the depth test
    and show half hidden."""
    if point is None:
        return None
    if rv3d.is_perspective:
        eye = rv3d.view_matrix.inverted().translation
        return point + (eye - point) * fraction
    return point + (rv3d.view_rotation @ Vector((0.0, 0.0, 1.0))) * (fraction * rv3d.view_distance)


def lifted(markers, pending, rv3d):
    markers = [(n, toward_viewer(s, rv3d), toward_viewer(t, rv3d), a) for n, s, t, a in markers]
    return markers, toward_viewer(pending, rv3d)


def _draw_pass(markers, pending, region, alpha):
    import gpu

    links = [point for _n, s, t, _a in markers if s is not None and t is not None for point in (s, t)]
    line_uniforms = (("viewportSize", (region.width, region.height)), ("lineWidth", LINE_WIDTH))
    _draw_batch(line_shader(), "LINES", links, _with_alpha(LINK_COLOR, alpha), line_uniforms)
    for size, active in ((POINT_SIZE, False), (ACTIVE_POINT_SIZE, True)):
        gpu.state.point_size_set(size)
        sources = [s for _n, s, _t, a in markers if s is not None and a == active]
        targets = [t for _n, _s, t, a in markers if t is not None and a == active]
        if active:
            _draw_batch(point_shader(), "POINTS", sources + targets, _with_alpha(ACTIVE_COLOR, alpha))
        else:
            _draw_batch(point_shader(), "POINTS", sources, _with_alpha(SOURCE_COLOR, alpha))
            _draw_batch(point_shader(), "POINTS", targets, _with_alpha(TARGET_COLOR, alpha))
    if pending is not None:
        gpu.state.point_size_set(ACTIVE_POINT_SIZE)
        _draw_batch(point_shader(), "POINTS", [pending], _with_alpha(PENDING_COLOR, alpha))


def draw_points_and_links():
    """POST_VIEW handler: hidden markers faintly through the surfaces, then visible ones on top."""
    import gpu

    context = bpy.context
    markers, pending = marker_layout(context)
    if not markers and pending is None:
        return
    markers, pending = lifted(markers, pending, context.region_data)
    gpu.state.blend_set("ALPHA")
    gpu.state.depth_mask_set(False)
    try:
        gpu.state.depth_test_set("NONE")
        _draw_pass(markers, pending, context.region, HIDDEN_ALPHA)
        gpu.state.depth_test_set("LESS_EQUAL")
        _draw_pass(markers, pending, context.region, 1.0)
    finally:
        gpu.state.depth_test_set("NONE")
        gpu.state.point_size_set(1.0)
        gpu.state.blend_set("NONE")


def _label(font, x, y, text, color):
    import blf

    blf.position(font, x, y, 0)
    blf.color(font, *color)
    blf.draw(font, text)


def draw_labels():
    """POST_PIXEL handler: the pair number beside each point, and the active pair's name."""
    import blf
    from bpy_extras.view3d_utils import location_3d_to_region_2d

    context = bpy.context
    markers, _pending = marker_layout(context)
    if not markers:
        return
    region, rv3d = context.region, context.region_data
    scale = context.preferences.system.ui_scale
    font = 0
    blf.size(font, round(LABEL_SIZE * scale))
    blf.enable(font, blf.SHADOW)
    blf.shadow(font, 3, 0.0, 0.0, 0.0, 0.9)
    blf.shadow_offset(font, 1, -1)
    offset = 7 * scale
    try:
        for number, s, t, active in markers:
            for point, color in ((s, SOURCE_COLOR), (t, TARGET_COLOR)):
                spot = location_3d_to_region_2d(region, rv3d, point) if point is not None else None
                if spot is None:
                    continue
                text = str(number)
                if active:
                    pair = context.scene.meshmorph.source.meshmorph.pairs[number - 1]
                    text = f"{number} {pair.name}" if pair.name else text
                _label(font, spot.x + offset, spot.y + offset, text, ACTIVE_COLOR if active else color)
    finally:
        blf.disable(font, blf.SHADOW)


def _guarded(draw):
    """A draw handler that fails must not print a traceback on every redraw: it reports once and goes quiet."""
    failed = []

    def handler():
        if failed:
            return
        try:
            draw()
        except Exception:  # noqa: BLE001 (see the docstring)
            failed.append(True)
            import traceback

            traceback.print_exc()
            print("meshmorph: pair markers disabled until the add-on is enabled again")

    return handler


def register():
    if bpy.app.background:
        return
    space = bpy.types.SpaceView3D
    _handles.append(space.draw_handler_add(_guarded(draw_points_and_links), (), "WINDOW", "POST_VIEW"))
    _handles.append(space.draw_handler_add(_guarded(draw_labels), (), "WINDOW", "POST_PIXEL"))


def unregister():
    while _handles:
        bpy.types.SpaceView3D.draw_handler_remove(_handles.pop(), "WINDOW")
    _shaders.clear()
