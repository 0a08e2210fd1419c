"""`make dist`: the per-platform zips pass Blender's validator and install into a clean Blender.

The zips are built once per session into a temporary folder, with `wheels/` as the download cache: the
first run downloads the wheels (network), later runs reuse the cache offline. A failed build fails the
tests; nothing here is skipped.
"""
import functools
import importlib.util
import json
import os
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
BUILD_SCRIPT = ROOT / "tools" / "build_dist.py"
PLATFORMS = ("linux-x64", "linux-arm64", "macos-arm64", "macos-x64", "windows-x64")
PACKAGE_DIRS = ("addon", "controllers", "operators")
EXCLUDED_PREFIXES = ("tests/", ".venv", "tools/", "bench/", ".git/", ".ci/", "dist/")
DEV_ARTEFACTS = ("MUJOCO_LOG.TXT", ".npz", ".blend1")

pytestmark = pytest.mark.network


@functools.cache
def load_build_dist():
    spec = importlib.util.spec_from_file_location("build_dist", BUILD_SCRIPT)
    module = sys.modules["build_dist"] = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def repo_manifest() -> dict:
    return tomllib.loads((ROOT / "blender_manifest.toml").read_text(encoding="utf-8"))


def zip_path(dist: Path, platform: str) -> Path:
    manifest = repo_manifest()
    return dist / f"{manifest['id']}-{manifest['version']}-{platform}.zip"


