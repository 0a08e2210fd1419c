"""The seesaw of the paper's figure 6: two planar children at the ends of a plank on `plank_pivot`.

The plank (3.05 m, physics_facts section 4) turns on an unactuated hinge about y, 0.64 m above the
ground, so its ends reach the ground at 25 degrees. Positive `plank_pivot` lowers the right (+x) end.
Each rider sits on the plank (the pelvis rides with it, held by the seat) facing the pivot, and has
rotary joints at the waist, shoulder, elbow, hip, knee and ankle, all about y; each limb stands for the
pair (drawn as two legs straddling the plank). Body, joint, site and actuator names carry the rider's
prefix, "L_" or "R_".

Hands on handles: a soft `connect` equality between each palm and its handle, as the swing's grip. A soft
equality is MuJoCo's implicit spring and damper along each axis (time constant 10 ms, damping ratio 1),
the paper's springs and dampers at the handles, and being implicit it is stable at the 1 ms step, where an
explicit spring as stiff, written in Python, would need a smaller step and a Python call every step.

Foot and ground: a MuJoCo soft contact between a sphere at the ball of each foot and the ground plane
stands for the paper's two orthogonal pairs of springs and dampers. The normal pair is the contact's
implicit spring-damper (`GROUND_SOLREF`: 10 ms, critically damped), stretched by the foot's penetration
(`GROUND_SOLIMP`: the force grows with it). The tangential pair is the contact's friction, which holds
the sole where it touched down: the coefficient is well above what a push needs and the friction rows
are made stiff (`IMPRATIO`), so a planted sole moves only by the rolling of its 2 cm sphere. MuJoCo
makes the contact at the physics step the foot touches and drops it at the step the foot leaves, so the
springs connect at touchdown and disconnect at lift-off, exactly, with no Python between control ticks.
The alternative, a weld to a mocap anchor switched on by `eq_active`, could switch only at the control
rate, would hold the foot down until Python noticed the lift-off, and would still need a contact to find
the touchdown.
"""
from dataclasses import replace

import mujoco
import numpy as np

from ..build import (Rig, Shape, Y_BACK, Y_FWD, add_geom, hinge, joint_servo, new_spec, segment_body,
                     set_inertia, soft_grip)
from ..limits import rom

PLANK_LENGTH = 3.05       # m, a 10 ft plank (physics_facts section 4, plan Q4)
PIVOT_HEIGHT = 0.64       # m, the plank's ends reach the ground at 25 degrees
PLANK_MASS = 15.0         # kg, a 2x8 softwood plank (about 11 kg) with seats and handles
PLANK_HALF = (0.5 * PLANK_LENGTH, 0.11, 0.025)   # box half sizes: length, width, thickness
PLANK_TOP = 2 * PLANK_HALF[2]                    # the plank rests on the axle
PLANK_TILT_STOP = np.radians(26.0)               # the ends touch the ground a little past 25 degrees
SEAT = 1.35               # m from the pivot: the rider's hips over the last 0.17 m of the plank
HANDLE_AHEAD = 0.26       # handle bar ahead of the hips (plan Q5: 0.25-0.3 m from the end)
HANDLE_HEIGHT = 0.24      # handle bar above the plank
HANDLE_BAR = (0.015, 0.12)     # drawn bar: radius, half length across the plank (inside its sides, CPSC)
FULCRUM_HALF = (0.12, 0.16)    # drawn stand: half length and half width
AXLE = (0.03, 0.2)             # drawn axle: radius, half length
HIP_ABOVE_SEAT = 0.045    # of height: the hip joint over the seat (Winter: hip 0.530 H, buttocks 0.485 H)
LIMBS = 2                 # each planar limb is the pair
GROUND_SOLREF = (0.01, 1.0)    # contact spring-damper: 10 ms time constant, critically damped
#: contact impedance from 0.7 at first touch to 0.95 at 2 mm: the normal force grows with the penetration,
#: like the paper's spring, instead of arriving nearly in full at zero penetration (MuJoCo's default), which
#: let a sole that still pushed at the end of a push-off flicker in and out of contact from step to step
GROUND_SOLIMP = (0.7, 0.95, 0.002, 0.5, 2.0)
FRICTION = 1.5            # shoe on a rubber mat is about 1; more, so the foot sticks while it pushes
#: friction rows this many times harder than the normal one (with elliptic cones, MuJoCo's setting against
#: creep): with the default 1 a planted sole creeps about 1 cm a stance, with 10 it moves only by rolling
IMPRATIO = 10.0
FOOT_CONTACT = 0.02       # m, radius of the contact sphere at the ball of the foot
BALL_OF_FOOT = 0.72       # the metatarsal heads, as a fraction of the foot from the heel
GROUND_BITS, FOOT_BITS = 1, 2  # collision bits: feet touch the ground, never each other
SIDES = {"L": -1.0, "R": 1.0}  # rider prefix -> the side of the pivot (x sign) the rider sits on
LEG_APART = PLANK_HALF[1] + 0.04   # m, each drawn leg's distance from the midline: clear of the plank's edge

