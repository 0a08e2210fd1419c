"""The juggler of the paper's figure 8: a standing adult with two arms, two hands and free balls.

Eleven links: the torso (fixed to the world: the juggler stands still; head and legs are drawn on it) and,
per side, upper arm, forearm, palm, finger and thumb. Fourteen joints: shoulder flexion, abduction and
rotation, elbow, wrist, finger and thumb on each side (the paper's fifteen, less one wrist axis the level
palm does not need). Segment masses, lengths and inertias come from `bodies.adult`; the hand's mass is
split between palm, finger and thumb, which together are a human hand's size.

Contacts (the paper's "spring normal to the surface and two dampers along it") are MuJoCo soft contacts:
solref (0.005 s, 1) makes the normal a stiff, critically damped spring (twice the 1 ms step or more, so it
stays stable), condim 4 with friction 1 gives the two tangential directions (and a torsional term that
stops the ball spinning in the cup), solimp (0.95, 0.99, 0.001) keeps the penetration under a millimetre,
and margin 0 means no force acts before ball and hand touch. These settings caught 60 of 60 throws in
measured_notes.md. Balls touch hands, each other and the floor, never the arms or the body.
"""
from dataclasses import dataclass

import mujoco
import numpy as np

from ..bodies import adult
from ..build import Rig, Shape, add_geom, hinge, new_spec, segment_body, set_inertia
from ..limits import rom, strength
from ..servo import gains

BALL_RADIUS = 0.035     # a 7 cm beanbag (physics_facts section 5)
BALL_MASS = 0.12        # 110-150 g
SHOULDER_HEIGHT = 0.818  # x height, Winter's glenohumeral height
HALF_SHOULDER = 0.129    # x height, midline to shoulder
PALM = (0.11, 0.084, 0.016)   # length, width, thickness (m): palm + finger = the 0.189 m hand
FINGER_LENGTH = 0.075
HAND_SPLIT = {"palm": 0.70, "finger": 0.20, "thumb": 0.10}   # of the hand's mass
LIP = 0.008             # radius of the four lips that make the palm a cup
LIP_OFFSET = 0.030      # lip axes from the cup's centre: a ball rests on all four, its slopes ~45 degrees
#: height of a seated ball's centre above the palm surface (resting on the lips, 4 mm clear of the palm)
SEAT = LIP + float(np.sqrt((BALL_RADIUS + LIP) ** 2 - LIP_OFFSET ** 2))
CONTACT = dict(condim=4, friction=np.array([1.0, 0.005, 0.0001]), solref=np.array([0.005, 1.0]),
               solimp=np.array([0.95, 0.99, 0.001, 0.5, 2.0]), margin=0.0)
BALL_BIT, HAND_BIT = 1, 2   # balls collide with balls, hands and floor; hands only with balls
CHARACTER = "Juggler"
SIDES = ("left", "right")   # hand 0 is the left, 1 the right (the contract's order)
#: arm joint: (kind for strength and range, natural frequency rad/s, damping ratio). kp = I wn^2 with I the
#: distal chain's inertia; brisk enough to follow a throw that lasts a tenth of a second, the feed-forward
#: carrying most of the torque so the gains only correct errors. At 30-40 rad/s the palm's sideways speed
#: at a 5's release was 0.06 m/s off the plan, a 7 cm miss after its 1 s flight; at 45-55 the 5-ball
#: cascade and 55500 keep their balls 40 s at 6 and 7 of 8 heights instead of 3 and 4 (38-60 do as well)
ARM_SERVOS = {"shoulder_flex": ("shoulder", 45.0, 1.0), "shoulder_abd": ("shoulder", 45.0, 1.0),
              "shoulder_rot": ("shoulder", 45.0, 1.0), "elbow": ("elbow", 50.0, 1.0), "wrist": ("wrist", 55.0, 1.0)}
