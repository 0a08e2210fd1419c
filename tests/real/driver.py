"""The driver: runs inside a windowed Blender (`blender --python tests/real/driver.py -- --io DIR`).

It is the test's eyes inside Blender. The pilot (tests/real/pilot.py) clicks and types with xdotool, and
asks the driver what Blender now shows, through files:

    DIR/cmd-0007.json     {"op": "state"}           written by the pilot
    DIR/reply-0007.json   {"ok": true, ...}         written by the driver (atomically) once it has run

A timer (`bpy.app.timers`) polls DIR every few milliseconds, so every answer is given from Blender's own
event loop, between the events the pilot's clicks and keys caused. The driver never clicks: what it does
itself is only what a user would do with a menu or a field (open the sidebar, set a setting and push
an undo step, save, frame the bake for a screenshot, quit), and each reply says what it did.

While a Simulate operator runs modally, the driver also records what the operator shows in the status
bar (workspace.status_text_set, observed and passed on unchanged) and the operator's own state.
"""
import hashlib
import json
import math
import os
import sys
import time
import traceback

import bpy
from mathutils import Euler

ARGS = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
IO = ARGS[ARGS.index("--io") + 1] if "--io" in ARGS else "/work/out/real/ui/io"
POLL_S = 0.01


def write_json(path, data):
    tmp = f"{path}.tmp"
    with open(tmp, "w") as f:
        json.dump(data, f, indent=1, sort_keys=True, default=str)
    os.replace(tmp, path)


# ---------------------------------------------------------------- what the status bar is told

STATUS = {"last": None, "history": []}
_status_text_set = bpy.types.WorkSpace.status_text_set


def _observed_status_text_set(self, text):
    """WorkSpace.status_text_set, unchanged, with each text recorded (the status bar has no getter)."""
    STATUS["last"] = text if isinstance(text, str) or text is None else repr(text)
    STATUS["history"].append((round(time.time(), 3), STATUS["last"]))
    del STATUS["history"][:-200]
    return _status_text_set(self, text)


bpy.types.WorkSpace.status_text_set = _observed_status_text_set


# ---------------------------------------------------------------- has it drawn?

DRAWS = {"WINDOW": 0}  # the viewport's main region (the sidebar's panels call no draw handlers)


def _drawn(region_type):
    DRAWS[region_type] += 1


for _region_type in DRAWS:
    bpy.types.SpaceView3D.draw_handler_add(_drawn, (_region_type,), _region_type, "POST_PIXEL")


# ---------------------------------------------------------------- reading the screen

def window():
    return bpy.context.window_manager.windows[0]


def view3d(win=None):
    """(area, its WINDOW region, its UI region, its space) of the largest 3D viewport."""
    win = win or window()
    areas = [a for a in win.screen.areas if a.type == "VIEW_3D"]
    if not areas:
        return None, None, None, None
    area = max(areas, key=lambda a: a.width * a.height)
    regions = {r.type: r for r in area.regions}
    return area, regions.get("WINDOW"), regions.get("UI"), area.spaces.active


def rect(thing):
    return {"x": thing.x, "y": thing.y, "width": thing.width, "height": thing.height}


def running_operators(win=None):
    win = win or window()
    return [op.bl_idname for op in win.modal_operators]


def _simulate_operator(win=None):
    win = win or window()
    for op in win.modal_operators:
        if op.bl_idname.startswith("ACTIVE_MOTION_OT_simulate"):
            return op
    return None


def geometry():
    """Window, areas and regions in Blender's window coordinates (origin bottom left), and the UI scale."""
    win = window()
    prefs = bpy.context.preferences
    area, main, ui, space = view3d(win)
    out = {
        "window": rect(win),
        "ui_scale": prefs.system.ui_scale,
        "pixel_size": prefs.system.pixel_size,
        "widget_unit": round(18 * prefs.system.ui_scale) + 2 * prefs.system.pixel_size,
        "areas": [dict(rect(a), type=a.type, regions=[dict(rect(r), type=r.type, alignment=r.alignment)
                                                     for r in a.regions if r.width > 1 and r.height > 1])
                  for a in win.screen.areas],
        "view3d": None,
    }
    if area is not None:
        out["view3d"] = {
            "area": rect(area), "window_region": rect(main) if main else None,
            "sidebar_shown": bool(space.show_region_ui),
            "sidebar": dict(rect(ui), alignment=ui.alignment,
                            active_panel_category=ui.active_panel_category) if ui else None,
        }
    return out


