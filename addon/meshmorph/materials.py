"""The result's materials: one per pair of (source material, target material) its faces use, holding
a copy of both node trees, the source's reading the "Source UV ..." maps and colours and the target's
the "Target UV ..." ones, their surface shaders mixed by the result's "morph" property (an Object
attribute node, which EEVEE and Cycles evaluate per frame without Python, so textures cross-fade on
a farm too). The inputs' own materials are never changed.
"""

import bpy

MORPH_ATTRIBUTE = '["morph"]'  # the result object's custom property, as bake_result.CONTROL_PATH

# Node properties that are the node's place in the tree, not its settings.
_SKIPPED = {"rna_type", "name", "label", "location", "width", "width_hidden", "height", "dimensions",
            "parent", "select", "hide", "mute", "show_options", "show_preview", "show_texture", "type",
            "inputs", "outputs", "internal_links", "bl_idname", "bl_label", "bl_description", "bl_icon",
            "bl_static_type", "bl_width_default", "bl_width_min", "bl_width_max", "bl_height_default",
            "bl_height_min", "bl_height_max", "is_active_output", "color", "use_custom_color"}


def _copy_settings(old, new):
    for prop in old.bl_rna.properties:
        if prop.identifier in _SKIPPED or prop.is_readonly:
            continue
        try:
            setattr(new, prop.identifier, getattr(old, prop.identifier))
        except (AttributeError, TypeError, ValueError):
            pass  # a property this node type does not let be set
    ramp = getattr(old, "color_ramp", None)
    if ramp is not None:
        new.color_ramp.interpolation = ramp.interpolation
        while len(new.color_ramp.elements) < len(ramp.elements):
            new.color_ramp.elements.new(0.5)
        for a, b in zip(ramp.elements, new.color_ramp.elements):
            b.position, b.color = a.position, a.color
    for sockets, new_sockets in ((old.inputs, new.inputs), (old.outputs, new.outputs)):
        for a, b in zip(sockets, new_sockets):
            if hasattr(a, "default_value") and hasattr(b, "default_value"):
                try:
                    b.default_value = a.default_value
                except (AttributeError, TypeError, ValueError):
                    pass


def _copy_tree(source_tree, tree, offset):
    """Copies every node and link of source_tree into tree; {old node name: new node}."""
    made = {}
    for node in source_tree.nodes:
        new = tree.nodes.new(node.bl_idname)
        _copy_settings(node, new)
        new.label = node.label
        new.location = (node.location[0] + offset[0], node.location[1] + offset[1])
        made[node.name] = new
    for node in source_tree.nodes:
        if node.parent is not None and node.parent.name in made:
            made[node.name].parent = made[node.parent.name]
    for link in source_tree.links:
        a, b = made[link.from_node.name], made[link.to_node.name]
        out = a.outputs[list(link.from_node.outputs).index(link.from_socket)]
        into = b.inputs[list(link.to_node.inputs).index(link.to_socket)]
        tree.links.new(out, into)
    return made


def _default_tree(tree, offset):
    """Blender's look of a mesh without a material: a grey Principled BSDF."""
    bsdf = tree.nodes.new("ShaderNodeBsdfPrincipled")
    bsdf.location = offset
    output = tree.nodes.new("ShaderNodeOutputMaterial")
    output.location = (offset[0] + 300, offset[1])
    tree.links.new(bsdf.outputs[0], output.inputs["Surface"])
    return {bsdf.name: bsdf, output.name: output}


def _uv_node(tree, node, name):
    uv = tree.nodes.new("ShaderNodeUVMap")
    uv.uv_map = name
    uv.location = (node.location[0] - 200, node.location[1])
    return uv


def _rename_layers(tree, nodes, label, surface):
    """Points the side's nodes at the result's "<label> UV <name>" maps and "<label> <name>" colours."""
    uv_names = {layer.name for layer in surface.uv_maps} if surface else set()
    colour_names = {layer.name for layer in surface.colours} if surface else set()
    render_uv = surface.uv_active_render if surface else ""
    render_colour = surface.colour_active_render if surface else ""

    def uv(name):
        name = name or render_uv
        return f"{label} UV {name}" if name in uv_names else name

    for node in list(nodes):
        kind = node.bl_idname
        if kind in {"ShaderNodeUVMap", "ShaderNodeNormalMap", "ShaderNodeTangent"} and hasattr(node, "uv_map"):
            node.uv_map = uv(node.uv_map)
        elif kind == "ShaderNodeVertexColor":
            name = node.layer_name or render_colour
            node.layer_name = f"{label} {name}" if name in colour_names else name
        elif kind == "ShaderNodeAttribute" and node.attribute_type == "GEOMETRY":
            if node.attribute_name in uv_names:
                node.attribute_name = f"{label} UV {node.attribute_name}"
            elif node.attribute_name in colour_names:
                node.attribute_name = f"{label} {node.attribute_name}"
        elif kind == "ShaderNodeTexCoord":
            for link in list(node.outputs["UV"].links):  # "UV" is the render-active map: name it
                tree.links.new(_uv_node(tree, node, uv("")).outputs["UV"], link.to_socket)
        elif kind == "ShaderNodeTexImage" and not node.inputs["Vector"].is_linked and render_uv in uv_names:
            tree.links.new(_uv_node(tree, node, uv("")).outputs["UV"], node.inputs["Vector"])


