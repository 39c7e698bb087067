"""The inputs' UV maps, colours, materials and shading carried onto the morph's metamesh: numpy only
(no bpy), so it runs with the library call on the bake's worker thread.

Each input's per-corner layers go through api.transfer_corners with the metamesh's location on that
input ('on_source' at t = 0, 'on_target' at t = 1); a metamesh face takes its material and its flat
or smooth shading from the input face under it (the transfer's reference face).
"""

from dataclasses import dataclass, field

import numpy as np

SIDES = (("source", "Source"), ("target", "Target"))


@dataclass
class Carried:
    uv_maps: list = field(default_factory=list)  # (name, (3 M, 2), side, input name)
    colours: list = field(default_factory=list)  # (name, (3 M, 4), data_type, side, input name)
    material_index: dict = field(default_factory=dict)  # side -> (M,) index into that input's slots
    smooth: np.ndarray = None  # (M,) from the source
    straddling: dict = field(default_factory=dict)  # layer name -> metamesh faces over a seam of it


def _transfer(api, vertices, faces, values, result, side):
    return api.transfer_corners(vertices, faces, values, result["faces"], result[f"on_{side}"])


def carry(api, inputs, surfaces, result):
    """inputs: {'source': (vertices, faces), 'target': ...} as given to api.morph; surfaces: the same
    keys to surface_data.Surface (or None). Returns Carried."""
    out = Carried()
    for side, label in SIDES:
        surface = surfaces.get(side)
        if surface is None:
            continue
        vertices, faces = inputs[side]
        reference = None
        for layer in surface.uv_maps:
            moved = _transfer(api, vertices, faces, layer.values, result, side)
            name = f"{label} UV {layer.name}"
            out.uv_maps.append((name, moved["values"], side, layer.name))
            out.straddling[name] = int(moved["straddling_faces"])
            # The UV charts decide the reference face: the active render map's if it is one.
            if reference is None or layer.name == surface.uv_active_render:
                reference = moved["reference_face"]
        for layer in surface.colours:
            moved = _transfer(api, vertices, faces, layer.values, result, side)
            out.colours.append((f"{label} {layer.name}", moved["values"], layer.data_type, side, layer.name))
            if reference is None:
                reference = moved["reference_face"]
        if reference is None:  # no layers: one value everywhere, for the face under each metamesh face
            reference = _transfer(api, vertices, faces, np.zeros((3 * len(faces), 1)), result, side)["reference_face"]
        out.material_index[side] = surface.material_index[reference]
        if side == "source":
            out.smooth = surface.smooth[reference]
    return out
