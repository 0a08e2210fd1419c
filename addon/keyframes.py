"""Bake data into actions: the one place that knows Blender's two action APIs.

Blender 4.2 keeps F-curves on `action.fcurves`; 4.4 and later keep them in a channelbag of a keyframe
strip, per slot (and 5.0 removes `action.fcurves`). Keys are written in bulk: `keyframe_points.add`, then
`foreach_set` on float32 buffers, then one `update()` per curve.
"""
import bpy
import numpy as np

LINEAR = 1  # index of 'LINEAR' in the keyframe interpolation enum (CONSTANT, LINEAR, BEZIER, ...)


def _slotted():
    return bpy.app.version >= (4, 4, 0)


def new_action(owner, name):
    """A fresh action named `name` assigned to `owner`; returns a function that adds F-curves to it."""
    old = bpy.data.actions.get(name)
    if old is not None:
        bpy.data.actions.remove(old)
    action = bpy.data.actions.new(name)
    action.use_fake_user = False
    owner.animation_data_create()
    if _slotted():
        slot = action.slots.new(id_type="OBJECT", name=owner.name)
        owner.animation_data.action = action
        owner.animation_data.action_slot = slot
        bag = action.layers.new("Layer").strips.new(type="KEYFRAME").channelbag(slot, ensure=True)
        return lambda path, index, group: bag.fcurves.new(path, index=index, group_name=group)
    owner.animation_data.action = action
    return lambda path, index, group: action.fcurves.new(path, index=index, action_group=group)


def write_curve(add_curve, path, index, group, frames, values):
    """One F-curve of len(frames) linear keys, written in bulk."""
    fc = add_curve(path, index, group)
    n = len(frames)
    fc.keyframe_points.add(n)
    co = np.empty(2 * n, dtype=np.float32)
    co[0::2] = frames
    co[1::2] = values
    fc.keyframe_points.foreach_set("co", co)
    fc.keyframe_points.foreach_set("interpolation", np.full(n, LINEAR, dtype=np.int32))
    fc.update()
    return fc


def write_transform(add_curve, prefix, group, frames, location, quaternion):
    """Location (N, 3) and rotation_quaternion (N, 4, w first) channels under `prefix`."""
    for i in range(3):
        write_curve(add_curve, prefix + "location", i, group, frames, location[:, i])
    for i in range(4):
        write_curve(add_curve, prefix + "rotation_quaternion", i, group, frames, quaternion[:, i])


def continuous(quats):
    """Flip quaternion signs so neighbouring keys never jump to the other hemisphere."""
    q = np.array(quats, dtype=float)
    dots = np.einsum("ij,ij->i", q[1:], q[:-1])
    signs = np.concatenate([[1.0], np.cumprod(np.where(dots < 0, -1.0, 1.0))])
    return q * signs[:, None]