def state():
    win = window()
    op = _simulate_operator(win)
    _, _, ui, _ = view3d(win)
    out = {
        "time": time.time(),
        "running": running_operators(win),
        "simulating": op is not None,
        "status_text": STATUS["last"],
        "active_panel_category": ui.active_panel_category if ui else None,
        "is_dirty": bpy.data.is_dirty,
        "filepath": bpy.data.filepath,
        "operators_done": _operators_done(),
        "draws": dict(DRAWS),
    }
    if op is not None:
        runner = getattr(op, "runner", None)
        out["operator"] = {"idname": op.bl_idname, "fraction": getattr(runner, "fraction", None),
                           "done": getattr(runner, "done", None)}
    return out


def _operators_done():
    """How many operators the window manager keeps in its history (Edit > Undo History's source)."""
    try:
        return len(bpy.context.window_manager.operators)
    except Exception:  # noqa: BLE001 - a report, never a failure of its own
        return None


# ---------------------------------------------------------------- the scene, as JSON

def _round(values, nd=5):
    return [round(float(v), nd) for v in values]


def _fcurves(action):
    """Every F-curve of an action: `action.fcurves` (4.2/4.3) or the channelbags of its layers (4.4+)."""
    if hasattr(action, "layers") and len(action.layers):
        for layer in action.layers:
            for strip in layer.strips:
                for bag in getattr(strip, "channelbags", []):
                    yield from bag.fcurves
        return
    yield from getattr(action, "fcurves", [])


def action_summary(action):
    curves = list(_fcurves(action))
    digest = hashlib.sha1()
    keys = 0
    first = last = None
    for fc in sorted(curves, key=lambda c: (c.data_path, c.array_index)):
        n = len(fc.keyframe_points)
        keys += n
        co = [0.0] * (2 * n)
        fc.keyframe_points.foreach_get("co", co)
        digest.update(f"{fc.data_path}[{fc.array_index}]".encode())
        digest.update(json.dumps(_round(co, 4)).encode())
        if n:
            first = co[0] if first is None else min(first, co[0])
            last = co[-2] if last is None else max(last, co[-2])
    return {"fcurves": len(curves), "keyframes": keys, "frame_range": [first, last],
            "digest": digest.hexdigest(), "users": action.users}


def scene_dump():
    """Objects, actions, frame range and the Active Motion settings of the current scene."""
    scene = bpy.context.scene
    objects = {}
    for ob in bpy.data.objects:
        ad = ob.animation_data
        objects[ob.name] = {
            "type": ob.type,
            "data": ob.data.name if ob.data else None,
            "parent": ob.parent.name if ob.parent else None,
            "parent_bone": ob.parent_bone or None,
            "collections": sorted(c.name for c in ob.users_collection),
            "in_scene": ob.name in scene.objects,
            "matrix_world": [_round(row, 4) for row in ob.matrix_world],
            "action": ad.action.name if ad and ad.action else None,
            "bones": len(ob.data.bones) if ob.type == "ARMATURE" else None,
            "active_motion": ob.get("active_motion"),
        }
    settings = {}
    am = getattr(scene, "active_motion", None)
    if am is not None:
        for prop in am.bl_rna.properties:
            if prop.type != "POINTER" or prop.identifier == "rna_type":
                continue
            task, group = prop.identifier, getattr(am, prop.identifier)
            settings[task] = {k: _plain(getattr(group, k)) for k in group.bl_rna.properties.keys()
                              if k not in ("rna_type", "name")}
    return {
        "scene": scene.name,
        "frame_start": scene.frame_start, "frame_end": scene.frame_end,
        "fps": scene.render.fps / scene.render.fps_base,
        "objects": objects,
        "actions": {a.name: action_summary(a) for a in bpy.data.actions},
        "collections": sorted(c.name for c in bpy.data.collections),
        "settings": settings,
    }


