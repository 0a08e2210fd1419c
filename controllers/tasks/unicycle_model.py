"""The unicycle of the paper's figure 11: a planar adult on a 24 inch wheel, legs pushing massless pedals.

Bodies (x forward, z up, every hinge about y): the `frame` (fork, seat post and seat) rides on the hub with
slides `hub_x`, `hub_z` and the hinge `stem` (its pitch, positive forward); the `wheel` turns on the
unactuated `wheel_axle`; the rider's `pelvis` (with torso, head and arms welded to it: the paper's "body")
sits on the seat on `seat_pivot` (held by a servo); each leg is a thigh and a lower leg (shank and foot
as one segment) on `hip_<s>` and `knee_<s>`, torque sources capped at the rider's strength. `cranks`, the
two pedals and the feet are welded bodies without mass.

The paper's spring/damper pairs are MuJoCo constraints, whose soft reference (solref: time constant and
damping ratio) is an implicit spring and damper integrated inside the physics step. Explicit springs
written in Python needed a 0.5 ms step and a Python call on every step (49 times slower than raw mj_step,
measured_notes.md); these run at 1 ms with Python at the control rate only.
- Rolling: the x spring is an equality on the fixed tendon `rolled` = hub_x - r (stem + wheel_axle), the
  hub's x against x0 + r theta with theta the wheel's absolute angle (stem plus axle), so the wheel cannot
  slip. The z spring is a frictionless (condim 1) contact of a sphere of the wheel's radius with the floor:
  it acts at the point under the hub and pushes only, like the ground.
- Pedals: each lower leg ends in a massless foot carrying a cradle, two frictionless faces whose normals
  stand 60 degrees off the leg's axis, that the pedal (a sphere) sits in. Each face is a push-only
  contact spring; together they make a spring along the leg (pushing only: the foot presses but never
  pulls) and a stiffer one across it, which holds while the across force stays under tan(60) = 1.7 times
  the pressing force (beyond that one face lifts, like a grip with friction 1.7; the notes found 0.5 or
  more acts as unlimited grip). A force sensor at each sole reads what the two springs put on the foot,
  in the lower leg's frame, inside the physics step: that is the trace's sig_pedal_force.
"""
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from .. import bodies, limits
from ..build import Rig, Shape, Y_BACK, Y_FWD, add_geom, hinge, joint_servo, new_spec, segment_body, set_inertia

WHEEL_RADIUS = 0.305   # a 24 inch wheel, physics_facts section 6
CRANK = 0.15           # 24 inch unicycles ship with about 150 mm cranks (section 6)
WHEEL_MASS = 2.5       # the hardware is 3-6 kg (section 6): rim, tyre and hub ...
FRAME_MASS = 2.0       # ... and fork, seat post and seat
LEG_EXTENSION = 0.955  # bottom pedal at 95.5% of the leg's length: "the knee slightly bent" (section 6)
PEDAL_RADIUS = 0.02
CRADLE = math.radians(60.0)   # face normals from the leg axis: across force up to tan(60) = 1.7 x pressing
PEDAL_Y = 0.09                # pedals and hips beside the midline (drawing; the model is planar)
SIDES = ("l", "r")
#: each pedal's crank angle from the top, forward positive, at wheel angle 0: pedals level at the start
PHASE = {"l": math.pi / 2, "r": -math.pi / 2}
#: solref (time constant s, damping ratio): stiff, critically damped, at least twice the 1 ms step
SOLREF = {"roll": (0.01, 1.0), "ground": (0.01, 1.0), "pedal": (0.01, 1.0)}
SOLIMP = {"roll": (0.95, 0.99, 0.001, 0.5, 2.0), "ground": (0.95, 0.99, 0.001, 0.5, 2.0),
          "pedal": (0.9, 0.95, 0.005, 0.5, 2.0)}
HUB_TORQUE = 300.0            # the hub motor's cap (--drive hub), N m
CHARACTER = "Unicycle Rider"


@dataclass(frozen=True)
class Geometry:
    """The lengths the controller needs."""
    radius: float
    crank: float
    seat: float     # seat pivot (and hips) above the hub, along the stem
    thigh: float
    shank: float


