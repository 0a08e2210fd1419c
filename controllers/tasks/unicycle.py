"""Riding a unicycle (the paper's figures 11 and 12): legs push the pedals, to a position or at a speed.

Settings are validated once, here. The commands form a plan of (mode, value, seconds): "x" rides to a
position (metres along the ground from the start), "v" holds a speed (m/s). --target-x and
--target-speed give a one-command plan for the whole clip, --schedule "x=3:8,v=-0.5:8" several in order;
with none of them the rider goes to x = 5 m.
"""
import math
from dataclasses import dataclass

import mujoco

from .. import bodies
from ..build import compile_exact
from ..errors import InputError
from ..sim import Scenario
from .common import check_range, check_seconds
from . import unicycle_model
from .unicycle_control import UnicycleController
from .unicycle_model import leg_ik

CONTROL_DT = 0.02        # 50 Hz: the balance's time constant is about 0.3 s (physics_facts section 6)
DEFAULT_SECONDS = 15.0   # figure 12's clip
DEFAULT_TARGET_X = 5.0
RIDER_TOP_SPEED = 2.5    # m/s: past this (94 rpm at 3 m/s) a knee straightens and a foot leaves its pedal
TARGET_RANGE = 1000.0    # m: a position target within a kilometre of the start
DRIVES = ("legs", "hub")
SCHEDULE_HELP = 'commands mode=value:seconds in order, e.g. "x=5:10,v=1.0:10" (x in m, v in m/s)'


@dataclass(frozen=True)
class Settings:
    seconds: float = None
    target_x: float = None
    target_speed: float = None
    schedule: str = None
    max_speed: float = 1.0
    drive: str = "legs"
    height: float = 1.75
    mass: float = 75.0
    seed: int = 0

    def resolved(self):
        """Validated settings, with `seconds` and a position target filled in when not given."""
        plan = self.plan(self.seconds or DEFAULT_SECONDS)
        seconds = self.seconds
        if seconds is None:
            seconds = sum(p[2] for p in plan) if self.schedule is not None else DEFAULT_SECONDS
        seconds = check_seconds(seconds)
        target_x = self.target_x
        if self.schedule is None and self.target_speed is None and target_x is None:
            target_x = DEFAULT_TARGET_X
        check_range("--max-speed", self.max_speed, 0.05, RIDER_TOP_SPEED, "a speed limit in m/s")
        if self.drive not in DRIVES:
            raise InputError("--drive", self.drive, f"one of {', '.join(DRIVES)}")
        check_rider(self.height, self.mass)
        schedule = None if self.schedule is None else to_text(plan)
        return Settings(seconds, None if target_x is None else float(target_x),
                        None if self.target_speed is None else float(self.target_speed), schedule,
                        float(self.max_speed), self.drive, float(self.height), float(self.mass), int(self.seed))

    def plan(self, seconds):
        """[(mode letter, value, seconds)] from the targets or the schedule (checked)."""
        given = [o for o, v in (("--target-x", self.target_x), ("--target-speed", self.target_speed),
                                ("--schedule", self.schedule)) if v is not None]
        if len(given) > 1:
            raise InputError(given[1], getattr(self, given[1][2:].replace("-", "_")),
                             f"{' and '.join(given)} exclude each other: give one target or a schedule")
        if self.schedule is not None:
            return parse_schedule(self.schedule)
        if self.target_speed is not None:
            return [("v", check_value("v", self.target_speed, "--target-speed"), seconds)]
        x = DEFAULT_TARGET_X if self.target_x is None else self.target_x
        return [("x", check_value("x", x, "--target-x"), seconds)]


OPTIONS = [
    # (flag, field, type, help)
    ("--target-x", "target_x", float,
     f"position control: ride to x metres from the start (the default, to {DEFAULT_TARGET_X:g})"),
    ("--target-speed", "target_speed", float,
     f"velocity control: hold this speed in m/s, |v| <= {RIDER_TOP_SPEED:g}"),
    ("--schedule", "schedule", str, SCHEDULE_HELP),
    ("--max-speed", "max_speed", float, "the fastest position control may ride, m/s (default 1)"),
    ("--drive", "drive", str, "legs (pedals pushed by the legs, the default) or hub (a hub motor, legs placed)"),
    ("--height", "height", float, "the rider's height in metres (default 1.75)"),
    ("--mass", "mass", float, "the rider's mass in kg (default 75)"),
]