ARM_JOINTS = tuple(ARM_SERVOS)
FINGER_WN = 60.0        # finger and thumb close in about 30 ms
FINGER_ARMATURE = 1e-5  # kg m^2: a light paddle, so the 0.15 N m grip swings it in ~40 ms
GRIP_TORQUE = 0.15      # N m at the finger hinge: about 3 N on a ball 5 cm out (the notes' grip)
#: the body whose finger GRIP_TORQUE is for: another body's finger and thumb get a cap in proportion to their
#: inertia (their mass is the hand's share of the body's), so every hand closes at the same pace and pulls
#: the same angle past the ball (juggle_hand.GRIPS). With the cap fixed, a 100 kg juggler's heavier fingers
#: closed too slowly to hold the shower's passes (all three balls dropped within 4 s; 441 within 13 s)
GRIP_BODY = (1.75, 75.0)
SHOULDER_ROM = {"shoulder_abd": np.radians((-30.0, 90.0)), "shoulder_rot": np.radians((-60.0, 90.0))}
FINGER_RANGE = np.radians((0.0, 140.0))


@dataclass(frozen=True)
class ArmGeometry:
    """What the analytic inverse kinematics needs (metres, in the right arm's frame; the left mirrors it)."""
    shoulder: tuple      # right shoulder in the world
    upper: float         # shoulder to elbow
    fore: float          # elbow to wrist
    palm_reach: float    # wrist to palm centre along the hand
    palm_lift: float     # wrist axis to palm surface along the palm normal


def build(human, n_balls):
    """(spec, rig, geometry): the juggler, hands palm up, and `n_balls` balls parked in front of it."""
    spec = new_spec("juggle")
    spec.option.gravity = np.array([0.0, 0.0, -9.81])
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    rig = Rig(characters={CHARACTER: []}, props=[])
    _floor(spec, rig)
    torso = _torso(spec, rig, human)
    geo = None
    for side in SIDES:
        geo = _arm(spec, rig, torso, human, side)
    for i in range(n_balls):
        _ball(spec, rig, i)
    return spec, rig, geo


def _floor(spec, rig):
    g = spec.worldbody.add_geom()
    g.name = "floor"
    g.type = mujoco.mjtGeom.mjGEOM_PLANE
    g.size = np.array([3.0, 3.0, 0.1])
    g.contype, g.conaffinity = HAND_BIT, BALL_BIT
    _contact(g)


def _contact(g):
    for key, value in CONTACT.items():
        setattr(g, key, value)


def _torso(spec, rig, human):
    h = human.height
    s = human.segments
    torso = spec.worldbody.add_body()
    torso.name = "torso"
    torso.pos = np.array([0.0, 0.0, 0.0])
    trunk_mass = s["torso"].mass + s["pelvis"].mass + s["head"].mass
    set_inertia(torso, trunk_mass, (0, 0, 1.2), (1.6, 1.6, 0.4))
    hip, shoulder = 0.53 * h, SHOULDER_HEIGHT * h
    mid = 0.5 * (hip + shoulder)
    add_geom(rig, torso, Shape("ellipsoid", (0.10 * h / 1.75, 0.17 * h / 1.75, 0.5 * (shoulder - hip) + 0.03),
                               (0, 0, mid)))
    add_geom(rig, torso, Shape("ellipsoid", (0.10 * h / 1.75, 0.085 * h / 1.75, 0.065 * h), (0, 0, 0.936 * h - 0.02)))
    for y in (-1, 1):
        leg = 0.5 * (hip - 0.039 * h)
        side = 0.09 * y * h / 1.75
        add_geom(rig, torso, Shape("cone", (0.075 * h / 1.75, 0.045 * h / 1.75, leg), (0, side, hip - leg)))
        add_geom(rig, torso, Shape("box", (0.13 * h / 1.75, 0.045 * h / 1.75, 0.03), (0.06, side, 0.03)))
    rig.characters[CHARACTER].append("torso")
    return torso


