"""The add-on's preferences (`bl_idname` is the extension's own package name, never hard-coded)."""
import bpy
from bpy.props import IntProperty

PACKAGE = __package__.rpartition(".")[0]


class ActiveMotionPreferences(bpy.types.AddonPreferences):
    bl_idname = PACKAGE

    tick_ms: IntProperty(name="UI Step", description="Milliseconds of simulation work between screen updates "
                         "while simulating in the window", default=60, min=10, max=1000)

    def draw(self, context):
        self.layout.prop(self, "tick_ms")


def get(context):
    addon = context.preferences.addons.get(PACKAGE)
    return addon.preferences if addon else None


CLASSES = [ActiveMotionPreferences]