def _surface_output(nodes):
    outputs = [n for n in nodes if n.bl_idname == "ShaderNodeOutputMaterial"]
    active = [n for n in outputs if n.is_active_output] or outputs
    return active[0] if active else None


def mixed_material(name, source_material, target_material, surfaces):
    """A new material: source_material's shading (Source UVs) mixed into target_material's (Target
    UVs) by the object's morph property. Either material may be None (Blender's default grey)."""
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    tree = material.node_tree
    tree.nodes.clear()
    shaders, texture_nodes = [], {}
    for side, label, input_material, offset in (("source", "Source", source_material, (-1200, 600)),
                                                ("target", "Target", target_material, (-1200, -600))):
        if input_material is not None and input_material.use_nodes and input_material.node_tree is not None:
            nodes = _copy_tree(input_material.node_tree, tree, offset).values()
        else:
            nodes = _default_tree(tree, offset).values()
            if input_material is not None:  # a material without nodes: its viewport colour
                next(n for n in nodes if n.bl_idname == "ShaderNodeBsdfPrincipled").inputs[0].default_value = \
                    input_material.diffuse_color
        _rename_layers(tree, nodes, label, surfaces.get(side))
        output = _surface_output(nodes)
        link = output.inputs["Surface"].links[0] if output is not None and output.inputs["Surface"].is_linked else None
        shaders.append(link.from_socket if link else None)
        texture_nodes[side] = [n for n in nodes if n.bl_idname == "ShaderNodeTexImage"]
        for n in [n for n in nodes if n.bl_idname == "ShaderNodeOutputMaterial"]:
            tree.nodes.remove(n)
    mix = tree.nodes.new("ShaderNodeMixShader")
    mix.location = (0, 0)
    factor = tree.nodes.new("ShaderNodeAttribute")
    factor.attribute_type = "OBJECT"
    factor.attribute_name = MORPH_ATTRIBUTE
    factor.location = (-250, 250)
    tree.links.new(factor.outputs["Fac"], mix.inputs["Fac"])
    for socket, shader in zip((mix.inputs[1], mix.inputs[2]), shaders):
        if shader is not None:
            tree.links.new(shader, socket)
    output = tree.nodes.new("ShaderNodeOutputMaterial")
    output.location = (250, 0)
    tree.links.new(mix.outputs["Shader"], output.inputs["Surface"])
    # Workbench's Texture colour and texture painting show the active image node: the source's.
    if texture_nodes["source"]:
        tree.nodes.active = texture_nodes["source"][0]
    material["meshmorph_texture_nodes"] = {side: [n.name for n in found] for side, found in texture_nodes.items()}
    return material


def assign(obj, surfaces, carried):
    """Gives obj (the result) one mixed material per (source, target) material pair its faces use and
    sets its faces' material indices; returns the names made (none when neither input has materials)."""
    source, target = surfaces.get("source"), surfaces.get("target")
    source_slots = source.materials if source else []
    target_slots = target.materials if target else []
    if not any(source_slots) and not any(target_slots):
        return []

    def slot(materials, indices):
        if not materials:
            return [None] * len(indices)
        return [materials[min(int(i), len(materials) - 1)] for i in indices]

    s = slot(source_slots, carried.material_index.get("source", []))
    t = slot(target_slots, carried.material_index.get("target", []))
    pairs, index = {}, []
    for a, b in zip(s, t):
        key = (a.name if a else "", b.name if b else "")
        if key not in pairs:
            label = f"{key[0] or 'none'} to {key[1] or 'none'} morph"
            pairs[key] = (len(pairs), mixed_material(label, a, b, surfaces))
        index.append(pairs[key][0])
    for _, material in sorted(pairs.values(), key=lambda p: p[0]):
        obj.data.materials.append(material)
    obj.data.polygons.foreach_set("material_index", index)
    return [material.name for _, material in sorted(pairs.values(), key=lambda p: p[0])]