#: joint: (kind for strength and range, natural frequency rad/s, damping ratio), for the flight servos.
#: The knee is held stiffer (5 Hz) than the spring the controller makes of it on the ground, so the
#: spring is the soft one. The ankle carries the push on the ball of the foot (about the rider's weight
#: at 0.1 m), so its servo is tuned to that load rather than to the foot's own small inertia, which at
#: 3 Hz would leave it a twentieth as stiff and the foot folding onto its stop.
SERVOS = {
    "waist": ("waist", 2 * np.pi * 2.0, 1.0),
    "shoulder": ("shoulder", 2 * np.pi * 2.0, 1.0),
    "elbow": ("elbow", 2 * np.pi * 2.0, 1.0),
    "hip": ("hip", 2 * np.pi * 3.0, 1.0),
    "knee": ("knee", 2 * np.pi * 5.0, 1.0),
    "ankle": ("ankle", 2 * np.pi * 14.0, 1.0),
}
#: joint: the segments it moves, distal to it (its servo is tuned to their inertia)
DISTAL = {"waist": ["torso", "head"], "shoulder": ["upper_arm", "forearm", "hand"], "elbow": ["forearm", "hand"],
          "hip": ["thigh", "shank", "foot"], "knee": ["shank", "foot"], "ankle": ["foot"]}
CHARACTERS = {"L": "Seesaw Rider L", "R": "Seesaw Rider R"}


def build(riders, seats=None):
    """(spec, rig, gains): the seesaw with `riders` {"L": Body, "R": Body}, standing straight at qpos 0.

    `seats` gives each rider's hip distance from the pivot (default `SEAT` for both); gains are
    {prefix: {joint: servo.Gains}} of the flight servos.
    """
    seats = seats or {p: SEAT for p in SIDES}
    spec = new_spec("seesaw")
    spec.option.gravity = np.array([0.0, 0.0, -9.81])
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = IMPRATIO
    rig = Rig(characters={CHARACTERS[p]: [] for p in SIDES}, props=["fulcrum", "plank"])
    _ground(spec)
    plank = _plank(spec, rig)
    gains = {}
    for prefix, human in riders.items():
        gains[prefix] = _rider(spec, rig, plank, human, prefix, seats[prefix])
        soft_grip(spec, f"{prefix}_grip", f"{prefix}_palm", f"{prefix}_handle")
        _touch_sensor(spec, prefix)
    return spec, rig, gains


def _ground(spec):
    """The ground plane the feet touch (in the world body, so nothing of it is baked)."""
    g = spec.worldbody.add_geom()
    g.name = "ground"
    g.type = mujoco.mjtGeom.mjGEOM_PLANE
    g.size = np.array([5.0, 5.0, 0.1])
    g.contype, g.conaffinity = GROUND_BITS, FOOT_BITS
    g.condim = 3
    g.friction = np.array([FRICTION, 0.005, 0.0001])
    g.solref = np.array(GROUND_SOLREF)
    g.solimp = np.array(GROUND_SOLIMP)


