"""Riding a seesaw (the paper's figures 6 and 7): two children bounce a plank by pushing off the ground.

Settings, the scenario, and the riders' postures: the touchdown posture of each leg is solved so that its
foot meets the ground when the rider's end has come down `TOUCHDOWN_TILT`, whatever the rider's size, and
the arms are solved so the hands reach the handles. A heavier rider sits nearer the pivot, as children
do, so the riders' weights balance about it.
"""
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from .. import bodies
from ..build import compile_exact
from ..errors import InputError
from ..kinematics import close_loop
from ..servo import Gains
from ..sim import Scenario
from . import seesaw_model as model_
from .common import check_range, check_seconds
from .seesaw_control import SeesawController

#: s: the machines' rate. The contact springs act inside MuJoCo at every physics step; the machines only
#: need to see touchdown, the knee's turn and lift-off within a small part of a stance (about 0.3 s)
CONTROL_DT = 0.01
SIDE_NAMES = {"L": "left", "R": "right"}
#: degrees, flexion positive: the touchdown posture; the hip is solved (see `solve_hip`) and the knee
#: follows it. The ankle points the toes a little so the ball of the foot lands first.
POSTURE_DEG = {"waist": 0.0, "ankle": -20.0}
#: the shank behind vertical: the foot swings back and up as the knee bends, so the leg moving back to
#: this posture after a push lifts the foot off the ground instead of sweeping it through the lowest point
SHANK_BEHIND_DEG = 20.0
HIP_SEARCH_DEG = (25.0, 110.0)     # the hip angles the touchdown solve may choose from
#: the plank's tilt at which a foot in flight posture meets the ground: low enough that the bounce's
#: height is mostly the knee spring's compression (which the extension sets), well short of the 25 degree stop
TOUCHDOWN_TILT = np.radians(7.0)
START_TILT = np.radians(5.0)       # released at rest, one end a little down, both feet off the ground
#: the knee spring in compression and extension: stiffness as a fraction of the rider's leg weight
#: torque m g l (N m/rad), and its damping as a time constant (s, light: the spring must give back
#: what it stores); both scale with the rider
SPRING_STIFFNESS = 0.6
SPRING_DAMPING = 0.02
GRIP_GAP = 1e-3   # m: hands farther than this from their handles at the start cannot hold them
#: m: the nearest a balancing rider may sit to the pivot, with room for the legs before the fulcrum
MIN_SEAT = 0.45


@dataclass(frozen=True)
class Settings:
    seconds: float = 30.0
    extension: float = 0.5
    extension_left: float = None
    extension_right: float = None
    height_left: float = 1.28
    mass_left: float = 25.8
    height_right: float = 1.28
    mass_right: float = 25.8
    variation: float = 0.0
    seed: int = 0

    def resolved(self):
        """Validated settings; a rider's extension defaults to `extension`."""
        check_seconds(self.seconds)
        ext = check_range("--extension", self.extension, 0, 1, "the knee extension (0 none, 1 full)")
        per_rider = {}
        for side in ("left", "right"):
            value = getattr(self, f"extension_{side}")
            per_rider[side] = ext if value is None else check_range(
                f"--extension-{side}", value, 0, 1, "the knee extension (0 none, 1 full)")
            check_rider(side, getattr(self, f"height_{side}"), getattr(self, f"mass_{side}"))
        variation = check_range("--variation", self.variation, 0, 1, "a number, 0 for none")
        return Settings(float(self.seconds), ext, per_rider["left"], per_rider["right"], float(self.height_left),
                        float(self.mass_left), float(self.height_right), float(self.mass_right), variation,
                        int(self.seed))


def check_rider(side, height, mass):
    """bodies.check_human, naming this rider's options."""
    bodies.check_human(height, mass, f"--height-{side}", f"--mass-{side}")


OPTIONS = [
    # (flag, field, type, help)
    ("--extension", "extension", float, "knee extension of both riders, 0 (none) to 1 (full): sets the height"),
    ("--extension-left", "extension_left", float, "knee extension of the left rider (default --extension)"),
    ("--extension-right", "extension_right", float, "knee extension of the right rider (default --extension)"),
    ("--height-left", "height_left", float, "the left rider's height in metres (default 1.28, an 8-year-old)"),
    ("--mass-left", "mass_left", float, "the left rider's mass in kg (default 25.8)"),
    ("--height-right", "height_right", float, "the right rider's height in metres (default 1.28)"),
    ("--mass-right", "mass_right", float, "the right rider's mass in kg (default 25.8)"),
    ("--variation", "variation", float, "0..1: seeded variation of each push, so no two bounces are alike"),
]


def scenario(settings):
    s = settings.resolved()
    riders = {"L": bodies.child(s.height_left, s.mass_left), "R": bodies.child(s.height_right, s.mass_right)}
    spec, rig, model, data = _balanced_model(riders)
    postures = {p: solve_posture(model, data, p) for p in riders}
    springs = {p: knee_spring(riders[p], abs(model.body(f"{p}_pelvis").pos[0])) for p in riders}
    extensions = {"L": s.extension_left, "R": s.extension_right}
    ctrl = SeesawController(model, data, postures, springs, extensions,
                            np.random.default_rng(s.seed), s.variation)
    first = "R" if s.extension_right > s.extension_left else "L"   # the harder pusher starts down
    pose(model, data, postures, model_.SIDES[first] * START_TILT)
    ctrl.start()
    params = {"seconds": s.seconds, "extension": s.extension, "extension_left": s.extension_left,
              "extension_right": s.extension_right, "height_left": s.height_left, "mass_left": s.mass_left,
              "height_right": s.height_right, "mass_right": s.mass_right, "variation": s.variation}
    return Scenario("seesaw", params, spec, model, data, ctrl, CONTROL_DT, s.seconds, s.seed, rig)


