"""The add-on's data on Blender objects and the scene: what lives in the .blend.

- Scene.meshmorph (MESHMORPH_PG_scene): the chosen source object and the bake settings.
- Object.meshmorph (MESHMORPH_PG_object): on a source object, its target and the feature pairs
  (mesh vertex indices on both); on a baked result or a stage preview, what it was made from.

Pairs live on the source object, so they travel with it through save, reload, append and link.
"""

import bpy
from bpy.props import (BoolProperty, CollectionProperty, EnumProperty, FloatProperty, IntProperty, PointerProperty,
                       StringProperty)


def _is_mesh(_self, obj):
    return obj.type == "MESH"


class MESHMORPH_PG_pair(bpy.types.PropertyGroup):
    """One feature pair: a vertex of the source mesh and the vertex of the target it becomes."""

    name: StringProperty(name="Name", description="What the pair marks (snout, left hoof, ...)")
    source_vertex: IntProperty(name="Source Vertex", min=0, description="Vertex index on the source mesh")
    target_vertex: IntProperty(name="Target Vertex", min=0, description="Vertex index on the target mesh")


class MESHMORPH_PG_object(bpy.types.PropertyGroup):
    # On a source object.
    target: PointerProperty(name="Target", type=bpy.types.Object, poll=_is_mesh,
                            description="The mesh object this one morphs into")
    pairs: CollectionProperty(type=MESHMORPH_PG_pair)
    active_pair: IntProperty(name="Active Pair", default=0, min=0)
    # On objects the add-on made: "" for the user's own objects, "RESULT" for a baked morph,
    # "PREVIEW" for a stage preview. source/target say what it was made from.
    role: StringProperty(name="Role", default="")
    made_from_source: PointerProperty(type=bpy.types.Object)
    made_from_target: PointerProperty(type=bpy.types.Object)


class MESHMORPH_PG_scene(bpy.types.PropertyGroup):
    source: PointerProperty(name="Source", type=bpy.types.Object, poll=_is_mesh,
                            description="The mesh object to morph from; its pairs and target are stored on it")
    frame_start: IntProperty(name="Start", default=1, min=0, description="Frame where the morph starts (Target = 0)")
    frame_end: IntProperty(name="End", default=60, min=0, description="Frame where the morph ends (Target = 1)")
    space: EnumProperty(
        name="Space",
        items=(("WORLD", "World", "Morph the shapes as they appear in the scene (object transforms applied)"),
               ("OBJECT", "Object", "Morph the meshes in their own object coordinates, ignoring transforms")),
        default="WORLD")
    use_modifiers: BoolProperty(
        name="Apply Modifiers", default=True,
        description="Morph the evaluated meshes when their modifiers keep the vertex indices the pairs refer to")
    method: EnumProperty(
        name="Method",
        items=(("COMMON", "Common Triangulation", "One triangulation fold-free on both maps and within the "
                                                  "tolerance of both shapes at both ends"),
               ("THESIS", "Thesis", "The thesis's RBF warp and pseudo-metamesh: fast, but it refuses some pair sets "
                                    "and its first frame is not exactly the source")),
        default="COMMON")
    tolerance: FloatProperty(
        name="Tolerance", default=0.25, min=0.01, max=5.0, precision=2, subtype="PERCENTAGE",
        description="Common Triangulation: the largest distance of the result from each input, in % of its size")
    interpolation: EnumProperty(
        name="Interpolation",
        items=(("ARAP", "As Rigid As Possible", "In-betweens that turn and stretch each face rather than slide its "
                                                "vertices: parts that rotate keep their volume"),
               ("LINEAR", "Linear", "Straight lines from the source's vertices to the target's; turning parts "
                                    "shrink on the way")),
        default="ARAP")
    in_betweens: IntProperty(
        name="In-betweens", default=8, min=0, max=64,
        description="Shape keys between Basis and Target, chained so the morph control plays the chosen "
                    "interpolation's path; 0 gives Target alone, a linear morph")
    repair: EnumProperty(
        name="Repair",
        items=(("SAFE", "Safe", "Repair what is lossless before morphing: weld seam duplicates, remove zero-area "
                                "faces, split non-manifold vertices, morph the largest piece, turn inside-out "
                                "meshes outward"),
               ("FILL_HOLES", "Fill Holes", "The safe repairs, and fill holes so that both meshes become closed "
                                            "(or disk-like); faces filled at both ends are left out of the result"),
               ("NONE", "None", "Morph the meshes as they are; anything unsupported is refused")),
        default="SAFE")
    show_markers: BoolProperty(name="Show Markers", default=True,
                               description="Draw numbered pair markers and their links in the viewport")


CLASSES = (MESHMORPH_PG_pair, MESHMORPH_PG_object, MESHMORPH_PG_scene)


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Object.meshmorph = PointerProperty(type=MESHMORPH_PG_object)
    bpy.types.Scene.meshmorph = PointerProperty(type=MESHMORPH_PG_scene)


def unregister():
    del bpy.types.Scene.meshmorph
    del bpy.types.Object.meshmorph
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