def _plain(value):
    if isinstance(value, float):
        return round(value, 6)
    if isinstance(value, (int, str, bool)) or value is None:
        return value
    return str(value)


def pose_sample(frames):
    """World head positions of every bone of every armature at `frames` (the animation, as evaluated)."""
    scene = bpy.context.scene
    keep = scene.frame_current
    out = {}
    for f in frames:
        scene.frame_set(f)
        for ob in scene.objects:
            if ob.type == "ARMATURE":
                for pb in ob.pose.bones:
                    out[f"{f}:{ob.name}:{pb.name}"] = _round(ob.matrix_world @ pb.head, 4)
    scene.frame_set(keep)
    return out


# ---------------------------------------------------------------- commands

def cmd_hello(args):
    return {"version": bpy.app.version_string, "python": sys.version.split()[0],
            "background": bpy.app.background, "filepath": bpy.data.filepath,
            "addons": sorted(bpy.context.preferences.addons.keys())}


def cmd_geometry(args):
    return geometry()


def cmd_state(args):
    return state()


def cmd_status_history(args):
    return {"history": STATUS["history"]}


def cmd_open_sidebar(args):
    """View > Sidebar (N): show the 3D viewport's sidebar (the reply comes once it has a size)."""
    area, _, _, space = view3d()
    space.show_region_ui = True
    area.tag_redraw()
    return {"sidebar_shown": space.show_region_ui}


def cmd_dump(args):
    out = scene_dump()
    if args.get("poses"):
        out["poses"] = pose_sample(args["poses"])
    if args.get("path"):
        write_json(args["path"], out)
    return out


def cmd_set(args):
    """Set Active Motion settings as a user typing in the fields would, with one undo step for them."""
    group = getattr(bpy.context.scene.active_motion, args["task"])
    for key, value in args["values"].items():
        setattr(group, key, value)
    bpy.ops.ed.undo_push(message="Active Motion settings")
    return {k: _plain(getattr(group, k)) for k in args["values"]}


def cmd_frame(args):
    """For a screenshot of the bake: go to a frame ("peak": the frame of the widest swing), hide what the
    bake did not make (the startup cube, camera and light; the eye icon, nothing deleted), and frame the
    baked objects from the front and a little above (View > Frame Selected), then deselect them."""
    scene = bpy.context.scene
    baked = [ob for ob in scene.objects if any(c.name.startswith("Active Motion") for c in ob.users_collection)]
    frame = args["frame"]
    if frame == "peak":
        frame = _widest_frame(scene, [ob for ob in baked if ob.type == "ARMATURE"])
    scene.frame_set(frame)
    area, main, _, space = view3d()
    space.shading.type = args.get("shading", space.shading.type)
    if baked:
        for ob in scene.objects:
            if ob not in baked:
                ob.hide_set(True)
        with bpy.context.temp_override(window=window(), area=area, region=main):
            bpy.ops.object.select_all(action="DESELECT")
            for ob in baked:
                ob.select_set(True)
            space.region_3d.view_perspective = "PERSP"
            space.region_3d.view_rotation = Euler((math.radians(78), 0.0, math.radians(20))).to_quaternion()
            bpy.ops.view3d.view_selected()
            bpy.ops.object.select_all(action="DESELECT")
    area.tag_redraw()
    return {"frame": scene.frame_current, "objects": [ob.name for ob in baked]}


