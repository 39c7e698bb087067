"""meshmorph: morph one mesh into another of different topology.

This package is both the Blender add-on and the Python interface (meshmorph.api). Importing it
needs neither bpy nor the compiled module; register() imports the Blender parts only when Blender
calls it.
"""

bl_info = {
    "name": "meshmorph",
    "author": "meshmorph developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > Morph",
    "description": "Morph one mesh into another of different topology through feature pairs",
    "category": "Animation",
}


def register():
    import bpy

    from . import operators

    for cls in operators.CLASSES:
        bpy.utils.register_class(cls)


def unregister():
    import bpy

    from . import operators

    for cls in reversed(operators.CLASSES):
        bpy.utils.unregister_class(cls)
