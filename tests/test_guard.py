"""The core never imports bpy: every controllers module imports with bpy blocked."""
import subprocess
import sys

BLOCK = """
import sys, importlib, pkgutil
class Block:
    def find_spec(self, name, path=None, target=None):
        if name == "bpy" or name.startswith("bpy.") or name == "mathutils":
            raise ImportError("bpy is blocked in the core")
sys.meta_path.insert(0, Block())
import active_motion.controllers as c
import active_motion.controllers.tasks as t
names = [m.name for m in pkgutil.walk_packages(c.__path__, c.__name__ + ".")]
for n in names:
    importlib.import_module(n)
assert "bpy" not in sys.modules
print(len(names))
"""


def test_controllers_import_without_bpy():
    r = subprocess.run([sys.executable, "-c", BLOCK], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert int(r.stdout.strip()) >= 10