def _widest_frame(scene, rigs):
    """The frame where the rigs' root bone is farthest from its mean position (the swing's highest point)."""
    if not rigs:
        return scene.frame_start
    rig = rigs[0]
    root = next(pb for pb in rig.pose.bones if pb.parent is None)
    frames = list(range(scene.frame_start, scene.frame_end + 1, 2))
    xs = []
    for f in frames:
        scene.frame_set(f)
        xs.append((rig.matrix_world @ root.head).x)
    mean = sum(xs) / len(xs)
    return max(zip(frames, xs), key=lambda fx: abs(fx[1] - mean))[0]


def cmd_save(args):
    """File > Save As, to args["path"]."""
    bpy.ops.wm.save_as_mainfile(filepath=args["path"])
    return {"filepath": bpy.data.filepath, "is_dirty": bpy.data.is_dirty}


def cmd_under_pointer(args):
    """What the sidebar has under the pointer: the hovered field's property, or the hovered button's
    Python command (Blender's own "Copy Python Command" of the hovered button, read back from the
    clipboard). Hovering changes nothing; this is how the pilot finds a button before clicking it."""
    area, _, ui, _ = view3d()
    wm = bpy.context.window_manager
    out = {"property": None, "command": None}
    with bpy.context.temp_override(window=window(), area=area, region=ui):
        prop = bpy.context.property
        if prop:
            owner, path, index = prop
            out["property"] = {"owner": owner.name, "path": path, "index": index}
        wm.clipboard = ""
        try:
            bpy.ops.ui.copy_python_command_button()
            out["command"] = wm.clipboard or None
        except RuntimeError:  # its poll fails: no operator button under the pointer
            pass
    return out


def cmd_quit(args):
    """File > Quit, right after this reply is written (no confirmation: the pilot has checked what it needs)."""
    bpy.app.timers.register(lambda: bpy.ops.wm.quit_blender() and None, first_interval=0.2)
    return {"quitting": True, "is_dirty": bpy.data.is_dirty}


def cmd_sidebar_view(args):
    """The sidebar's scroll position: the view's y at the region's top and bottom edges (0 at the top of the
    panels, negative below: scrolling down makes both smaller)."""
    _, _, ui, _ = view3d()
    top = ui.view2d.region_to_view(0, ui.height - 1)[1]
    bottom = ui.view2d.region_to_view(0, 0)[1]
    return {"top": top, "bottom": bottom, "height": ui.height}


def cmd_redraw(args):
    """Tag every area for redrawing; the reply has the viewport's draw count from before the tagging."""
    count = DRAWS["WINDOW"]
    for area in window().screen.areas:
        area.tag_redraw()
    return {"draws": count}


COMMANDS = {name[4:]: fn for name, fn in globals().items() if name.startswith("cmd_")}


# ---------------------------------------------------------------- the loop

class Loop:
    def __init__(self, io):
        self.io = io
        self.done = set()
        self.started = time.time()
        os.makedirs(io, exist_ok=True)

    def tick(self):
        try:
            names = sorted(n for n in os.listdir(self.io) if n.startswith("cmd-") and n.endswith(".json"))
        except FileNotFoundError:
            return POLL_S
        for name in names:
            if name in self.done:
                continue
            self.done.add(name)
            reply = os.path.join(self.io, "reply-" + name[4:])
            try:
                with open(os.path.join(self.io, name)) as f:
                    request = json.load(f)
                result = COMMANDS[request["op"]](request.get("args", {}))
                write_json(reply, {"ok": True, "op": request["op"], "result": result, "time": time.time()})
            except Exception as e:  # noqa: BLE001 - every failure goes back to the pilot, with its traceback
                write_json(reply, {"ok": False, "error": f"{type(e).__name__}: {e}",
                                   "traceback": traceback.format_exc()})
        return POLL_S


def _start():
    if "--hide-splash" in ARGS:  # Preferences > Interface > Splash Screen: off (this user config only)
        bpy.context.preferences.view.show_splash = False
    loop = Loop(IO)
    write_json(os.path.join(IO, "driver-started.json"), {"time": time.time(), "pid": os.getpid()})
    bpy.app.timers.register(loop.tick, first_interval=POLL_S, persistent=True)


_start()