def _fulcrum(spec, rig):
    """The stand and its axle (drawing only: the hinge is the plank's)."""
    fulcrum = spec.worldbody.add_body()
    fulcrum.name = "fulcrum"
    half = 0.5 * PIVOT_HEIGHT
    add_geom(rig, fulcrum, Shape("box", (*FULCRUM_HALF, half), (0, 0, half), (0, 0, 1), "metal"))
    add_geom(rig, fulcrum, Shape("cylinder", AXLE, (0, 0, PIVOT_HEIGHT), (0, 1, 0), "metal"))


def _plank(spec, rig):
    """The plank on `plank_pivot`, its inertia that of a uniform board."""
    _fulcrum(spec, rig)
    plank = spec.worldbody.add_body()
    plank.name = "plank"
    plank.pos = np.array([0.0, 0.0, PIVOT_HEIGHT])
    hinge(plank, "plank_pivot", (0.0, 1.0, 0.0), (-PLANK_TILT_STOP, PLANK_TILT_STOP), armature=0.0)
    lx, ly, lz = (2 * h for h in PLANK_HALF)
    m = PLANK_MASS
    set_inertia(plank, m, (0, 0, PLANK_HALF[2]), (m * (ly ** 2 + lz ** 2) / 12, m * (lx ** 2 + lz ** 2) / 12,
                                                  m * (lx ** 2 + ly ** 2) / 12))
    add_geom(rig, plank, Shape("box", PLANK_HALF, (0, 0, PLANK_HALF[2]), (0, 0, 1), "wood"))
    return plank


def _handle(rig, plank, prefix, seat):
    """The handle bar (a site for the grip) ahead of a rider seated `seat` from the pivot."""
    side = SIDES[prefix]
    x = side * (seat - HANDLE_AHEAD)
    post = (HANDLE_BAR[0], 0.5 * HANDLE_HEIGHT)
    add_geom(rig, plank, Shape("cylinder", post, (x, 0, PLANK_TOP + 0.5 * HANDLE_HEIGHT), (0, 0, 1), "metal"))
    add_geom(rig, plank, Shape("cylinder", HANDLE_BAR, (x, 0, PLANK_TOP + HANDLE_HEIGHT), (0, 1, 0), "metal"))
    plank.add_site(name=f"{prefix}_handle", pos=[x, 0, PLANK_TOP + HANDLE_HEIGHT])


def _rider(spec, rig, plank, human, prefix, seat):
    """One child on the plank, facing the pivot; returns the flight servos' gains by joint."""
    s = {k: (v.scaled(LIMBS) if k not in ("head", "torso", "pelvis") else v) for k, v in human.segments.items()}
    p = prefix + "_"
    _handle(rig, plank, prefix, seat)
    pelvis = segment_body(rig, plank, p + "pelvis", s["pelvis"],
                          (SIDES[prefix] * seat, 0, PLANK_TOP + HIP_ABOVE_SEAT * human.height), (0, 0, 1), "ellipsoid")
    if SIDES[prefix] > 0:
        pelvis.quat = np.array([0.0, 0.0, 0.0, 1.0])  # turned half a turn about z, to face the pivot
    bodies = [pelvis] + _upper_body(rig, pelvis, p, s) + _legs(rig, pelvis, p, s)
    rig.characters[CHARACTERS[prefix]] += [b.name for b in bodies]
    gains = {}
    for joint, (kind, wn, zeta) in SERVOS.items():
        limbs = 1 if joint == "waist" else LIMBS
        _, gains[joint] = joint_servo(spec, [s[n] for n in DISTAL[joint]], kind, p + joint, wn, zeta, human, limbs)
    return gains


