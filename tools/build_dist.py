"""Build the installable extension: one ``dist/<id>-<version>-<platform>.zip`` per Blender platform.

Usage (from the repository root)::

    .venv/bin/python tools/build_dist.py [--platform P ...] [--out dist] [--wheels-cache wheels]

Each zip holds the extension's files (git-tracked and untracked-not-ignored, minus the manifest's
``[build] paths_exclude_pattern``), the platform's wheels under ``wheels/`` (CPython 3.11 and 3.13, never
numpy: Blender ships its own) and a generated ``blender_manifest.toml`` naming that platform and those
wheels. Every zip is checked with Blender's own extension CLI (``blender_ext.py validate``, shipped in the
bpy wheel). Wheels are fetched with ``pip download`` into the cache folder, which is tried first, offline.
A platform that cannot be built makes the script fail (exit status 1); none is skipped.
"""
from __future__ import annotations

import argparse
import importlib.util
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import tomllib
import zipfile
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MANIFEST = "blender_manifest.toml"
PYTHONS = ("3.11", "3.13")
ZIP_DATE = (1980, 1, 1, 0, 0, 0)  # fixed, so that a rebuild from the same tree gives the same bytes

MUJOCO = ("mujoco==4.0.1", "mujoco-core==4.0.1")
# mujoco-core 4.x has no Intel-Mac wheels: 3.3.7 is the last MuJoCo built for macosx x86_64. Its
# `import mujoco` needs typing_extensions, which its metadata does not declare.
MUJOCO_INTEL_MAC = ("mujoco==3.3.7", "typing-extensions==4.16.0")

# Declared runtime dependencies that are deliberately left out; `import mujoco` works without them.
NOT_BUNDLED = {
    "numpy": "Blender ships its own",
    "glfw": "only for MuJoCo's interactive viewer and GLFW rendering",
    "pyopengl": "only for MuJoCo's OpenGL rendering",
    "mujoco-studio": "MuJoCo's studio viewer",
    "absl-py": "only MuJoCo's viewer and code generators use it",
    "etils": "only MuJoCo's viewer uses it",
}


@dataclass(frozen=True)
class Target:
    pip_platforms: tuple[str, ...]  # wheel platform tags handed to `pip download --platform`
    requirements: tuple[str, ...]  # pinned `name==version`, installed without their dependencies


def manylinux(arch: str) -> tuple[str, ...]:
    """Blender 4.2+ needs glibc 2.28; pip does not widen `manylinux_2_28` to older tags itself."""
    return (*(f"manylinux_2_{minor}_{arch}" for minor in range(28, 16, -1)), f"manylinux2014_{arch}")


TARGETS = {
    "linux-x64": Target(manylinux("x86_64"), MUJOCO),
    "linux-arm64": Target(manylinux("aarch64"), MUJOCO),
    "macos-arm64": Target(("macosx_11_0_arm64",), MUJOCO),  # pip widens macOS tags down itself
    "macos-x64": Target(("macosx_11_0_x86_64",), MUJOCO_INTEL_MAC),
    "windows-x64": Target(("win_amd64",), MUJOCO),
}


class BuildError(Exception):
    pass


# ---------------------------------------------------------------------------------------------------
# Blender's extension CLI (a stand-alone script inside the bpy wheel)

def blender_scripts_dir() -> Path:
    spec = importlib.util.find_spec("bpy")
    if spec is None or not spec.submodule_search_locations:
        raise BuildError("bpy is not importable: Blender's extension CLI is needed to validate the zips")
    bpy_dir = Path(next(iter(spec.submodule_search_locations)))
    found = sorted(bpy_dir.glob("*/scripts/addons_core/bl_pkg/cli/blender_ext.py"))
    if not found:
        raise BuildError(f"no blender_ext.py under {bpy_dir}")
    return found[-1].parents[3]


def blender_ext_path() -> Path:
    return blender_scripts_dir() / "addons_core/bl_pkg/cli/blender_ext.py"


def load_blender_ext():
    spec = importlib.util.spec_from_file_location("blender_ext", blender_ext_path())
    module = sys.modules["blender_ext"] = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


# ---------------------------------------------------------------------------------------------------
# Wheels

def pip_download(requirements, pip_platforms, python, dest: Path, extra: list[str]) -> None:
    cmd = [sys.executable, "-m", "pip", "download", "--quiet", "--only-binary=:all:", "--no-deps",
           "--implementation", "cp", "--python-version", python, "--dest", str(dest), *extra]
    for tag in pip_platforms:
        cmd += ["--platform", tag]
    result = subprocess.run([*cmd, *requirements], capture_output=True, text=True)
    if result.returncode != 0:
        raise BuildError(f"pip download failed for {' '.join(requirements)} (cp{python.replace('.', '')}, "
                         f"{pip_platforms[0]}):\n{result.stderr.strip()}")


