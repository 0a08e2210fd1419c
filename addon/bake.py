"""Bake a finished simulation into the scene: rigs, props, actions, frame range, settings.

The frames come from the runner's frame sampler (the simulation sampled at the frame times, blended
between physics steps). Bones get local channels computed from the bodies' world frames; props get world
channels. Every bake replaces the task's earlier bake.
"""
import json
import os
import tempfile

import bpy
import mujoco
import numpy as np

from ..controllers import __version__
from . import keyframes, rig as rigs, stage


def frames_to_matrices(xpos, xquat):
    """(N, 4, 4) world matrices from positions (N, 3) and MuJoCo quaternions (N, 4)."""
    n = len(xpos)
    out = np.zeros((n, 4, 4))
    flat = np.zeros(9)
    for i in range(n):
        mujoco.mju_quat2Mat(flat, xquat[i])
        out[i, :3, :3] = flat.reshape(3, 3)
    out[:, :3, 3] = xpos
    out[:, 3, 3] = 1.0
    return out


def matrices_to_channels(mats):
    """(location (N, 3), continuous quaternions (N, 4)) of 4x4 matrices."""
    quats = np.zeros((len(mats), 4))
    for i, m in enumerate(mats):
        mujoco.mju_mat2Quat(quats[i], np.ascontiguousarray(m[:3, :3]).reshape(9))
    return mats[:, :3, 3].copy(), keyframes.continuous(quats)


def bake_result(result, fps, scene=None):
    """Write `result` (sim.Result with frames) into `scene`; returns the created objects by name."""
    scene = scene or bpy.context.scene
    scn, model = result.scenario, result.scenario.model
    rig = scn.rig
    coll = rigs.collection_for(scn.task, scene)
    rigs.clear(coll)
    body_id = {mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, i): i for i in range(model.nbody)}
    frames = np.arange(result.frames.count, dtype=float) + scene.frame_start
    world = {b: frames_to_matrices(result.frames.xpos[:, i], result.frames.xquat[:, i])
             for b, i in body_id.items() if b in rig.props or any(b in v for v in rig.characters.values())}
    parents = {b: mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, model.body_parentid[i])
               for b, i in body_id.items()}
    made = {}
    for name, bones in rig.characters.items():
        made[name] = _bake_character(coll, name, rig, bones, parents, world, frames, result)
    for body in rig.props:
        ob = rigs.build_prop(coll, rig, body)
        loc, quat = matrices_to_channels(world[body])
        keyframes.write_transform(keyframes.new_action(ob, f"AM {body}"), "", body, frames, loc, quat)
        made[body] = ob
    _scene_settings(scene, result, fps)
    stage.ensure(scene, scn.task)
    return made


def _bake_character(coll, name, rig, bones, parents, world, frames, result):
    rest = {b: world[b][0] for b in bones}
    ob = rigs.build_armature(coll, name, rig, bones, parents, rest)
    add = keyframes.new_action(ob, f"AM {name}")
    rest_bone = {b: rigs.rest_bone(rig, b, rest) for b in bones}
    for b in bones:
        posed = world[b].copy()
        posed[:, :3, :3] = posed[:, :3, :3] @ rigs.bone_offset(rig, b)
        p = parents.get(b)
        if p in bones:
            parent_posed = world[p].copy()
            parent_posed[:, :3, :3] = parent_posed[:, :3, :3] @ rigs.bone_offset(rig, p)
            local = np.linalg.inv(rest_bone[b]) @ rest_bone[p] @ np.linalg.inv(parent_posed) @ posed
        else:
            local = np.linalg.inv(rest_bone[b]) @ posed
        loc, quat = matrices_to_channels(local)
        keyframes.write_transform(add, f'pose.bones["{b}"].', b, frames, loc, quat)
    _set_point_curves(ob, add, rig, name, frames, result)
    ob["active_motion"] = json.dumps({"task": result.meta["task"], "params": result.meta["params"],
                                      "seed": result.meta["seed"], "version": __version__}, sort_keys=True)
    return ob


def _set_point_curves(ob, add, rig, character, frames, result):
    """Desired and actual joint angles (degrees) as custom-property curves, for the Graph Editor."""
    arrays = result.trace.arrays()
    times = result.frames.times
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
        bpy.ops.wm.read_factory_settings(use_empty=True)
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
