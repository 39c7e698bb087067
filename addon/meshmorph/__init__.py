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


# The add-on's modules, registered in this order (unregistered in reverse). Each has register() and
# unregister(). properties comes first: the others refer to its property groups.
MODULES = ("properties", "operators", "pairs_ops", "pick", "markers", "panel", "bake_operators", "bake_panel",
           "make_morphable")


def _modules():
    import importlib

    return [importlib.import_module(f".{name}", __name__) for name in MODULES]


def register():
    for module in _modules():
        module.register()


def unregister():
    for module in reversed(_modules()):
        module.unregister()