def _balanced_model(riders):
    """(spec, rig, model, data) with the heavier rider moved in until the riders' weights balance."""
    spec, rig, _ = model_.build(riders)
    model = compile_exact(spec)
    data = mujoco.MjData(model)
    postures = {p: solve_posture(model, data, p) for p in riders}
    pose(model, data, postures, 0.0)
    moment = {p: abs(data.subtree_com[model.body(f"{p}_pelvis").id][0]) * riders[p].mass for p in riders}
    light, heavy = sorted(riders, key=lambda p: moment[p])
    if moment[heavy] - moment[light] < 1e-9:
        return spec, rig, model, data
    reach = abs(data.subtree_com[model.body(f"{heavy}_pelvis").id][0])   # COM distance at the full seat
    seats = {light: model_.SEAT, heavy: model_.SEAT - (reach - moment[light] / riders[heavy].mass)}
    if seats[heavy] < MIN_SEAT:
        raise InputError(f"--mass-{SIDE_NAMES[heavy]}", riders[heavy].mass,
                         f"against {riders[light].mass:g} kg the riders balance only with this one "
                         f"{seats[heavy]:.2f} m from the pivot (at least {MIN_SEAT} m): choose closer masses")
    spec, rig, _ = model_.build(riders, seats)
    model = compile_exact(spec)
    return spec, rig, model, mujoco.MjData(model)


def knee_spring(human, seat):
    """The soft knee of compression and extension, scaled to the rider's leg and lever.

    A heavier rider, moved in to balance, presses the plank through a shorter lever, so the spring is
    stiffened by the lever's ratio to the full seat's: both ends then come down about as far.
    """
    leg = human["thigh"].length + human["shank"].length
    kp = SPRING_STIFFNESS * human.mass * 9.81 * leg * model_.SEAT / seat
    return Gains(kp, kp * SPRING_DAMPING)


def solve_posture(model, data, prefix):
    """Set points in radians for rider `prefix`: the hip solved for the touchdown tilt, the arms for the handle."""
    out = {k: math.radians(v) for k, v in POSTURE_DEG.items()}
    out["hip"] = solve_hip(model, data, prefix, out)
    out["knee"] = out["hip"] + math.radians(SHANK_BEHIND_DEG)
    pose(model, data, {prefix: out}, 0.0)
    for joint in ("shoulder", "elbow"):
        out[joint] = float(data.joint(f"{prefix}_{joint}").qpos[0])
    return out


def _sole_height(model, data, prefix):
    g = model.geom(f"{prefix}_sole").id
    mujoco.mj_kinematics(model, data)
    return data.geom_xpos[g][2] - model.geom_size[g][0]


def solve_hip(model, data, prefix, posture):
    """The hip angle at which the foot just meets the ground with the rider's end down `TOUCHDOWN_TILT`.

    Above the bracket's low end, more hip flexion lifts the foot; the bisection keeps the bracket's end
    when the ground cannot be reached (a small rider reaches as far down as the hip allows).
    """
    mujoco.mj_resetData(model, data)
    for joint, value in posture.items():
        data.joint(f"{prefix}_{joint}").qpos[0] = value
    data.joint("plank_pivot").qpos[0] = model_.SIDES[prefix] * TOUCHDOWN_TILT
    hip, knee = data.joint(f"{prefix}_hip"), data.joint(f"{prefix}_knee")
    lo, hi = np.radians(HIP_SEARCH_DEG)
    for _ in range(40):
        hip.qpos[0] = 0.5 * (lo + hi)
        knee.qpos[0] = hip.qpos[0] + math.radians(SHANK_BEHIND_DEG)
        if _sole_height(model, data, prefix) > 0:
            hi = hip.qpos[0]
        else:
            lo = hip.qpos[0]
    return float(0.5 * (lo + hi))


def pose(model, data, postures, tilt):
    """Riders in `postures` ({prefix: {joint: rad}}, hands on the handles), the plank at `tilt`, at rest."""
    mujoco.mj_resetData(model, data)
    for prefix, joints in postures.items():
        for joint, value in joints.items():
            data.joint(f"{prefix}_{joint}").qpos[0] = value
        data.joint(f"{prefix}_shoulder").qpos[0] = joints.get("shoulder", 0.8)
        data.joint(f"{prefix}_elbow").qpos[0] = joints.get("elbow", 0.8)
        gap = close_loop(model, data, f"{prefix}_palm", f"{prefix}_handle", [f"{prefix}_shoulder", f"{prefix}_elbow"])
        if gap > GRIP_GAP:
            option = f"--height-{SIDE_NAMES[prefix]}"
            raise InputError(option, "this rider", f"the hands cannot reach the handles (gap {gap * 1000:.0f} mm)")
    data.joint("plank_pivot").qpos[0] = tilt
    data.ctrl[:] = [data.joint(model.actuator(i).name).qpos[0] for i in range(model.nu)]
    mujoco.mj_forward(model, data)