def fetch_wheels(target: Target, python: str, cache: Path) -> list[Path]:
    """The wheels of `target` for `python`, from the cache if it has them, else from the index."""
    cache.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=cache, prefix=".download-") as tmp:
        tmp = Path(tmp)
        offline = ["--no-index", "--find-links", str(cache)]
        try:
            pip_download(target.requirements, target.pip_platforms, python, tmp, offline)
        except BuildError:
            pip_download(target.requirements, target.pip_platforms, python, tmp, [])
        wheels = []
        for path in sorted(tmp.glob("*.whl")):
            os.replace(path, cache / path.name)
            wheels.append(cache / path.name)
    if len(wheels) != len(target.requirements):
        raise BuildError(f"expected {len(target.requirements)} wheels, pip gave {[w.name for w in wheels]}")
    return wheels


def canonical(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def wheel_project(wheel: Path) -> str:
    return canonical(wheel.name.split("-")[0])


def required_dists(wheel: Path) -> set[str]:
    """The unconditional `Requires-Dist` names of a wheel (extras left out)."""
    with zipfile.ZipFile(wheel) as zf:
        name = next(n for n in zf.namelist() if n.count("/") == 1 and n.endswith(".dist-info/METADATA"))
        metadata = zf.read(name).decode("utf-8")
    names = set()
    for line in metadata.splitlines():
        if line.startswith("Requires-Dist:") and "extra ==" not in line:
            names.add(canonical(re.match(r"[A-Za-z0-9._-]+", line.split(":", 1)[1].strip()).group()))
    return names


def check_dependencies(wheels: list[Path]) -> None:
    bundled = {wheel_project(w) for w in wheels}
    if "numpy" in bundled:
        raise BuildError("numpy must never be bundled: Blender ships its own")
    missing = {dep for w in wheels for dep in required_dists(w)} - bundled - set(NOT_BUNDLED)
    if missing:
        raise BuildError(f"undecided dependencies {sorted(missing)}: bundle them or list them in NOT_BUNDLED")


def platform_wheels(target: Target, cache: Path) -> list[Path]:
    wheels = {w.name: w for python in PYTHONS for w in fetch_wheels(target, python, cache)}
    result = [wheels[name] for name in sorted(wheels)]
    check_dependencies(result)
    return result


# ---------------------------------------------------------------------------------------------------
# Extension files and manifest

def read_manifest() -> tuple[str, dict]:
    text = (ROOT / MANIFEST).read_text(encoding="utf-8")
    data = tomllib.loads(text)
    for key in ("platforms", "wheels"):
        if key in data:
            raise BuildError(f"{MANIFEST} must not set `{key}`: this script writes it per platform")
    return text, data


def git_files() -> list[str]:
    out = subprocess.run(["git", "-C", str(ROOT), "ls-files", "-z", "-co", "--exclude-standard"],
                         capture_output=True, check=True).stdout.decode("utf-8")
    paths = sorted(set(p for p in out.split("\0") if p))
    return [p for p in paths if (ROOT / p).is_file() and not (ROOT / p).is_symlink()]


def is_excluded(path: str, matcher) -> bool:
    """Blender's build prunes excluded folders, so test every parent folder (with a slash), then the file."""
    parts = path.split("/")
    parents = ["/".join(parts[:i]) + "/" for i in range(1, len(parts))]
    return any(matcher.test_path(p) for p in (*parents, path))


def extension_files(manifest: dict, blender_ext) -> list[str]:
    patterns = manifest.get("build", {}).get("paths_exclude_pattern", [])
    matcher = blender_ext.PathPatternMatch(patterns)
    return [p for p in git_files() if p != MANIFEST and not is_excluded(p, matcher)]


def toml_list(values: list[str]) -> str:
    return "[\n" + "".join(f"  {json.dumps(v)},\n" for v in values) + "]"


def generated_manifest(source: str, platform: str, wheel_paths: list[str]) -> str:
    """The repository's manifest with `platforms` and `wheels` added as top-level keys (before any table)."""
    lines = source.splitlines(keepends=True)
    at = next((i for i, line in enumerate(lines) if line.lstrip().startswith("[")), len(lines))
    block = (f"# Generated by tools/build_dist.py for {platform}.\n"
             f"platforms = {toml_list([platform])}\nwheels = {toml_list(wheel_paths)}\n\n")
    text = "".join(lines[:at]) + block + "".join(lines[at:])
    expected = {**tomllib.loads(source), "platforms": [platform], "wheels": wheel_paths}
    if tomllib.loads(text) != expected:
        raise BuildError(f"could not add platforms/wheels to {MANIFEST} as top-level keys")
    return text


# ---------------------------------------------------------------------------------------------------
# Zip

def zip_entry(name: str, mode: int = 0o644) -> zipfile.ZipInfo:
    info = zipfile.ZipInfo(name, date_time=ZIP_DATE)
    info.external_attr = (0o100000 | mode) << 16
    info.compress_type = zipfile.ZIP_STORED if name.endswith(".whl") else zipfile.ZIP_DEFLATED
    return info


def write_zip(out: Path, files: list[str], manifest_text: str, wheels: list[Path]) -> None:
    tmp = out.with_name(f".{out.name}.tmp")
    try:
        with zipfile.ZipFile(tmp, "w", compresslevel=9) as zf:
            zf.writestr(zip_entry(MANIFEST), manifest_text)
            for path in files:
                mode = 0o755 if os.access(ROOT / path, os.X_OK) else 0o644
                zf.writestr(zip_entry(path, mode), (ROOT / path).read_bytes())
            for wheel in wheels:
                with zf.open(zip_entry(f"wheels/{wheel.name}"), "w") as dst, open(wheel, "rb") as src:
                    shutil.copyfileobj(src, dst, 1 << 20)
        os.replace(tmp, out)
    finally:
        tmp.unlink(missing_ok=True)


# ---------------------------------------------------------------------------------------------------
# Validation

def run_blender_validate(zip_path: Path) -> None:
    tags = blender_scripts_dir() / "modules/_bpy_internal/extensions/tags.py"
    cmd = [sys.executable, str(blender_ext_path()), "validate", "--valid-tags", str(tags), str(zip_path)]
    result = subprocess.run(cmd, capture_output=True, text=True)
    output = (result.stdout + result.stderr).strip()
    if result.returncode != 0 or "ERROR" in output:
        raise BuildError(f"Blender's validator rejected {zip_path.name}:\n{output}")


def check_zip(zip_path: Path, platform: str, blender_ext) -> None:
    """Blender's validator reads the manifest only: also check that its wheels are there and fit."""
    run_blender_validate(zip_path)
    with zipfile.ZipFile(zip_path) as zf:
        manifest = tomllib.loads(zf.read(MANIFEST).decode("utf-8"))
        names = set(zf.namelist())
    if manifest.get("platforms") != [platform]:
        raise BuildError(f"{zip_path.name}: platforms is {manifest.get('platforms')}")
    for wheel in manifest["wheels"]:
        if wheel.removeprefix("./") not in names:
            raise BuildError(f"{zip_path.name}: {wheel} is listed but not in the zip")
        if not blender_ext.blender_platform_compatible_with_wheel_platform_from_filepath(platform, wheel):
            raise BuildError(f"{zip_path.name}: Blender would not install {wheel} on {platform}")
    versions = blender_ext.python_versions_from_wheels(manifest["wheels"])
    if not {(3, 11), (3, 13)} <= set(versions):
        raise BuildError(f"{zip_path.name}: wheels cover Python {sorted(versions)}, not 3.11 and 3.13")


# ---------------------------------------------------------------------------------------------------
# Main

def build_platform(platform: str, out_dir: Path, cache: Path, blender_ext) -> Path:
    manifest_text, manifest = read_manifest()
    wheels = platform_wheels(TARGETS[platform], cache)
    text = generated_manifest(manifest_text, platform, [f"./wheels/{w.name}" for w in wheels])
    out = out_dir / f"{manifest['id']}-{manifest['version']}-{platform}.zip"
    out.unlink(missing_ok=True)  # a failed build leaves no zip behind, not even an older one
    write_zip(out, extension_files(manifest, blender_ext), text, wheels)
    try:
        check_zip(out, platform, blender_ext)
    except BuildError:
        out.unlink()
        raise
    return out


def parse_args(argv=None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--platform", action="append", choices=sorted(TARGETS), dest="platforms",
                        help="a Blender platform to build (repeatable; default: all)")
    parser.add_argument("--out", type=Path, default=ROOT / "dist", help="output folder (default: dist)")
    parser.add_argument("--wheels-cache", type=Path, default=ROOT / "wheels",
                        help="download cache for wheels (default: wheels)")
    return parser.parse_args(argv)


def main(argv=None) -> int:
    args = parse_args(argv)
    platforms = args.platforms or list(TARGETS)
    args.out.mkdir(parents=True, exist_ok=True)
    blender_ext = load_blender_ext()
    failed = []
    for platform in platforms:
        try:
            out = build_platform(platform, args.out, args.wheels_cache.resolve(), blender_ext)
        except (BuildError, subprocess.CalledProcessError, OSError) as ex:
            print(f"error: {platform}: {ex}", file=sys.stderr)
            failed.append(platform)
            continue
        with zipfile.ZipFile(out) as zf:
            wheels = [n.removeprefix("wheels/") for n in zf.namelist() if n.startswith("wheels/")]
        print(f"{out} ({out.stat().st_size / 1e6:.1f} MB, validated): {', '.join(wheels)}")
    if failed:
        print(f"error: not built: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
