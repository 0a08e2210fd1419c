"""Pumping a swing (the paper's figures 2 to 5): settings, scenario, and the initial pose."""
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from .. import bodies
from ..build import compile_exact
from ..errors import InputError
from ..kinematics import close_loop
from ..sim import Scenario
from . import schedule as sched
from .common import check_range, check_seconds
from . import swing_model
from .swing_control import POSTURES_DEG, SwingController

COMMANDS = ("pump", "coast")
CONTROL_DT = 0.01


@dataclass(frozen=True)
class Settings:
    seconds: float = None
    schedule: str = "pump:20,coast:10,pump:10"
    start_angle: float = 10.0
    height: float = 1.28
    mass: float = 25.8
    variation: float = 0.0
    seed: int = 0

    def resolved(self):
        """Validated settings with `seconds` filled in (default: the schedule's length)."""
        plan = sched.parse(self.schedule, COMMANDS)
        seconds = self.seconds if self.seconds is not None else sum(s for _, s in plan)
        check_seconds(seconds)
        plan = sched.fitted(plan, seconds)  # recorded as run: cut at the clip's end, or the last one held
        if not (math.isfinite(self.start_angle) and -80 < self.start_angle < 80):
            raise InputError("--start-angle", self.start_angle, "degrees strictly between -80 and 80")
        bodies.check_human(self.height, self.mass)
        check_range("--variation", self.variation, 0, 1, "a number, 0 for none")
        return Settings(seconds, sched.to_text(plan), float(self.start_angle), float(self.height),
                        float(self.mass), float(self.variation), int(self.seed))


OPTIONS = [
    # (flag, field, type, help)
    ("--schedule", "schedule", str, 'pump and coast commands with durations in seconds, e.g. "pump:20,coast:10"'),
    ("--start-angle", "start_angle", float, "initial swing angle in degrees, -80 < A < 80 (released from rest)"),
    ("--height", "height", float, "the child's height in metres (default 1.28, an 8-year-old)"),
    ("--mass", "mass", float, "the child's mass in kg (default 25.8)"),
    ("--variation", "variation", float, "0..1: seeded variation of the postures from one pump to the next"),
]


def scenario(settings):
    s = settings.resolved()
    human = bodies.child(s.height, s.mass)
    spec, rig, _ = swing_model.build(human)
    model = compile_exact(spec)
    data = mujoco.MjData(model)
    postures = solve_postures(model)
    ctrl = SwingController(model, data, sched.parse(s.schedule, COMMANDS), postures,
                           np.random.default_rng(s.seed), s.variation, CONTROL_DT)
    law = "pull_in" if s.start_angle > 0 else "lean_back"  # released in the pose of its first state
    pose(model, data, postures[law], math.radians(s.start_angle))
    ctrl.start(s.start_angle)
    params = {"seconds": s.seconds, "schedule": s.schedule, "start_angle": s.start_angle, "height": s.height,
              "mass": s.mass, "variation": s.variation}
    return Scenario("swing", params, spec, model, data, ctrl, CONTROL_DT, s.seconds, s.seed, rig)


def solve_postures(model):
    """Set points in radians; the shoulder's is solved so each posture's hands reach the rope."""
    data = mujoco.MjData(model)
    out = {}
    for law, deg in POSTURES_DEG.items():
        target = {k: math.radians(v) for k, v in deg.items()}
        pose(model, data, target, 0.0)
        out[law] = dict(target, shoulder=float(data.joint("shoulder").qpos[0]))
    return out


def pose(model, data, joints, swing_angle):
    """Put the child in `joints` on the swing at `swing_angle`, hands on the rope, at rest."""
    mujoco.mj_resetData(model, data)
    for name, value in joints.items():
        data.joint(name).qpos[0] = value
    data.joint("seat_pivot").qpos[0] = -0.3
    data.joint("shoulder").qpos[0] = 1.5
    gap = close_loop(model, data, "palm", "rope_grip", ["seat_pivot", "shoulder"])
    if gap > 1e-3:
        raise InputError("--height", round(model.body("torso").pos[2] / bodies.GEOMETRY["pelvis"][0], 2),
                         f"a child whose hands reach the swing's rope in every posture (they miss it by "
                         f"{gap * 1000:.0f} mm)")
    data.joint("swing_pivot").qpos[0] = swing_angle
    data.ctrl[:] = [data.joint(model.actuator(i).name).qpos[0] for i in range(model.nu)]
    mujoco.mj_forward(model, data)
