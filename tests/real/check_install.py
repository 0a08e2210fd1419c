"""Judge what tests/real/probe.py found after the install (paths are the chroot's, under /work).

    python3 tests/real/check_install.py out/real/probe.json /work/out/real/user

One line per check (ok / FAIL with what was seen); exit 1 when one fails.
"""
import json
import os
import sys


def main(probe_path, user):
    with open(probe_path) as f:
        p = json.load(f)
    failed = []

    def check(name, ok, figure):
        print(("ok   " if ok else "FAIL ") + f"install/{name}: {figure}")
        if not ok:
            failed.append(name)

    exts = p.get("extension", {})
    want = "bl_ext.user_default.active_motion"
    check("enabled", want in exts and exts[want]["loaded"] and exts[want]["enabled"],
          f"{want}: {exts.get(want)}" if want in exts else f"not among the add-ons: {p.get('addons')}")
    info = exts.get(want, {})
    home = os.path.join(user, "extensions", "user_default", "active_motion")
    check("installed in the fresh user config", (info.get("file") or "").startswith(home + os.sep),
          f"{info.get('file')} (expected under {home})")
    check("operator and settings registered", info.get("operator_registered") and info.get("scene_settings"),
          f"ACTIVE_MOTION_OT_simulate_swing {info.get('operator_registered')}, "
          f"Scene.active_motion {info.get('scene_settings')}")
    site = p.get("wheels_site", "")
    local = os.path.join(user, "extensions", ".local")
    check("wheels folder under the user config", site.startswith(local + os.sep) and p.get("wheels_site_on_path"),
          f"{site} (on sys.path: {p.get('wheels_site_on_path')})")
    mj = p.get("mujoco")
    if mj is None:
        check("import mujoco", False, (p.get("mujoco_error") or "no result").strip().splitlines()[-1])
        return failed
    check("import mujoco resolves to the bundled wheel", mj["file"].startswith(site + os.sep),
          f"mujoco {mj['version']} from {mj['file']}")
    outside = [n for n in mj["native"] if not n.startswith(site + os.sep)]
    check("mujoco's compiled modules come from the bundled wheels", mj["native"] and not outside,
          f"{len(mj['native'])} modules, e.g. {mj['native'][:1]}" if not outside else f"outside: {outside}")
    check("mujoco works", mj.get("model_nq") == 7, f"a free body compiles, nq={mj.get('model_nq')}")
    return failed


if __name__ == "__main__":
    sys.exit(1 if main(sys.argv[1], sys.argv[2]) else 0)
