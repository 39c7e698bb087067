"""What a mesh carries besides its shape, per triangle corner: UV maps, colour attributes, material
indices and flat or smooth shading; read from an input's Blender mesh and written onto the result.

Corners are in the order of mesh_data.mesh_arrays' triangles (mesh_data.loop_triangles): row 3 f + j
is corner j of triangle f, so the library can carry them onto the metamesh (api.transfer_corners).
"""

from dataclasses import dataclass, field

import numpy as np

from .mesh_data import loop_triangles

MAX_UV_MAPS = 8  # Blender's limit per mesh


@dataclass
class Layer:
    name: str
    values: np.ndarray  # (3 F, k) float64 per triangle corner
    data_type: str = ""  # colours: 'FLOAT_COLOR' or 'BYTE_COLOR'


@dataclass
class Surface:
    uv_maps: list = field(default_factory=list)  # Layers (k = 2)
    uv_active_render: str = ""  # the UV map image textures use when no UV Map node says otherwise
    colours: list = field(default_factory=list)  # Layers (k = 4, linear RGBA)
    colour_active_render: str = ""
    materials: list = field(default_factory=list)  # the object's slots (None for an empty slot)
    material_index: np.ndarray = None  # (F,) per triangle
    smooth: np.ndarray = None  # (F,) bool per triangle


def read_surface(obj, mesh):
    """The Surface of mesh (obj's own data, or its evaluated mesh with the same triangles)."""
    _, loops, polygon = loop_triangles(mesh)
    loops = loops.ravel()
    surface = Surface()
    for layer in mesh.uv_layers:
        uv = np.empty(len(mesh.loops) * 2, dtype=np.float64)
        layer.data.foreach_get("uv", uv)
        surface.uv_maps.append(Layer(layer.name, uv.reshape(-1, 2)[loops]))
        if layer.active_render:
            surface.uv_active_render = layer.name
    colours = getattr(mesh, "color_attributes", None)  # Blender 3.2+
    if colours is not None:
        loop_vertex = np.empty(len(mesh.loops), dtype=np.int32)
        mesh.loops.foreach_get("vertex_index", loop_vertex)
        for attribute in colours:
            if attribute.domain not in {"POINT", "CORNER"}:
                continue
            rgba = np.empty(len(attribute.data) * 4, dtype=np.float64)
            attribute.data.foreach_get("color", rgba)
            rgba = rgba.reshape(-1, 4)
            per_corner = rgba[loop_vertex[loops]] if attribute.domain == "POINT" else rgba[loops]
            surface.colours.append(Layer(attribute.name, per_corner, attribute.data_type))
        render = colours.render_color_index if hasattr(colours, "render_color_index") else -1
        if 0 <= render < len(colours):
            surface.colour_active_render = colours[render].name
    surface.materials = [slot.material for slot in obj.material_slots]
    material_index = np.empty(len(mesh.polygons), dtype=np.int32)
    mesh.polygons.foreach_get("material_index", material_index)
    smooth = np.empty(len(mesh.polygons), dtype=bool)
    mesh.polygons.foreach_get("use_smooth", smooth)
    surface.material_index, surface.smooth = material_index[polygon], smooth[polygon]
    return surface


def add_uv_map(mesh, name, values):
    """A UV map on mesh from (3 M, 2) corner values; None when the mesh has Blender's most already."""
    if len(mesh.uv_layers) >= MAX_UV_MAPS:
        return None
    layer = mesh.uv_layers.new(name=name, do_init=False)
    layer.data.foreach_set("uv", np.ascontiguousarray(values, dtype=np.float32).ravel())
    return layer


def add_colour(mesh, name, values, data_type):
    """A corner colour attribute on mesh from (3 M, 4) linear RGBA values."""
    attribute = mesh.color_attributes.new(name=name, type=data_type or "FLOAT_COLOR", domain="CORNER")
    attribute.data.foreach_set("color", np.ascontiguousarray(np.clip(values, 0.0, None), dtype=np.float32).ravel())
    return attribute


def set_faces(mesh, material_index, smooth):
    mesh.polygons.foreach_set("material_index", np.ascontiguousarray(material_index, dtype=np.int32))
    mesh.polygons.foreach_set("use_smooth", np.ascontiguousarray(smooth, dtype=bool))


def apply_to_result(obj, surfaces, carried, names):
    """Writes carry.Carried onto the result object obj: UV maps, colours, materials, shading.
    names: {'source': object name, 'target': ...}. Returns (what was carried as a dict, a summary for the
    bake's report line, warnings as (level, text))."""
    from . import materials

    mesh = obj.data
    uv_made, uv_dropped = [], []
    for name, values, _side, _input in carried.uv_maps:
        (uv_made if add_uv_map(mesh, name, values) is not None else uv_dropped).append(name)
    # Image textures without a UV Map node, Workbench and exporters use the render-active map: the source's.
    source = surfaces.get("source")
    for layer in mesh.uv_layers:
        if source is not None and layer.name == f"Source UV {source.uv_active_render}":
            layer.active_render = True
            mesh.uv_layers.active = layer
    colours_made = [add_colour(mesh, name, values, data_type).name
                    for name, values, data_type, _side, _input in carried.colours]
    if carried.smooth is not None:
        set_faces(mesh, np.zeros(len(mesh.polygons), dtype=np.int32), carried.smooth)
    made = materials.assign(obj, surfaces, carried)
    flat = int(np.count_nonzero(~carried.smooth)) if carried.smooth is not None else 0
    what = {"uv_maps": uv_made, "uv_maps_dropped": uv_dropped, "colours": colours_made, "materials": made,
            "flat_faces": flat, "straddling_faces": dict(carried.straddling)}
    empty = [names[side] for side in ("source", "target")
             if surfaces.get(side) is not None and not surfaces[side].uv_maps and not surfaces[side].colours
             and not any(surfaces[side].materials)]
    parts = [f"UV maps {', '.join(uv_made)}" if uv_made else "",
             f"colours {', '.join(colours_made)}" if colours_made else "",
             f"materials {', '.join(made)} (cross-fading by morph)" if made else "",
             f"{flat} flat-shaded faces" if flat else ""]
    summary = "carried " + "; ".join(part for part in parts if part) if any(parts) else "carried nothing"
    if empty:
        summary += f" ({' and '.join(empty)}: no UV maps, colours or materials)"
    warnings = []
    if uv_dropped:
        warnings.append(("WARNING", f"{obj.name}: Blender allows {MAX_UV_MAPS} UV maps; not carried: "
                                    f"{', '.join(uv_dropped)}"))
    return what, summary, warnings
