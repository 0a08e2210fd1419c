"""The runner: MuJoCo steps in chunks between the moments Python must act.

Python acts only at control ticks (every `control_dt`, an exact multiple of the physics step), at trace
samples and around frame times; MuJoCo's own actuators carry the servo arithmetic in between. Any MuJoCo
warning, and any non-finite state, is raised as a SimulationError. The seed is given to the task when it
builds its scenario, so the same inputs and seed give the same trace, bit for bit.
"""
from dataclasses import dataclass, field

import mujoco
import numpy as np

from . import __version__
from .errors import InputError, SimulationError
from .trace import FrameSampler, TraceRecorder, body_names, names

CONTROL, TRACE, FRAME = 1, 2, 4
SAMPLE = TRACE | FRAME
#: events between looks at MuJoCo's warning counters (they only grow, so a warning is never missed, only
#: reported up to this many events late; a diverged state is reset by MuJoCo itself meanwhile)
WARNING_EVERY = 8


@dataclass
class Scenario:
    """What a task builds: the compiled model, its controller, and the resolved parameters."""
    task: str
    params: dict
    spec: object
    model: object
    data: object
    controller: object
    control_dt: float
    seconds: float
    seed: int
    rig: object = None
    extra_meta: dict = field(default_factory=dict)


@dataclass
class Result:
    meta: dict
    mjcf: str
    trace: TraceRecorder
    frames: FrameSampler
    events: list
    scenario: Scenario
    body_parents: list = None


def steps_per(period, dt, what):
    n = period / dt
    k = int(round(n))
    if k < 1 or abs(n - k) > 1e-6 * max(1, k):
        raise InputError(what, period, f"must be an exact multiple of the physics step {dt:g} s")
    return k


def check_trace_rate(rate, dt):
    physics_rate = 1.0 / dt
    if not (np.isfinite(rate) and rate > 0):
        raise InputError("--trace-rate", rate, "must be a positive number of samples per second")
    k = physics_rate / rate
    if abs(k - round(k)) > 1e-6 or round(k) < 1:
        good = [r for r in (10, 20, 25, 50, 100, 125, 200, 250, 500, 1000) if (physics_rate / r).is_integer()]
        raise InputError("--trace-rate", rate, f"must divide the physics rate {physics_rate:g} Hz, e.g. {good}")
    return int(round(k))


WARNINGS = [w for w in mujoco.mjtWarning.__members__.values() if w != mujoco.mjtWarning.mjNWARNING]


