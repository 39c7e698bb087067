"""Operators of the Morph tab. Thin: they gather Blender data, call meshmorph.api, report."""

import bpy

from .bake import BakeError, _load_api


class MESHMORPH_OT_check_mesh(bpy.types.Operator):
    """Check whether the active mesh can be morphed (closed genus 0 or disk-like, manifold)"""

    bl_idname = "meshmorph.check_mesh"
    bl_label = "Check Mesh for Morphing"
    bl_options = {"REGISTER"}

    @classmethod
    def poll(cls, context):
        obj = context.active_object
        return obj is not None and obj.type == "MESH"

    def execute(self, context):
        from .mesh_data import mesh_arrays

        obj = context.active_object
        try:
            api = _load_api()
            vertices, faces, notes = mesh_arrays(obj)
            report = api.info(vertices, faces)
        except (BakeError, RuntimeError, ValueError) as error:  # api.Error derives from RuntimeError
            self.report({"ERROR"}, f"{obj.name}: {error}")
            return {"CANCELLED"}
        if report["topology"] == "unsupported":
            self.report({"ERROR"}, f"{obj.name}: unsupported mesh: " + "; ".join(report["reasons"]))
            return {"CANCELLED"}
        kind = {"sphere": "closed, sphere-like", "disk": "disk-like"}[report["topology"]]
        self.report({"INFO"}, f"{obj.name}: {kind} ({report['vertices']} vertices, {report['faces']} triangles)")
        for line in notes + report["warnings"]:
            self.report({"WARNING"}, f"{obj.name}: {line}")
        return {"FINISHED"}


CLASSES = (MESHMORPH_OT_check_mesh,)


register, unregister = bpy.utils.register_classes_factory(CLASSES)