def _arm(spec, rig, torso, human, side):
    """One arm: shoulder (3 hinges), elbow, wrist, and the hand. The left arm mirrors the right in y."""
    m = 1.0 if side == "left" else -1.0   # mirror: +y is the left
    h, s = human.height, human.segments
    shoulder = np.array([0.0, m * HALF_SHOULDER * h, SHOULDER_HEIGHT * h])
    bones = rig.characters[CHARACTER]
    upper = segment_body(rig, torso, f"upper_arm_{side}", s["upper_arm"], shoulder, (0, 0, -1))
    hinge(upper, f"shoulder_flex_{side}", (0, -1, 0), rom("shoulder"))
    hinge(upper, f"shoulder_abd_{side}", (m, 0, 0), SHOULDER_ROM["shoulder_abd"])
    hinge(upper, f"shoulder_rot_{side}", (0, 0, -m), SHOULDER_ROM["shoulder_rot"])
    fore = segment_body(rig, upper, f"forearm_{side}", s["forearm"], (0, 0, -s["upper_arm"].length), (0, 0, -1))
    hinge(fore, f"elbow_{side}", (0, -1, 0), rom("elbow"))
    palm = _hand(spec, rig, fore, human, side, s["forearm"].length)
    bones += [upper.name, fore.name, palm.name, f"finger_{side}", f"thumb_{side}"]
    _arm_servos(spec, human, side)
    return ArmGeometry((0.0, -HALF_SHOULDER * h, SHOULDER_HEIGHT * h), s["upper_arm"].length,
                       s["forearm"].length, 0.5 * PALM[0] + 0.005, 0.0)


def _hand(spec, rig, fore, human, side, fore_len):
    """Palm (a box whose surface is the hand frame's x = 0 plane, normal +x), finger and thumb paddles.

    The hand hangs along -z at rest with the palm facing +x, so with the elbow bent 90 degrees it points
    forward, palm up. The finger hinges at the palm's far edge, the thumb at its outer edge (a palm-up
    right hand has its thumb on the right); both lean in over a seated ball when they close. The thumb
    stops the outward roll of a ball caught from the other hand, and pushes it inward for the throw.
    """
    m = 1.0 if side == "left" else -1.0
    length, width, thick = PALM
    mass = human.segments["hand"].mass
    palm = fore.add_body()
    palm.name = f"palm_{side}"
    palm.pos = np.array([0.0, 0.0, -fore_len])
    hinge(palm, f"wrist_{side}", (0, -1, 0), rom("wrist"))
    pm = mass * HAND_SPLIT["palm"]
    set_inertia(palm, pm, (-thick / 2, 0, -length / 2), _box_inertia(pm, thick, width, length))
    _solid(rig, palm, Shape("box", (thick / 2, width / 2, length / 2), (-thick / 2, 0, -length / 2)))
    seat_z = -0.5 * length - 0.005
    # four lips around the seat make a cup: the ball rests on them, held sideways by their slopes
    for dy, dz, axis in ((0, 1, (0, 1, 0)), (0, -1, (0, 1, 0)), (1, 0, (0, 0, 1)), (-1, 0, (0, 0, 1))):
        centre = (LIP, dy * LIP_OFFSET, seat_z + dz * LIP_OFFSET)
        _solid(rig, palm, Shape("cylinder", (LIP, 0.8 * LIP_OFFSET), centre, axis), capsule=True)
    palm.add_site(name=f"palm_centre_{side}", pos=[0.0, 0.0, seat_z])
    palm.add_site(name=f"seat_{side}", pos=[SEAT, 0.0, seat_z])
    _paddle(spec, rig, palm, f"finger_{side}", (0, 0, -length), (0, -1, 0), (0, 0, -1), width, "finger", mass)
    _paddle(spec, rig, palm, f"thumb_{side}", (0, m * width / 2, seat_z), (0, 0, -m), (0, m, 0), 0.06, "thumb",
            mass)
    return palm


def _paddle_inertia(mass):
    """A paddle's inertia about its hinge (a rod of FINGER_LENGTH), with the joint's armature."""
    return mass * FINGER_LENGTH ** 2 / 3 + FINGER_ARMATURE