def shank_segment(human):
    """Shank and foot as one lower leg (Winter's "shank + foot" row), as long as the shank."""
    s, foot = human["shank"], human["foot"]
    return bodies.Segment("shank", s.mass + foot.mass, s.length, 0.606, 0.416, s.radius)


def forearm_segment(human):
    """Forearm and hand as one (Winter's "forearm + hand" row), as long as the forearm."""
    f, hand = human["forearm"], human["hand"]
    return bodies.Segment("forearm", f.mass + hand.mass, f.length, 0.682, 0.468, f.radius)


def geometry(human):
    thigh, shank = human["thigh"].length, human["shank"].length
    return Geometry(WHEEL_RADIUS, CRANK, LEG_EXTENSION * (thigh + shank) - CRANK, thigh, shank)


def leg_ik(dx, dz, geo, pitch):
    """(hip, knee) joint angles that put the foot at (dx, dz) from the hip, the knee forward.

    Segment angles are from straight down, forward positive: the thigh's a1 = hip - pitch (the pelvis
    pitched forward by `pitch` about +y turns its down axis back), the shank's a2 = a1 - knee.
    """
    thigh, shank = geo.thigh, geo.shank
    reach = min(math.hypot(dx, dz), 0.999 * (thigh + shank))
    cos_knee = (thigh ** 2 + shank ** 2 - reach ** 2) / (2 * thigh * shank)   # the interior angle
    cos_hip = (thigh ** 2 + reach ** 2 - shank ** 2) / (2 * thigh * reach)
    a1 = math.atan2(dx, -dz) + math.acos(max(-1.0, min(1.0, cos_hip)))
    return a1 + pitch, math.pi - math.acos(max(-1.0, min(1.0, cos_knee)))


def build(human, drive="legs"):
    """(spec, rig, geometry) for `human` on the unicycle; `drive` "legs" (pedals) or "hub" (a hub motor)."""
    spec = new_spec("unicycle")
    spec.option.gravity = np.array([0.0, 0.0, -9.81])
    geo = geometry(human)
    rig = Rig(characters={CHARACTER: []}, props=["frame", "wheel", "cranks", "pedal_l", "pedal_r"])
    rig.curves = {"stem_angle": (CHARACTER, "sig_stem_angle")}
    frame = _frame(spec, rig, geo)
    _wheel(spec, rig, frame, geo)
    _rider(spec, rig, frame, human, geo, drive)
    _rolling(spec, geo)
    if drive == "hub":  # the paper's comparison: a torque source between frame and wheel
        _motor(spec, "wheel_axle", (HUB_TORQUE, HUB_TORQUE), "hub_motor")
    return spec, rig, geo


def _frame(spec, rig, geo):
    floor = spec.worldbody.add_geom(name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 1])
    floor.contype = floor.conaffinity = 0
    frame = spec.worldbody.add_body(name="frame", pos=[0.0, 0.0, geo.radius])
    for name, axis in (("hub_x", (1, 0, 0)), ("hub_z", (0, 0, 1))):
        frame.add_joint(name=name, type=mujoco.mjtJoint.mjJNT_SLIDE, axis=axis)
    frame.add_joint(name="stem", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 1, 0])
    top = geo.seat - 0.03
    set_inertia(frame, FRAME_MASS, (0, 0, 0.6 * top), (FRAME_MASS * top ** 2 / 12,) * 2 + (0.01,))
    for y in (-0.05, 0.05):
        add_geom(rig, frame, Shape("cylinder", (0.012, 0.2), (0, y, 0.2), (0, 0, 1), "metal"))
    add_geom(rig, frame, Shape("cylinder", (0.015, (top - 0.4) / 2), (0, 0, (top + 0.4) / 2), (0, 0, 1), "metal"))
    add_geom(rig, frame, Shape("box", (0.05, 0.06, 0.005), (0, 0, 0.4), (0, 0, 1), "metal"))
    add_geom(rig, frame, Shape("ellipsoid", (0.14, 0.07, 0.03), (0.01, 0, top), (1, 0, 0), "cloth"))
    return frame


