"""Bake a finished simulation into the scene: rigs, props, actions, frame range, settings.

The frames come from the runner's frame sampler (the simulation sampled at the frame times, blended
between physics steps). Bones get local channels computed from the bodies' world frames; props get world
channels. Every bake replaces the task's earlier bake.
"""
import json
import os
import tempfile

import bpy
import numpy as np

from ..controllers import __version__
from . import keyframes, poses, rig as rigs, stage


def matrices_to_channels(mats):
    """(location (N, 3), continuous quaternions (N, 4)) of 4x4 matrices."""
    return mats[:, :3, 3].copy(), keyframes.continuous(poses.mat_to_quat(mats[:, :3, :3]))


class Plan:
    """What a bake needs from a result: every baked body's world frames at the frames, and the tree."""

    def __init__(self, result, frame_start):
        scn = result.scenario
        self.result, self.rig, self.task = result, scn.rig, scn.task
        names = result.meta["bodies"]
        baked = set(self.rig.props).union(*self.rig.characters.values())
        n = result.frames.count
        self.world = {b: poses.matrices(result.frames.xpos[:n, i], result.frames.xquat[:n, i])
                      for i, b in enumerate(names) if b in baked}
        self.parents = {b: names[result.body_parents[i]] for i, b in enumerate(names)}
        self.frames = np.arange(result.frames.count, dtype=float) + frame_start
        self.arrays = result.trace.arrays()


def bake_result(result, fps, scene=None):
    """Write `result` (sim.Result with frames) into `scene`; returns the created objects by name."""
    scene = scene or bpy.context.scene
    plan = Plan(result, 1)
    coll = rigs.collection_for(plan.task, scene)
    rigs.clear(coll)
    made = build_objects(coll, plan)
    write_actions(made, plan)
    _scene_settings(scene, result, fps)
    stage.ensure(scene, plan.task)
    return made


def build_objects(coll, plan):
    """Armatures (rest pose: the first frame) and prop objects, empty of animation."""
    rig, made = plan.rig, {}
    for name, bones in rig.characters.items():
        rest = {b: plan.world[b][0] for b in bones}
        ob = rigs.build_armature(coll, name, rig, bones, plan.parents, rest)
        meta = plan.result.meta
        ob["active_motion"] = json.dumps({"task": meta["task"], "params": meta["params"], "seed": meta["seed"],
                                          "version": __version__}, sort_keys=True)
        made[name] = ob
    for body in rig.props:
        made[body] = rigs.build_prop(coll, rig, body)
    return made


def write_actions(made, plan):
    """One named action per rig and per prop, every channel written in bulk."""
    rig = plan.rig
    for name, bones in rig.characters.items():
        add = keyframes.new_action(made[name], f"AM {name}")
        for b, local in bone_channels(plan, bones):
            keyframes.write_transform(add, f'pose.bones["{b}"].', b, plan.frames, *matrices_to_channels(local))
        _set_point_curves(made[name], add, rig, name, plan.frames, plan.result.frames.times, plan.arrays)
    for body in rig.props:
        add = keyframes.new_action(made[body], f"AM {body}")
        keyframes.write_transform(add, "", body, plan.frames, *matrices_to_channels(plan.world[body]))


def bone_channels(plan, bones):
    """(bone, local 4x4 per frame): each bone's pose relative to its rest and its parent's pose."""
    rig, world = plan.rig, plan.world
    offset = {b: np.eye(4) for b in bones}
    for b in bones:
        offset[b][:3, :3] = rigs.bone_offset(rig, b)
    posed = {b: world[b] @ offset[b] for b in bones}
    rest = {b: posed[b][0] for b in bones}
    for b in bones:
        p = plan.parents.get(b)
        if p in bones:
            yield b, poses.rigid_inverse(rest[b]) @ rest[p] @ poses.rigid_inverse(posed[p]) @ posed[b]
        else:
            yield b, poses.rigid_inverse(rest[b]) @ posed[b]


def _set_point_curves(ob, add, rig, character, frames, times, arrays):
    """Desired and actual joint angles (degrees) as custom-property curves, for the Graph Editor."""
    for prop, (who, signal) in rig.curves.items():
        if who != character or signal not in arrays:
            continue
        values = np.degrees(np.interp(times, arrays["t"], arrays[signal]))
        ob[prop] = float(values[0])
        keyframes.write_curve(add, f'["{prop}"]', 0, "Set points", frames, values)


def _scene_settings(scene, result, fps):
    scene.frame_start = 1
    scene.frame_end = max(2, result.frames.count)
    whole = int(round(fps))
    if abs(whole - fps) < 1e-9:
        scene.render.fps, scene.render.fps_base = whole, 1.0
    else:
        scene.render.fps = int(np.ceil(fps))
        scene.render.fps_base = scene.render.fps / fps
    scene.frame_set(scene.frame_start)


def bake_to_file(result, path, fps, start_from=None):
    """Bake into a fresh scene (or the .blend `start_from`) and save to `path`, atomically."""
    if start_from:
        bpy.ops.wm.open_mainfile(filepath=start_from)
    else:
        # an empty factory scene; unlike read_factory_settings this keeps the preferences and add-ons
        # (inside `blender -c` this very extension is one of them)
        bpy.ops.wm.read_homefile(use_empty=True, use_factory_startup=True)
    bake_result(result, fps, bpy.context.scene)
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(suffix=".blend", dir=folder)
    os.close(fd)
    try:
        bpy.ops.wm.save_as_mainfile(filepath=tmp, compress=True, copy=True)
        os.replace(tmp, path)
    finally:
        for leftover in (tmp, tmp + "1"):
            if os.path.exists(leftover):
                os.unlink(leftover)