def _paddle(spec, rig, palm, name, pos, axis, along, width, part, hand_mass):
    """A finger or thumb (`part`): a flat paddle lying along `along` from its hinge, turned up by its joint."""
    mass = hand_mass * HAND_SPLIT[part]
    body = palm.add_body()
    body.name = name
    body.pos = np.array(pos, dtype=float)
    along = np.asarray(along, dtype=float)
    half = 0.5 * FINGER_LENGTH
    thick = 0.012
    dims = np.abs(along) * half + (1 - np.abs(along) - np.abs(axis)) * thick / 2 + np.abs(axis) * width / 2
    set_inertia(body, mass, along * half, _box_inertia(mass, *(2 * dims)))
    _solid(rig, body, Shape("box", tuple(dims), tuple(along * half - np.array([thick / 2, 0, 0])), (0, 0, 1)))
    hinge(body, name, axis, FINGER_RANGE, armature=FINGER_ARMATURE)
    a = spec.add_actuator()
    a.name = name
    a.trntype = mujoco.mjtTrn.mjTRN_JOINT
    a.target = name
    inertia = _paddle_inertia(mass)
    kp, kv = gains(inertia, FINGER_WN, 1.0)
    grip = GRIP_TORQUE * inertia / _paddle_inertia(adult(*GRIP_BODY)["hand"].mass * HAND_SPLIT[part])
    # the set point is the activation, integrated from ctrl (a rate), so it moves at the grip's pace
    # (juggle_hand.GRIPS) instead of stepping
    a.dyntype = mujoco.mjtDyn.mjDYN_INTEGRATOR
    a.actlimited = mujoco.mjtLimited.mjLIMITED_TRUE
    a.actrange = FINGER_RANGE
    a.gainprm[0] = kp
    a.biastype = mujoco.mjtBias.mjBIAS_AFFINE
    a.biasprm[1], a.biasprm[2] = -kp, -kv
    a.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
    a.forcerange = np.array([-grip, grip])


def _solid(rig, body, shape, capsule=False):
    """A drawn shape that is also a contact surface for the balls."""
    g = add_geom(rig, body, shape, collide=True)
    if capsule:
        g.type = mujoco.mjtGeom.mjGEOM_CAPSULE
    g.contype, g.conaffinity = HAND_BIT, BALL_BIT
    _contact(g)
    return g


def _box_inertia(mass, a, b, c):
    return np.array([b * b + c * c, a * a + c * c, a * a + b * b]) * mass / 12.0


def _arm_servos(spec, human, side):
    """PD servos in MuJoCo: set point = act, integrated from ctrl (so it ramps between control ticks)."""
    s = human.segments
    inertia = {
        "shoulder": _about(s, ["upper_arm", "forearm", "hand"], bent=True),
        "elbow": _about(s, ["forearm", "hand"]),
        "wrist": _about(s, ["hand"]) + BALL_MASS * (0.5 * PALM[0]) ** 2,
    }
    for joint, (kind, wn, zeta) in ARM_SERVOS.items():
        key = "shoulder" if kind == "shoulder" else joint
        kp, kv = gains(inertia[key], wn, zeta)
        flex, ext = strength(kind, human)
        a = spec.add_actuator()
        a.name = f"{joint}_{side}"
        a.trntype = mujoco.mjtTrn.mjTRN_JOINT
        a.target = a.name
        a.dyntype = mujoco.mjtDyn.mjDYN_INTEGRATOR
        a.gaintype = mujoco.mjtGain.mjGAIN_FIXED
        a.gainprm[0] = kp
        a.biastype = mujoco.mjtBias.mjBIAS_AFFINE
        a.biasprm[1], a.biasprm[2] = -kp, -kv
        a.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        a.forcerange = np.array([-ext, flex])


def _about(s, names, bent=False):
    """Inertia of the chain `names` about its proximal joint; `bent`: the forearm held at 90 degrees."""
    first = s[names[0]]
    total = first.inertia_com + first.mass * first.com_offset ** 2
    if not bent:
        start = first.length
        for n in names[1:]:
            total += s[n].inertia_com + s[n].mass * (start + s[n].com_offset) ** 2
            start += s[n].length
        return total
    arm = first.length
    for n, reach in (("forearm", s["forearm"].com_offset), ("hand", s["forearm"].length + s["hand"].com_offset)):
        total += s[n].inertia_com + s[n].mass * (arm ** 2 + reach ** 2)
    return total


def _ball(spec, rig, i):
    body = spec.worldbody.add_body()
    body.name = f"ball_{i}"
    body.pos = np.array([0.4, 0.3 * (i - 1), 0.1 + BALL_RADIUS])
    j = body.add_freejoint()
    j.name = f"ball_{i}"
    inertia = 0.4 * BALL_MASS * BALL_RADIUS ** 2
    set_inertia(body, BALL_MASS, (0, 0, 0), (inertia, inertia, inertia))
    g = add_geom(rig, body, Shape("sphere", (BALL_RADIUS,), material=f"ball_{i % 5}"), collide=True)
    g.contype, g.conaffinity = BALL_BIT, BALL_BIT | HAND_BIT
    _contact(g)
    rig.props.append(body.name)
