"""The add-on zip (MESHMORPH_ADDON_ZIP, made by the build's meshmorph_addon_zip target) installs and
enables in a clean Blender the way a user installs it: Blender 3.x takes it as a legacy add-on
(Preferences > Add-ons > Install), Blender 4.2+ as an extension (Install from Disk, into the user
repository). Either way the operators register and the compiled module loads from the installed copy,
never from the source tree. The user folders are fresh temporary ones, so no real configuration is
touched."""

import importlib
import os
import pathlib
import shutil
import sys
import sysconfig
import tempfile
import zipfile

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import support  # noqa: E402  (needs the path above)

ZIP = pathlib.Path(os.environ.get("MESHMORPH_ADDON_ZIP", ""))
EXTENSIONS = bpy.app.version >= (4, 2, 0)

# Nothing of the source tree: support.py put the add-on folder on sys.path, take every such entry off.
sys.path[:] = [p for p in sys.path if not (pathlib.Path(p) / "meshmorph" / "__init__.py").is_file()]
assert not any(name == "meshmorph" or name.startswith("meshmorph.") for name in sys.modules)

# Fresh user folders, so that no real configuration is touched: Blender reads them at start-up (the
# extension repositories' paths are fixed then), so the script runs itself again in a child Blender
# with them set, and passes on its exit status.
if "MESHMORPH_PACKAGE_USER" not in os.environ:
    import subprocess

    user = tempfile.mkdtemp(prefix="meshmorph-package-")
    try:
        env = dict(os.environ, MESHMORPH_PACKAGE_USER=user, BLENDER_USER_RESOURCES=user,
                   BLENDER_USER_SCRIPTS=os.path.join(user, "scripts"),
                   BLENDER_USER_CONFIG=os.path.join(user, "config"))
        child = subprocess.run([bpy.app.binary_path, "-b", "--factory-startup", "--python-exit-code", "1",
                                "--python", os.path.abspath(__file__)], env=env)
    finally:
        shutil.rmtree(user, ignore_errors=True)
    print(f"test_package_install: the Blender with fresh user folders exited with {child.returncode}")
    raise SystemExit(child.returncode)
USER = pathlib.Path(os.environ["MESHMORPH_PACKAGE_USER"])


def _module_suffix():
    return sysconfig.get_config_var("EXT_SUFFIX")  # e.g. .cpython-311-x86_64-linux-gnu.so


def test_zip_holds_one_add_on_folder_for_both_kinds():
    assert ZIP.is_file(), f"no zip at MESHMORPH_ADDON_ZIP={ZIP!s}; build the meshmorph_addon_zip target"
    with zipfile.ZipFile(ZIP) as z:
        names = [n for n in z.namelist() if not n.endswith("/")]
        manifest = z.read("meshmorph/blender_manifest.toml").decode()
        init_py = z.read("meshmorph/__init__.py").decode()
    assert all(n.startswith("meshmorph/") for n in names), names
    assert "bl_info" in init_py
    assert 'id = "meshmorph"' in manifest and 'type = "add-on"' in manifest
    assert f"meshmorph/_meshmorph{_module_suffix()}" in names, (names, "no module for this Python")
    assert not any("__pycache__" in n or n.endswith(".pyc") for n in names), names


def _check_installed(package, installed_root):
    """package: the add-on's module name once installed; installed_root: where its files must be."""
    assert hasattr(bpy.ops.meshmorph, "check_mesh"), "the operator did not register"
    api = importlib.import_module(f"{package}.api")
    native = sys.modules[f"{package}._meshmorph"]
    for module in (api, native):
        path = pathlib.Path(module.__file__).resolve()
        assert installed_root.resolve() in path.parents, f"{module.__name__} loaded from {path}"
    assert pathlib.Path(native.__file__).name == f"_meshmorph{_module_suffix()}"

    bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=2)
    assert bpy.ops.meshmorph.check_mesh() == {"FINISHED"}
    assert api.info(*importlib.import_module(f"{package}.mesh_data").mesh_arrays(
        bpy.context.active_object)[:2])["topology"] == "sphere"


def test_installs_and_enables():
    if EXTENSIONS:
        repo = next(r for r in bpy.context.preferences.extensions.repos if r.module == "user_default")
        assert USER in pathlib.Path(repo.directory).parents, f"user repository not in {USER}: {repo.directory}"
        result = bpy.ops.extensions.package_install_files(filepath=str(ZIP), repo="user_default",
                                                           enable_on_install=True)
        assert result == {"FINISHED"}, result
        package = "bl_ext.user_default.meshmorph"
        assert package in bpy.context.preferences.addons, list(bpy.context.preferences.addons.keys())
        _check_installed(package, pathlib.Path(repo.directory) / "meshmorph")
    else:
        import addon_utils

        addons = pathlib.Path(bpy.utils.user_resource("SCRIPTS", path="addons"))
        assert USER in addons.parents, f"user scripts not in {USER}: {addons}"
        assert bpy.ops.preferences.addon_install(filepath=str(ZIP), target="DEFAULT") == {"FINISHED"}
        assert (addons / "meshmorph" / "__init__.py").is_file(), sorted(p.name for p in addons.iterdir())
        assert bpy.ops.preferences.addon_enable(module="meshmorph") == {"FINISHED"}
        assert addon_utils.check("meshmorph") == (True, True)
        _check_installed("meshmorph", addons / "meshmorph")


support.run_tests(dict(globals()))