def _wheel(spec, rig, frame, geo):
    wheel = frame.add_body(name="wheel")
    wheel.add_joint(name="wheel_axle", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 1, 0])
    r = geo.radius
    rim = WHEEL_MASS * r ** 2       # most of a wheel's mass is at its rim
    set_inertia(wheel, WHEEL_MASS, (0, 0, 0), (0.5 * rim, 0.9 * rim, 0.5 * rim))
    add_geom(rig, wheel, Shape("cylinder", (r, 0.025), (0, 0, 0), (0, 1, 0), "cloth"))
    for k in range(4):  # spokes, so the wheel's turning shows
        a = k * math.pi / 4
        spoke = (math.sin(a), 0, math.cos(a))
        add_geom(rig, wheel, Shape("cylinder", (0.006, r - 0.02), (0, 0, 0), spoke, "metal"))
    wheel.add_geom(name="tyre", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[r, 0, 0], contype=0, conaffinity=0)
    _pair(spec, "floor", "tyre", "ground")
    cranks = wheel.add_body(name="cranks")
    for side in SIDES:
        tip = _pedal_point(geo, side)
        y = PEDAL_Y if side == "l" else -PEDAL_Y
        add_geom(rig, cranks, Shape("cylinder", (0.012, geo.crank / 2), (tip[0] / 2, y, tip[2] / 2),
                                    tuple(tip / geo.crank), "metal"))
        pedal = cranks.add_body(name=f"pedal_{side}", pos=tip + [0, y, 0])
        add_geom(rig, pedal, Shape("cylinder", (PEDAL_RADIUS, 0.045), (0, 0, 0), (0, 1, 0), "metal"))
        pedal.add_geom(name=f"pedal_{side}", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[PEDAL_RADIUS, 0, 0],
                       contype=0, conaffinity=0)


def _pedal_point(geo, side):
    """The pedal's centre in the wheel's frame at wheel angle 0."""
    a = PHASE[side]
    return np.array([geo.crank * math.sin(a), 0.0, geo.crank * math.cos(a)])


def _rider(spec, rig, frame, human, geo, drive):
    s = human.segments
    bones = rig.characters[CHARACTER]
    pelvis = segment_body(rig, frame, "pelvis", s["pelvis"], (0, 0, geo.seat), (0, 0, 1), "ellipsoid")
    hinge(pelvis, "seat_pivot", Y_BACK, (-math.radians(45), math.radians(45)))
    torso = segment_body(rig, pelvis, "torso", s["torso"], (0, 0, s["pelvis"].length), (0, 0, 1), "ellipsoid")
    head = segment_body(rig, torso, "head", s["head"], (0, 0, s["torso"].length), (0, 0, 1), "ellipsoid")
    arm = np.array([0.33, 0, -0.94])  # hanging, a little forward, the pair as one
    upper = segment_body(rig, torso, "upper_arm", s["upper_arm"].scaled(2), (0, 0, 0.92 * s["torso"].length), arm)
    forearm = segment_body(rig, upper, "forearm", forearm_segment(human).scaled(2),
                           tuple(s["upper_arm"].length * arm), arm)
    bones += [b.name for b in (pelvis, torso, head, upper, forearm)]
    hat = [s["pelvis"], s["torso"], s["head"]]
    joint_servo(spec, hat, "waist", "seat_pivot", 2 * math.pi * 2.5, 1.0, human)
    for side in SIDES:
        bones += _leg(spec, rig, pelvis, human, geo, side, drive)