class Runner:
    def __init__(self, scenario, trace_rate=200.0, frame_times=()):
        self.scn = scenario
        m, d = scenario.model, scenario.data
        dt = m.opt.timestep
        self.total = int(round(scenario.seconds / dt))
        k_ctrl = steps_per(scenario.control_dt, dt, "control step")
        k_trace = check_trace_rate(trace_rate, dt)
        self.rate = 1.0 / (k_trace * dt)
        trace_steps = np.arange(0, self.total + 1, k_trace)
        ctrl = scenario.controller
        live = {k: v for k, v in ctrl.signal_shapes.items() if k not in getattr(ctrl, "derived_signals", ())}
        self.trace = TraceRecorder(m, d, trace_steps, live, ctrl.machines)
        self.trace.derive = getattr(ctrl, "derive", None)
        frame_times = np.asarray([t for t in frame_times if t <= self.total * dt + 1e-9], dtype=float)
        self.frames = FrameSampler(m, d, frame_times)
        self._schedule(np.arange(0, self.total, k_ctrl), trace_steps, self.frames.steps())
        self.step = 0
        self.cursor = 0
        self._warnings = d.warning

    def _schedule(self, ctrl_steps, trace_steps, frame_steps):
        frame_steps = frame_steps[frame_steps <= self.total]
        steps = np.unique(np.concatenate([ctrl_steps, trace_steps, frame_steps]))
        flags = np.zeros(len(steps), dtype=np.int8)
        flags[np.isin(steps, ctrl_steps)] |= CONTROL
        flags[np.isin(steps, trace_steps)] |= TRACE
        flags[np.isin(steps, frame_steps)] |= FRAME
        self.event_steps, self.event_flags = steps.tolist(), flags.tolist()

    @property
    def done(self):
        return self.cursor >= len(self.event_steps)

    @property
    def fraction(self):
        return self.step / max(1, self.total)

    def advance(self, events=None):
        """Run up to `events` more events (all when None); return the fraction of the clip done.

        The loop is the per-step cost Python adds to MuJoCo's, so it binds what it calls to locals once.
        """
        m, d, ctrl = self.scn.model, self.scn.data, self.scn.controller
        steps, flags = self.event_steps, self.event_flags
        stop = len(steps) if events is None else min(len(steps), self.cursor + events)
        dt, step, cursor = m.opt.timestep, self.step, self.cursor
        mj_step, kinematics = mujoco.mj_step, mujoco.mj_kinematics
        sample, at_frame, control, signals = self.trace.sample, self.frames.at_step, ctrl.control, ctrl.signals
        try:
            while cursor < stop:
                target, flag = steps[cursor], flags[cursor]
                if target > step:
                    mj_step(m, d, target - step)
                    step = target
                    if cursor % WARNING_EVERY == 0 or cursor == stop - 1:
                        self._check_warnings()
                if flag & (SAMPLE | CONTROL):
                    # after mj_step, xpos (and site_xpos) still hold the previous step's frames: bring them
                    # to the state for the samples and for the controller, so what a controller reads
                    # never depends on how often the run is recorded (--trace-rate, --fps)
                    kinematics(m, d)
                if flag & SAMPLE:
                    if flag & TRACE:
                        sample(signals)
                    if flag & FRAME:
                        at_frame(target)
                if flag & CONTROL:
                    control(target * dt)
                cursor += 1
        finally:
            self.step, self.cursor = step, cursor
        return self.fraction

    def _check_warnings(self):
        """MuJoCo counts its warnings (bad qpos/qvel/qacc, full constraint buffers...); any is an error.

        MuJoCo's own checks find non-finite positions, velocities and accelerations every step (and
        reset the state), so a diverging simulation always arrives here as a warning.
        """
        counts = self._warnings.number
        if counts.any():
            kind = WARNINGS[int(counts.argmax())]
            raise SimulationError(f"MuJoCo warning {kind.name} at t={self.scn.data.time:.4f}s "
                                  f"(info {self._warnings[kind].lastinfo}): the simulation is unstable")

    def run(self, progress=None, every=0.02):
        """Run to the end, calling `progress(fraction)` every `every` of the clip."""
        chunk = max(1, int(len(self.event_steps) * every))
        while not self.done:
            f = self.advance(chunk)
            if progress:
                progress(f)
        return self.result()

    def result(self):
        n = self.trace.count
        if not all(np.isfinite(a[:n]).all() for a in (self.trace.qpos, self.trace.qvel)):
            raise SimulationError("the simulation produced a non-finite state")
        scn, m = self.scn, self.scn.model
        ctrl = scn.controller
        meta = {
            "task": scn.task, "version": __version__, "seed": scn.seed, "params": scn.params,
            "timestep": m.opt.timestep, "control_rate": 1.0 / scn.control_dt, "rate": self.rate,
            "bodies": body_names(m), "joints": names(m, mujoco.mjtObj.mjOBJ_JOINT, m.njnt),
            "actuators": names(m, mujoco.mjtObj.mjOBJ_ACTUATOR, m.nu),
            "signals": sorted(ctrl.signal_shapes), "states": {mc.name: mc.names for mc in ctrl.machines},
        }
        meta.update(scn.extra_meta)
        parents = [int(p) for p in m.body_parentid]
        return Result(meta, scn.spec.to_xml(), self.trace, self.frames, list(ctrl.events), scn, parents)


def simulate(scenario, trace_rate=200.0, frame_times=(), progress=None):
    return Runner(scenario, trace_rate, frame_times).run(progress)
