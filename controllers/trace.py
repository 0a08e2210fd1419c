"""The trace of the contract: preallocated arrays filled at the trace rate, written once at the end.

Samples fall on physics steps exactly (the trace rate divides the physics rate), so `xpos` recomputes from
`qpos` to round-off. Frames for a bake are sampled separately, at the frame times, by blending the two
physics steps around each frame time (see `FrameSampler`).
"""
import json
import os
import tempfile
import zipfile

import mujoco
import numpy as np


def body_names(model):
    return [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, i) for i in range(model.nbody)]


def names(model, kind, count):
    return [mujoco.mj_id2name(model, kind, i) for i in range(count)]


STATE = mujoco.mjtState.mjSTATE_QPOS | mujoco.mjtState.mjSTATE_QVEL | mujoco.mjtState.mjSTATE_CTRL


class TraceRecorder:
    def __init__(self, model, data, steps, signal_shapes, machines):
        n = len(steps)
        self.model, self.data, self.steps = model, data, np.asarray(steps)
        self.t = self.steps * model.opt.timestep
        # qpos, qvel and ctrl are copied by one mj_getState call into one row (cheaper than three copies)
        size = mujoco.mj_stateSize(model, STATE)
        self.state = np.empty((n, size))
        nq, nv = model.nq, model.nv
        self.qpos, self.qvel, self.ctrl = self.state[:, :nq], self.state[:, nq:nq + nv], self.state[:, nq + nv:]
        self.act_force = np.empty((n, model.nu))
        self.sensordata = np.empty((n, model.nsensordata)) if model.nsensordata else None
        self.xpos = np.empty((n, model.nbody, 3))
        self.xquat = np.empty((n, model.nbody, 4))
        self.signals = {name: np.empty((n, *shape)) for name, shape in signal_shapes.items()}
        self.derive = None   # optional: controller.derive(arrays) -> signals computed after the run
        self.machines = machines
        self.states = {m.name: np.empty(n, dtype=np.int32) for m in machines}
        self.count = 0
        # views of MjData's arrays, made once (each `d.<field>` read builds a new numpy wrapper; MjData never
        # reallocates), and each machine beside its column
        self._force, self._xpos, self._xquat = data.actuator_force, data.xpos, data.xquat
        self._sensors = data.sensordata if model.nsensordata else None
        self._machine_columns = [(m, self.states[m.name]) for m in machines]

    def sample(self, signals):
        i = self.count
        mujoco.mj_getState(self.model, self.data, self.state[i], STATE)
        self.act_force[i] = self._force
        self.xpos[i] = self._xpos
        self.xquat[i] = self._xquat
        if self._sensors is not None:
            self.sensordata[i] = self._sensors
        if self.signals:   # signals a controller derives after the run are not read here
            for name, value in signals().items():
                self.signals[name][i] = value
        for m, column in self._machine_columns:
            column[i] = m.index
        self.count += 1

    def arrays(self):
        out = {"t": self.t, "qpos": self.qpos, "qvel": self.qvel, "act_force": self.act_force,
               "xpos": self.xpos, "xquat": self.xquat}
        out.update({f"state_{k}": v for k, v in self.states.items()})
        out.update(self.signals)
        out = {k: v[: self.count] for k, v in out.items()}
        if self.derive is not None:
            extra = {"ctrl": self.ctrl[: self.count]}
            if self.sensordata is not None:
                extra["sensordata"] = self.sensordata[: self.count]
            out.update(self.derive(dict(out, **extra)))
        return out


class FrameSampler:
    """Body frames at arbitrary times, blended between the physics steps around each time.

    Positions are interpolated linearly and orientations by normalised linear interpolation of the
    quaternions (after aligning their signs), which is the same as slerp to well under a degree here.
    """

    def __init__(self, model, data, times):
        self.data = data
        dt = model.opt.timestep
        self.times = np.asarray(times, dtype=float)
        self.lo = np.floor(self.times / dt + 1e-9).astype(np.int64)
        self.w = self.times / dt - self.lo
        n = len(self.times)
        self.xpos = np.empty((n, model.nbody, 3))
        self.xquat = np.empty((n, model.nbody, 4))
        self._lo_pos = np.empty((model.nbody, 3))
        self._lo_quat = np.empty((model.nbody, 4))
        self.count = 0

    def steps(self):
        """The physics steps this sampler needs to see: each frame's lower step, and the next one."""
        return np.unique(np.concatenate([self.lo, self.lo + 1]))

    def at_step(self, step):
        while self.count < len(self.times):
            i = self.count
            if step == self.lo[i]:
                self._lo_pos[:] = self.data.xpos
                self._lo_quat[:] = self.data.xquat
                if self.w[i] < 1e-9:
                    self._blend(i, 0.0)
                    continue
                return
            if step == self.lo[i] + 1:
                self._blend(i, self.w[i])
                continue
            return

    def _blend(self, i, w):
        d = self.data
        self.xpos[i] = (1 - w) * self._lo_pos + w * d.xpos
        q1 = d.xquat.copy()
        flip = np.sum(q1 * self._lo_quat, axis=1) < 0
        q1[flip] *= -1
        q = (1 - w) * self._lo_quat + w * q1
        self.xquat[i] = q / np.linalg.norm(q, axis=1, keepdims=True)
        self.count += 1


def check_writable(path, option):
    """Raise InputError unless `path` can be written (its folder exists and is writable)."""
    from .errors import InputError

    folder = os.path.dirname(os.path.abspath(path)) or "."
    if os.path.isdir(path):
        raise InputError(option, path, "a file path is needed, and this is a folder")
    if not os.path.isdir(folder):
        raise InputError(option, path, f"the folder {folder} does not exist")
    if not os.access(folder, os.W_OK) or (os.path.exists(path) and not os.access(path, os.W_OK)):
        raise InputError(option, path, "the path is not writable")


def write_npz(path, arrays):
    """Write `arrays` as an .npz (what numpy's savez writes) to `path`, atomically and reproducibly.

    numpy's own savez stamps each member with the current time; here every member gets a fixed date, so
    the same trace gives the same bytes. A reader never sees a partial file (write, then rename).
    """
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(suffix=".npz", dir=folder)
    try:
        with os.fdopen(fd, "wb") as fh, zipfile.ZipFile(fh, "w", zipfile.ZIP_STORED) as zf:
            for key in sorted(arrays):
                info = zipfile.ZipInfo(f"{key}.npy", date_time=(1980, 1, 1, 0, 0, 0))
                with zf.open(info, "w", force_zip64=True) as member:
                    np.lib.format.write_array(member, np.asanyarray(arrays[key]), allow_pickle=False)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def trace_arrays(result):
    """The contract's arrays for a finished run (see sim.Result)."""
    arrays = result.trace.arrays()
    arrays["meta"] = np.array(json.dumps(result.meta, sort_keys=True))
    arrays["mjcf"] = np.array(result.mjcf)
    arrays["events"] = np.array(json.dumps(result.events))
    return arrays
