"""Registers every module's CLASSES in order (and unregisters them in reverse), the scene settings and the
`blender -c active_motion` command. Errors are never swallowed: a failing register() raises.
"""
import bpy

from ..operators import simulate
from . import panels, preferences, properties

MODULES = (properties, preferences, simulate, panels)
_cli_handle = None


def register():
    global _cli_handle
    for module in MODULES:
        for cls in module.CLASSES:
            bpy.utils.register_class(cls)
    properties.register_scene()
    if hasattr(bpy.utils, "register_cli_command"):
        _cli_handle = bpy.utils.register_cli_command("active_motion", _cli)


def unregister():
    global _cli_handle
    if _cli_handle is not None:
        bpy.utils.unregister_cli_command(_cli_handle)
        _cli_handle = None
    properties.unregister_scene()
    for module in reversed(MODULES):
        for cls in reversed(module.CLASSES):
            bpy.utils.unregister_class(cls)


def _cli(argv):
    from .cli import main

    return main(argv)