def _upper_body(rig, pelvis, p, s):
    """Torso, head and arms on the pelvis (segments `s`, names prefixed `p`), the palm site at the hand."""
    torso = segment_body(rig, pelvis, p + "torso", s["torso"], (0, 0, s["pelvis"].length), (0, 0, 1), "ellipsoid")
    head = segment_body(rig, torso, p + "head", s["head"], (0, 0, s["torso"].length), (0, 0, 1), "ellipsoid")
    upper_arm = segment_body(rig, torso, p + "upper_arm", s["upper_arm"], (0, 0, s["torso"].length * 0.92), (0, 0, -1))
    forearm = segment_body(rig, upper_arm, p + "forearm", s["forearm"], (0, 0, -s["upper_arm"].length), (0, 0, -1))
    hand = segment_body(rig, forearm, p + "hand", s["hand"], (0, 0, -s["forearm"].length), (0, 0, -1), "ellipsoid")
    hand.add_site(name=p + "palm", pos=[0, 0, -s["hand"].com_offset])
    hinge(torso, p + "waist", Y_BACK, rom("waist"))
    hinge(upper_arm, p + "shoulder", Y_FWD, rom("shoulder"))
    hinge(forearm, p + "elbow", Y_FWD, rom("elbow"))
    return [torso, head, upper_arm, forearm, hand]


def _legs(rig, pelvis, p, s):
    """Thigh, shank and foot (the pair) from the hip, with the sole's contact sphere."""
    thigh = segment_body(rig, pelvis, p + "thigh", s["thigh"], (0.0, 0, 0.0), (0, 0, -1))
    shank = segment_body(rig, thigh, p + "shank", s["shank"], (0, 0, -s["thigh"].length), (0, 0, -1))
    # the foot's frame, and the ankle's axis, at the heel: a fifth of the foot behind the shank's end
    foot = segment_body(rig, shank, p + "foot", s["foot"], (-0.2 * s["foot"].length, 0, -s["shank"].length),
                        (1, 0, 0), "ellipsoid")
    hinge(thigh, p + "hip", Y_FWD, rom("hip"))
    hinge(shank, p + "knee", Y_BACK, rom("knee"))
    hinge(foot, p + "ankle", Y_FWD, rom("ankle"))
    _sole(rig, foot, p, s["foot"])
    _straddle(rig, [b.name for b in (thigh, shank, foot)])
    return [thigh, shank, foot]


def _sole(rig, foot, p, seg):
    """The contact sphere at the ball of the foot, and the touch sensor's site around it."""
    pos = (BALL_OF_FOOT * seg.length, 0.0, FOOT_CONTACT - seg.radius)
    add_geom(rig, foot, Shape("sphere", (FOOT_CONTACT,), pos, (1, 0, 0), "skin"), collide=True,
             contype=FOOT_BITS, conaffinity=GROUND_BITS, condim=3, name=p + "sole",
             friction=np.array([FRICTION, 0.005, 0.0001]), solref=np.array(GROUND_SOLREF),
             solimp=np.array(GROUND_SOLIMP))
    site = foot.add_site(name=p + "sole", pos=list(pos))
    site.type = mujoco.mjtGeom.mjGEOM_SPHERE
    site.size = np.array([FOOT_CONTACT * 1.5, 0, 0])


def _straddle(rig, names):
    """Draw each planar leg as the pair it stands for, one either side of the plank (drawing only)."""
    for name in names:
        rig.shapes[name] = [replace(sh, size=_one_limb(sh), pos=(sh.pos[0], side * LEG_APART, sh.pos[2]))
                            for side in (-1, 1) for sh in rig.shapes[name]]


def _one_limb(shape):
    """The shape's size for one limb of the pair: the cross-section shrinks, the length stays."""
    thin = 2 ** -0.5  # the pair's drawn radius is sqrt(2) times one limb's (bodies.Segment.scaled)
    size = list(shape.size)
    if shape.kind in ("cone", "cylinder"):
        return tuple(v * thin for v in size[:-1]) + (size[-1],)
    if shape.kind in ("ellipsoid", "box"):
        longest = int(np.argmax(size))
        return tuple(v if i == longest else v * thin for i, v in enumerate(size))
    return shape.size


def _touch_sensor(spec, prefix):
    """The normal force on the sole: the controller's "foot on the ground"."""
    sensor = spec.add_sensor()
    sensor.name = f"{prefix}_touch"
    sensor.type = mujoco.mjtSensor.mjSENS_TOUCH
    sensor.objtype = mujoco.mjtObj.mjOBJ_SITE
    sensor.objname = f"{prefix}_sole"
