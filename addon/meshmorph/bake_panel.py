"""The Bake panel of the Morph tab: the bake's settings, its buttons and the result's morph slider."""

import bpy

from . import bake_operators, bake_result, worker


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
        layout.prop(settings, "repair")
        layout.prop(settings, "method")
        if settings.method == "COMMON":  # the tolerance is the common method's
            layout.prop(settings, "tolerance")
        layout.prop(settings, "interpolation")
        layout.prop(settings, "in_betweens")
        row = layout.row(align=True)
        row.scale_y = 1.4
        busy = worker.is_running()  # a bake or stage previews on the worker
        row.enabled = not busy
        row.operator(bake_operators.MESHMORPH_OT_bake.bl_idname, icon="SHAPEKEY_DATA",
                     text="Baking..." if busy else None)
        row = layout.row()
        row.enabled = not busy
        row.operator(bake_operators.MESHMORPH_OT_stage_previews.bl_idname, icon="SPHERE")
        layout.operator("meshmorph.make_morphable", icon="MODIFIER")
        obj = context.active_object
        if obj is not None and obj.meshmorph.role == "RESULT" and bake_result.CONTROL in obj:
            layout.prop(obj, bake_result.CONTROL_PATH, text="Morph", slider=True)
            layout.operator(bake_operators.MESHMORPH_OT_update_export_keys.bl_idname, icon="KEY_HLT")


def register():
    # The sub-panel needs its parent, the Morph tab's main panel (panel.py); without it (an older
    # checkout, a partial install) the operators still work from scripts and F3.
    if hasattr(bpy.types, "MESHMORPH_PT_main"):
        bpy.utils.register_class(MESHMORPH_PT_bake)


def unregister():
    if MESHMORPH_PT_bake.is_registered:
        bpy.utils.unregister_class(MESHMORPH_PT_bake)
