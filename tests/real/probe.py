"""After the install: is the extension enabled, and where does `import mujoco` come from?

Run inside the real Blender, in the background, with the test's user configuration:
    blender -b --python tests/real/probe.py -- OUT.json
It writes what it found to OUT.json; tests/real/check_install.py judges it.
"""
import json
import os
import sys
import traceback

import addon_utils
import bpy

out_path = sys.argv[sys.argv.index("--") + 1]
found = {"blender": bpy.app.version_string, "python": sys.version.split()[0],
         "user_resources": os.environ.get("BLENDER_USER_RESOURCES")}

prefs = bpy.context.preferences
found["addons"] = sorted(prefs.addons.keys())
found["extension_modules"] = sorted(m for m in found["addons"] if m.endswith(".active_motion"))
found["repos"] = [{"module": r.module, "directory": r.directory, "enabled": r.enabled}
                  for r in prefs.extensions.repos]
for module in found["extension_modules"]:
    loaded, enabled = addon_utils.check(module)
    mod = sys.modules.get(module)
    found.setdefault("extension", {})[module] = {
        "loaded": loaded, "enabled": enabled,
        "file": getattr(mod, "__file__", None),
        "operator_registered": hasattr(bpy.types, "ACTIVE_MOTION_OT_simulate_swing"),
        "scene_settings": hasattr(bpy.types.Scene, "active_motion"),
    }

# where Blender puts the wheels of user extensions (the same folder extensions/.local/... under it)
local = bpy.utils.user_resource("EXTENSIONS", path=".local")
found["extensions_local"] = local
found["wheels_site"] = os.path.join(local, "lib", f"python{sys.version_info.major}.{sys.version_info.minor}",
                                    "site-packages")
found["wheels_site_on_path"] = found["wheels_site"] in [os.path.normpath(p) for p in sys.path]
try:
    import mujoco

    found["mujoco"] = {"version": mujoco.__version__, "file": os.path.realpath(mujoco.__file__)}
    native = [m for name, m in sys.modules.items()
              if name.startswith("mujoco") and getattr(m, "__file__", "") and m.__file__.endswith(".so")]
    found["mujoco"]["native"] = sorted(os.path.realpath(m.__file__) for m in native)
    model = mujoco.MjModel.from_xml_string("<mujoco><worldbody><body><freejoint/><geom size='.1'/>"
                                           "</body></worldbody></mujoco>")
    found["mujoco"]["model_nq"] = model.nq
except Exception:  # noqa: BLE001 - the check reports it
    found["mujoco_error"] = traceback.format_exc()

with open(out_path, "w") as f:
    json.dump(found, f, indent=1, sort_keys=True)