@pytest.fixture(scope="session")
def dist(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("dist")
    cmd = [sys.executable, str(BUILD_SCRIPT), "--out", str(out), "--wheels-cache", str(ROOT / "wheels")]
    result = subprocess.run(cmd, capture_output=True, text=True, timeout=1800)
    assert result.returncode == 0, f"build_dist.py failed:\n{result.stdout}\n{result.stderr}"
    return out


def wheel_tags(name: str) -> tuple[str, str]:
    """(project, python tag) of a wheel file name."""
    parts = name.removesuffix(".whl").split("-")
    return parts[0].lower(), parts[-3]


# ---------------------------------------------------------------------------------------------------
# The zips

@pytest.mark.parametrize("platform", PLATFORMS)
def test_zip_passes_blenders_validator(dist, platform):
    build_dist = load_build_dist()
    tags = build_dist.blender_scripts_dir() / "modules/_bpy_internal/extensions/tags.py"
    cmd = [sys.executable, str(build_dist.blender_ext_path()), "validate", "--valid-tags", str(tags),
           str(zip_path(dist, platform))]
    result = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "ERROR" not in result.stdout + result.stderr


@pytest.mark.parametrize("platform", PLATFORMS)
def test_zip_manifest_names_its_platform_and_wheels(dist, platform):
    with zipfile.ZipFile(zip_path(dist, platform)) as zf:
        manifest = tomllib.loads(zf.read("blender_manifest.toml").decode("utf-8"))
        in_zip = {n for n in zf.namelist() if n.startswith("wheels/")}
    assert manifest["platforms"] == [platform]
    assert {w.removeprefix("./") for w in manifest["wheels"]} == in_zip
    assert {k: v for k, v in manifest.items() if k not in ("platforms", "wheels")} == repo_manifest()


@pytest.mark.parametrize("platform", PLATFORMS)
def test_zip_carries_mujoco_for_cp311_and_cp313_and_no_numpy(dist, platform):
    with zipfile.ZipFile(zip_path(dist, platform)) as zf:
        wheels = [wheel_tags(n.removeprefix("wheels/")) for n in zf.namelist() if n.startswith("wheels/")]
    mujoco_binaries = {tag for project, tag in wheels if project in ("mujoco", "mujoco_core") and tag != "py3"}
    assert mujoco_binaries == {"cp311", "cp313"}
    assert not [project for project, _ in wheels if project == "numpy"]


def test_linux_zip_holds_the_extension_and_no_dev_files(dist):
    with zipfile.ZipFile(zip_path(dist, "linux-x64")) as zf:
        names = set(zf.namelist())
    assert {"__init__.py", "blender_manifest.toml"} <= names
    assert not [n for n in names if n.startswith(EXCLUDED_PREFIXES)]
    assert not [n for n in names if "__pycache__/" in n or n.endswith(".pyc")]
    assert not [n for n in names if n.endswith(DEV_ARTEFACTS)]
    sources = load_build_dist().git_files()
    expected = {p for p in sources if p.startswith(tuple(d + "/" for d in PACKAGE_DIRS)) and p.endswith(".py")}
    assert expected <= names, sorted(expected - names)


# ---------------------------------------------------------------------------------------------------
# Installing into a clean Blender (bpy), with the venv's own mujoco hidden

INSTALL_SCRIPT = r'''
import json, os, site, sys
from importlib.machinery import PathFinder

zip_file, home = sys.argv[1], os.path.realpath(sys.argv[2])
HIDDEN = [os.path.realpath(p) for p in (*site.getsitepackages(), site.getusersitepackages())]

def hidden(entry):
    entry = os.path.realpath(entry)
    return any(entry == h or entry.startswith(h + os.sep) for h in HIDDEN)

class HideInstalledMujoco:
    """`mujoco` and its submodules resolve only outside the interpreter's own site-packages."""
    @staticmethod
    def find_spec(name, path=None, target=None):
        if name.partition(".")[0] != "mujoco":
            return None
        spec = PathFinder.find_spec(name, [p for p in (sys.path if path is None else path) if not hidden(p)])
        if spec is None:
            raise ModuleNotFoundError(f"No module named {name!r} (site-packages hidden)", name=name)
        return spec

sys.meta_path.insert(0, HideInstalledMujoco)
report = {}
try:
    import mujoco
    report["mujoco_before_install"] = mujoco.__file__
except ImportError:
    report["mujoco_before_install"] = None

import bpy
extensions = os.path.realpath(bpy.utils.user_resource("EXTENSIONS"))
if not extensions.startswith(home + os.sep):
    sys.exit(f"refusing to install: Blender's user folder {extensions} is outside {home}")
report["site_packages"] = os.path.join(
    extensions, ".local", "lib", "python{}.{}".format(*sys.version_info[:2]), "site-packages")
try:
    bpy.ops.extensions.package_install_files(filepath=zip_file, repo="user_default", enable_on_install=True)
    report["install_error"] = None
except Exception as ex:
    report["install_error"] = str(ex)
report["addons"] = list(bpy.context.preferences.addons.keys())
report["operators"] = dir(bpy.ops.active_motion)
if "simulate_swing" in report["operators"]:
    scene = bpy.context.scene
    scene.active_motion.swing.seconds = 2.0
    report["simulate_swing"] = sorted(bpy.ops.active_motion.simulate_swing())
    report["baked"] = sorted(o.name for o in scene.objects if o.type == "ARMATURE")
try:
    import mujoco
    report["mujoco_file"] = os.path.realpath(mujoco.__file__)
    report["mujoco_modules"] = sorted({os.path.realpath(m.__file__) for n, m in sys.modules.items()
                                       if n.partition(".")[0] == "mujoco" and getattr(m, "__file__", None)})
except ImportError as ex:
    report["mujoco_file"] = "ImportError: " + str(ex)
print("REPORT " + json.dumps(report))
'''


def clean_blender_env(home: Path) -> dict:
    env = {k: v for k, v in os.environ.items() if not k.startswith(("BLENDER_", "PYTHON", "XDG_"))}
    env.update(HOME=str(home), USERPROFILE=str(home), BLENDER_USER_RESOURCES=str(home / "blender"),
               XDG_CONFIG_HOME=str(home / ".config"), XDG_DATA_HOME=str(home / ".local/share"),
               XDG_CACHE_HOME=str(home / ".cache"), PYTHONNOUSERSITE="1")
    return env


def install_in_clean_blender(zip_file: Path, home: Path) -> dict:
    home.mkdir(parents=True, exist_ok=True)
    cmd = [sys.executable, "-c", INSTALL_SCRIPT, str(zip_file), str(home)]
    result = subprocess.run(cmd, capture_output=True, text=True, timeout=600, env=clean_blender_env(home))
    lines = [line for line in result.stdout.splitlines() if line.startswith("REPORT ")]
    assert result.returncode == 0 and lines, f"install script failed:\n{result.stdout}\n{result.stderr}"
    return {**json.loads(lines[-1].removeprefix("REPORT ")), "log": result.stdout + result.stderr}


def with_stub_addon(zip_file: Path, out: Path) -> Path:
    """A copy of the zip whose add-on only imports mujoco: tests the wheels apart from the add-on's code."""
    stub = b"def register():\n    import mujoco  # noqa: F401\n\n\ndef unregister():\n    pass\n"
    with zipfile.ZipFile(zip_file) as src, zipfile.ZipFile(out, "w") as dst:
        for info in src.infolist():
            dst.writestr(info, stub if info.filename == "__init__.py" else src.read(info))
    return out


def assert_mujoco_from_extension(report: dict) -> None:
    assert report["mujoco_before_install"] is None, "the venv's mujoco is not hidden"
    site_packages = os.path.realpath(report["site_packages"]) + os.sep
    assert report["mujoco_file"].startswith(site_packages), report["log"]
    assert all(path.startswith(site_packages) for path in report["mujoco_modules"]), report["mujoco_modules"]


def test_bundled_wheels_provide_mujoco(dist, tmp_path):
    zip_file = with_stub_addon(zip_path(dist, "linux-x64"), tmp_path / "stub.zip")
    report = install_in_clean_blender(zip_file, tmp_path / "home")
    assert report["install_error"] is None, report["log"]
    assert any(key.endswith("active_motion") for key in report["addons"]), report["addons"]
    assert_mujoco_from_extension(report)


def test_extension_installs_and_enables_in_clean_blender(dist, tmp_path):
    report = install_in_clean_blender(zip_path(dist, "linux-x64"), tmp_path / "home")
    assert report["install_error"] is None, report["log"]
    assert any(key.endswith("active_motion") for key in report["addons"]), report["addons"]
    from active_motion.controllers import tasks

    for task in tasks.available():
        assert f"simulate_{task}" in report["operators"], report["operators"]
    assert report["simulate_swing"] == ["FINISHED"], report["log"]
    assert "Swing Child" in report["baked"]
    assert_mujoco_from_extension(report)