def check_value(letter, value, option):
    if letter == "v":
        return check_range(option, value, -RIDER_TOP_SPEED, RIDER_TOP_SPEED, "a speed in m/s a rider can hold")
    return check_range(option, value, -TARGET_RANGE, TARGET_RANGE, "a position in m from the start")


def parse_schedule(text):
    """[(letter, value, seconds)] from "x=3:8,v=-0.5:8"; anything else is an InputError."""
    parts = [p.strip() for p in str(text).split(",")]
    if not text or not all(parts):
        raise InputError("--schedule", text, SCHEDULE_HELP)
    plan = []
    for part in parts:
        head, colon, dur = part.partition(":")
        letter, equals, value = head.partition("=")
        letter = letter.strip()
        if not (colon and equals and letter in ("x", "v")):
            raise InputError("--schedule", text, f"{part!r} is not mode=value:seconds; {SCHEDULE_HELP}")
        try:
            number, seconds = float(value), float(dur)
        except ValueError:
            raise InputError("--schedule", text, f"{part!r} needs numbers; {SCHEDULE_HELP}") from None
        if not (math.isfinite(seconds) and seconds > 0):
            raise InputError("--schedule", text, f"{part!r} needs a duration > 0 s; {SCHEDULE_HELP}")
        check_value(letter, number, "--schedule")
        plan.append((letter, number, seconds))
    return plan


def to_text(plan):
    return ",".join(f"{letter}={value:g}:{seconds:g}" for letter, value, seconds in plan)


def check_rider(height, mass):
    bodies.check_human(height, mass)


def scenario(settings):
    s = settings.resolved()
    human = bodies.adult(s.height, s.mass)
    spec, rig, geo = unicycle_model.build(human, s.drive)
    model = compile_exact(spec)
    data = mujoco.MjData(model)
    balance(model, data, geo)
    ctrl = UnicycleController(model, data, geo, s.plan(s.seconds), s.max_speed, CONTROL_DT, s.drive)
    params = {"seconds": s.seconds, "target_x": s.target_x, "target_speed": s.target_speed,
              "schedule": s.schedule, "max_speed": s.max_speed, "drive": s.drive, "height": s.height,
              "mass": s.mass}
    return Scenario("unicycle", params, spec, model, data, ctrl, CONTROL_DT, s.seconds, s.seed, rig)


def balance(model, data, geo, iterations=6):
    """Start at rest with the pedals level and the stem tilted so the centre of mass is over the hub."""
    stem, lean = 0.0, None
    frame = model.body("frame").id
    for _ in range(iterations):
        pose(model, data, geo, stem)
        offset = data.subtree_com[frame][0] - data.xpos[frame][0]
        height = data.subtree_com[frame][2] - data.xpos[frame][2]
        lean = math.atan2(offset, height)
        stem -= lean
        if abs(lean) < 1e-9:
            break
    return stem


def pose(model, data, geo, stem):
    """The rider at rest on the level pedals, the stem at `stem` (the wheel's absolute angle stays 0)."""
    mujoco.mj_resetData(model, data)
    data.joint("stem").qpos[0] = stem
    data.joint("wheel_axle").qpos[0] = -stem
    mujoco.mj_kinematics(model, data)
    for side in unicycle_model.SIDES:
        hip, pedal = data.body(f"thigh_{side}").xpos, data.body(f"pedal_{side}").xpos
        hip_q, knee_q = leg_ik(pedal[0] - hip[0], pedal[2] - hip[2], geo, stem)
        data.joint(f"hip_{side}").qpos[0] = hip_q
        data.joint(f"knee_{side}").qpos[0] = knee_q
    mujoco.mj_forward(model, data)
