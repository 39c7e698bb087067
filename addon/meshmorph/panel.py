"""The Morph tab of the 3D viewport's sidebar: source and target, the list of feature pairs and the tools that
edit it. MESHMORPH_PT_main is the tab's parent panel; other parts of the add-on (the bake) add their own panels
under it with bl_parent_id = "MESHMORPH_PT_main"."""

import bpy

# Sidebar width (pixels at UI scale 1) from which each list row also shows its vertices.
WIDE_SIDEBAR = 320


class MESHMORPH_UL_pairs(bpy.types.UIList):
    """One row per pair: number, editable name, source vertex -> target vertex."""

    bl_idname = "MESHMORPH_UL_pairs"

    def draw_item(self, context, layout, data, item, icon, active_data, active_property, index=0, flt_flag=0):
        if self.layout_type == "GRID":
            layout.label(text=str(index + 1))
            return
        # The number is the one the viewport markers show. In the default, narrow sidebar the row is for the
        # name, the active pair's vertices are shown under the list; a wider sidebar shows them on every row.
        wide = context.region is not None and context.region.width >= WIDE_SIDEBAR * context.preferences.system.ui_scale
        row = layout.split(factor=0.6, align=True) if wide else layout.row(align=True)
        name = row.row(align=True)
        number = name.row()
        number.ui_units_x = 1.0
        number.label(text=str(index + 1))
        name.prop(item, "name", text="", emboss=False)
        if wide:
            row.label(text=f"{item.source_vertex} \u2192 {item.target_vertex}")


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
        if data.pairs:
            MESHMORPH_PT_main.draw_active_pair(layout.box().column(align=True), source)

        tools = layout.column(align=True)
        tools.enabled = data.target is not None
        tools.operator("meshmorph.pick_pairs", icon="RESTRICT_SELECT_OFF")
        tools.operator("meshmorph.pair_add_selected", text="Add from Selection", icon="VERTEXSEL")
        mirror = tools.row(align=True)
        mirror.operator("meshmorph.pairs_mirror", text="Mirror", icon="MOD_MIRROR").axis = "AUTO"
        for axis in "XYZ":
            mirror.operator("meshmorph.pairs_mirror", text=axis).axis = axis
        files = layout.row(align=True)
        files.operator("meshmorph.pairs_import", text="Import", icon="IMPORT")
        files.operator("meshmorph.pairs_export", text="Export", icon="EXPORT")
        layout.prop(props, "show_markers")

    @staticmethod
    def draw_active_pair(layout, source):
        data = source.meshmorph
        pair = data.pairs[min(data.active_pair, len(data.pairs) - 1)]
        layout.prop(pair, "name", text="")
        target_name = data.target.name if data.target else "the target"
        layout.label(text=f"Source: vertex {pair.source_vertex} of {source.name}")
        layout.label(text=f"Target: vertex {pair.target_vertex} of {target_name}")


CLASSES = (MESHMORPH_UL_pairs, MESHMORPH_PT_main)


register, unregister = bpy.utils.register_classes_factory(CLASSES)
