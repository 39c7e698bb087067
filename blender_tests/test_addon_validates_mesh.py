"""Debian's Blender imports the add-on package, registers it, and validates Blender meshes through
the compiled module: a sphere-like primitive passes, a torus is reported, nothing crashes."""

import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import support  # noqa: E402  (needs the path above)


def test_registers_and_unregisters():
    import meshmorph

    meshmorph.register()
    try:
        assert hasattr(bpy.ops.meshmorph, "check_mesh")
        assert bpy.ops.meshmorph.check_mesh.poll() is False  # no active mesh yet
    finally:
        meshmorph.unregister()


def test_module_validates_blender_meshes():
    from meshmorph import api
    from meshmorph.mesh_data import mesh_arrays

    bpy.ops.mesh.primitive_uv_sphere_add(segments=24, ring_count=12)
    sphere = bpy.context.active_object
    vertices, faces, notes = mesh_arrays(sphere)
    assert vertices.shape == (len(sphere.data.vertices), 3)
    report = api.info(vertices, faces)
    assert report["topology"] == "sphere", report
    assert report["vertices"] == len(sphere.data.vertices)
    assert notes and "split into triangles" in notes[0]  # UV spheres are mostly quads

    bpy.ops.mesh.primitive_torus_add()
    torus = bpy.context.active_object
    report = api.info(*mesh_arrays(torus)[:2])
    assert report["topology"] == "unsupported" and report["genus"] == 1

    bpy.ops.mesh.primitive_plane_add()
    assert api.info(*mesh_arrays(bpy.context.active_object)[:2])["topology"] == "disk"


def test_operator_reports_and_never_modifies_the_object():
    import meshmorph

    meshmorph.register()
    try:
        bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=3)
        ico = bpy.context.active_object
        before = [tuple(v.co) for v in ico.data.vertices]
        assert bpy.ops.meshmorph.check_mesh() == {"FINISHED"}
        assert [tuple(v.co) for v in ico.data.vertices] == before

        bpy.ops.mesh.primitive_torus_add()
        # An unsupported mesh is an error report and a cancelled operator, not an exception.
        try:
            result = bpy.ops.meshmorph.check_mesh()
        except RuntimeError as error:  # Blender raises the ERROR report when run from a script
            assert "unsupported mesh" in str(error) and "genus 1" in str(error), error
        else:
            raise AssertionError(f"an unsupported torus was accepted: {result}")
    finally:
        meshmorph.unregister()


def test_real_mesh_round_trip_through_blender():
    from meshmorph import api
    from meshmorph.mesh_data import mesh_arrays

    mesh = api.read_mesh(support.DATA_DIR / "cow.off")
    data = bpy.data.meshes.new("cow")
    data.from_pydata(mesh.vertices.tolist(), [], mesh.faces.tolist())
    cow = bpy.data.objects.new("cow", data)
    bpy.context.scene.collection.objects.link(cow)
    vertices, faces, _ = mesh_arrays(cow)
    assert api.info(vertices, faces)["topology"] == "sphere"
    simplified = api.simplify(vertices, faces, 500, keep=[0, 100])
    assert len(simplified.vertices) == 500 and {0, 100} <= set(simplified.original_index.tolist())


support.run_tests(dict(globals()))