def _leg(spec, rig, pelvis, human, geo, side, drive):
    y = PEDAL_Y if side == "l" else -PEDAL_Y
    lower = shank_segment(human)
    thigh = segment_body(rig, pelvis, f"thigh_{side}", human["thigh"], (0, y, 0), (0, 0, -1))
    shank = segment_body(rig, thigh, f"shank_{side}", lower, (0, 0, -geo.thigh), (0, 0, -1))
    hinge(thigh, f"hip_{side}", Y_FWD, limits.rom("hip"))
    hinge(shank, f"knee_{side}", Y_BACK, limits.rom("knee"))
    # the foot: welded to the lower leg, massless (its mass is in the lower leg's segment), its origin
    # where the pedal's centre sits, its frame the lower leg's
    foot = shank.add_body(name=f"foot_{side}", pos=[0, 0, -geo.shank])
    f = human["foot"]
    add_geom(rig, foot, Shape("ellipsoid", (0.5 * f.length, f.radius, f.radius),
                              (0.25 * f.length, 0, PEDAL_RADIUS + f.radius), (1, 0, 0)))
    foot.add_site(name=f"sole_{side}")
    if drive == "legs":
        _cradle(spec, foot, side)
        for joint, kind in ((f"hip_{side}", "hip"), (f"knee_{side}", "knee")):
            _motor(spec, joint, limits.strength(kind, human))
    else:  # legs placed kinematically: stiff servos follow the pedals, nothing touches them
        joint_servo(spec, [human["thigh"], lower], "hip", f"hip_{side}", 2 * math.pi * 4, 1.0, human)
        joint_servo(spec, [lower], "knee", f"knee_{side}", 2 * math.pi * 4, 1.0, human)
    return [thigh.name, shank.name, foot.name]


def _cradle(spec, foot, side):
    """Two faces meeting on the leg's axis, so a seated pedal's centre lies at the foot's origin.

    A force sensor at the sole reads what the pedal's contacts put on the (massless) foot, in its frame:
    x across the lower leg, z along it. It is computed inside the physics step, like the contacts.
    """
    apex = PEDAL_RADIUS / math.cos(CRADLE)
    half, thick = 0.04, 0.005
    for sign, k in ((1, 0), (-1, 1)):
        along = np.array([sign * math.cos(CRADLE), 0, -math.sin(CRADLE)])    # the face, away from the apex
        normal = np.array([sign * math.sin(CRADLE), 0, math.cos(CRADLE)])    # out of the face, into the box
        pos = np.array([0, 0, apex]) + half * along + thick * normal
        angle = math.atan2(normal[0], normal[2])
        foot.add_geom(name=f"cradle_{side}{k}", type=mujoco.mjtGeom.mjGEOM_BOX, size=[half, 0.03, thick],
                      pos=pos, quat=[math.cos(angle / 2), 0, math.sin(angle / 2), 0], contype=0, conaffinity=0)
        _pair(spec, f"pedal_{side}", f"cradle_{side}{k}", "pedal")
    spec.add_sensor(name=f"pedal_force_{side}", type=mujoco.mjtSensor.mjSENS_FORCE,
                    objtype=mujoco.mjtObj.mjOBJ_SITE, objname=f"sole_{side}")


def _pair(spec, geom1, geom2, kind):
    """A frictionless, push-only contact spring between two geoms (geom1 pushes geom2 along the normal)."""
    p = spec.add_pair(geomname1=geom1, geomname2=geom2, condim=1)
    p.name = f"{geom1}-{geom2}"
    p.solref = np.array(SOLREF[kind])
    p.solimp = np.array(SOLIMP[kind])
    return p


def _rolling(spec, geo):
    """The x spring: hub_x - r theta held at zero (theta = stem + wheel_axle, the wheel's absolute angle)."""
    rolled = spec.add_tendon(name="rolled")
    rolled.wrap_joint("hub_x", 1.0)
    rolled.wrap_joint("stem", -geo.radius)
    rolled.wrap_joint("wheel_axle", -geo.radius)
    eq = spec.add_equality(name="rolling", type=mujoco.mjtEq.mjEQ_TENDON, objtype=mujoco.mjtObj.mjOBJ_TENDON)
    eq.name1 = "rolled"
    eq.solref = np.array(SOLREF["roll"])
    eq.solimp = np.array(SOLIMP["roll"])


def _motor(spec, joint, caps, name=None):
    """A torque source on `joint`, capped at `caps` (flexion positive, extension negative)."""
    a = spec.add_actuator(name=name or joint, trntype=mujoco.mjtTrn.mjTRN_JOINT, target=joint)
    a.gainprm[0] = 1.0
    a.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
    a.ctrlrange = np.array([-caps[1], caps[0]])
    return a

