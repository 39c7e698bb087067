"""The Morph tab of the 3D viewport's sidebar: source and target, the list of feature pairs and the tools that
edit it. MESHMORPH_PT_main is the tab's parent panel; other parts of the add-on (the bake) add their own panels
under it with bl_parent_id = "MESHMORPH_PT_main"."""

import bpy


class MESHMORPH_UL_pairs(bpy.types.UIList):
    """One row per pair: number, editable name, source vertex -> target vertex."""

    bl_idname = "MESHMORPH_UL_pairs"

    def draw_item(self, context, layout, data, item, icon, active_data, active_property, index=0, flt_flag=0):
        if self.layout_type == "GRID":
            layout.label(text=str(index + 1))
            return
        row = layout.row(align=True)
        number = row.row()
        number.ui_units_x = 1.2
        number.label(text=str(index + 1))
        row.prop(item, "name", text="", emboss=False)
        vertices = row.row()
        vertices.alignment = "RIGHT"
        vertices.label(text=f"{item.source_vertex} \u2192 {item.target_vertex}")


class MESHMORPH_PT_main(bpy.types.Panel):
    bl_idname = "MESHMORPH_PT_main"
    bl_label = "Morph"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Morph"

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        props = context.scene.meshmorph
        layout.prop(props, "source")
        source = props.source
        if source is None:
            layout.label(text="Choose the mesh to morph from", icon="INFO")
            return
        layout.prop(source.meshmorph, "target")
        self.draw_pairs(layout.column(), props, source)

    @staticmethod
    def draw_pairs(layout, props, source):
        layout.use_property_split = False
        data = source.meshmorph
        layout.label(text=f"Feature Pairs ({len(data.pairs)})")
        row = layout.row()
        row.template_list("MESHMORPH_UL_pairs", "", data, "pairs", data, "active_pair", rows=5)
        side = row.column(align=True)
        side.operator("meshmorph.pair_add_selected", text="", icon="ADD")
        side.operator("meshmorph.pair_remove", text="", icon="REMOVE")
        side.separator()
        side.operator("meshmorph.pair_move", text="", icon="TRIA_UP").direction = "UP"
        side.operator("meshmorph.pair_move", text="", icon="TRIA_DOWN").direction = "DOWN"
        side.separator()
        side.operator("meshmorph.pairs_clear", text="", icon="X")

        tools = layout.column(align=True)
        tools.enabled = data.target is not None
        tools.operator("meshmorph.pick_pairs", icon="RESTRICT_SELECT_OFF")
        tools.operator("meshmorph.pair_add_selected", text="Add from Selection", icon="VERTEXSEL")
        tools.operator("meshmorph.pairs_mirror", text="Mirror across X", icon="MOD_MIRROR")
        files = layout.row(align=True)
        files.operator("meshmorph.pairs_import", text="Import", icon="IMPORT")
        files.operator("meshmorph.pairs_export", text="Export", icon="EXPORT")
        layout.prop(props, "show_markers")


CLASSES = (MESHMORPH_UL_pairs, MESHMORPH_PT_main)


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)


def unregister():
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
