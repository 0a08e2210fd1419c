"""The swing of the paper's figure 2: a planar child on a two-rod swing.

The top rod hangs from the frame on `swing_pivot`; the hands hold it where a second pivot (`rope_pivot`)
joins the lower rod; the seat at the lower rod's end carries the child's pelvis on a free pivot
(`seat_pivot`). All three are unactuated. The child has rotary joints at the wrist, elbow, shoulder,
waist, hip, knee and ankle, all about y (the model moves in the x-z plane); each drawn limb stands for the
pair, with twice one limb's mass, inertia and strength.

The grip, the paper's "pair of orthogonal springs and dampers", is `build.soft_grip` between the palm and
the rope pivot (a soft connect equality: why, there).
"""
import numpy as np

from .. import bodies
from ..build import (Rig, Shape, Y_BACK, Y_FWD, add_geom, hinge, joint_servo, new_spec, segment_body,
                     set_inertia, soft_grip)

PIVOT_HEIGHT = 2.6
ROPE = 2.0            # pivot to seat, physics_facts section 3 (2.0-2.5 m typical)
GRIP_HEIGHT = 0.62    # hands on the rope above the seat for the 1.28 m child (tuned with the postures)
GRIP_PER_HEIGHT = GRIP_HEIGHT / 1.28   # another body holds the rope at the same place on itself
LIMBS = 2             # each planar limb is the pair

#: joint: (kind for strength and range, natural frequency rad/s, damping ratio)
SERVOS = {
    "hip": ("hip", 12.0, 1.0),
    "knee": ("knee", 20.0, 1.0),       # brisk enough for the knee to follow its set point
    "ankle": ("ankle", 25.0, 1.2),     # firm and damped: the light foot must not flop
    "waist": ("waist", 10.0, 1.0),
    # the shoulder is overdamped: it damps the body's whip about the rope pivot, which otherwise trades
    # energy with the swing and makes a held pose (coasting) gain or lose a degree a half-cycle
    "shoulder": ("shoulder", 38.0, 2.5),
    "elbow": ("elbow", 30.0, 1.0),
    "wrist": ("wrist", 30.0, 3.0),     # firm and heavily overdamped: the hand is held, not whipped by the loop
}
CHARACTER = "Swing Child"


def _rom(kind):
    from ..limits import rom

    return rom(kind)


def build(human):
    """(spec, rig, gains): the swing and `human` seated on it, standing straight at qpos 0."""
    spec = new_spec("swing")
    spec.option.gravity = np.array([0.0, 0.0, -9.81])
    rig = Rig(characters={CHARACTER: []}, props=["frame", "top_rod", "lower_rod"])
    rig.curves = {name: (CHARACTER, f"sig_{name}") for name in ("knee", "knee_desired", "elbow", "elbow_desired")}
    _frame(spec, rig)
    grip = GRIP_PER_HEIGHT * human.height
    lower = _rods(spec, rig, grip)
    gains = _child(spec, rig, lower, human, grip)
    soft_grip(spec, "grip", "palm", "rope_grip")
    return spec, rig, gains


def _frame(spec, rig):
    frame = spec.worldbody.add_body()
    frame.name = "frame"
    frame.pos = np.array([0.0, 0.0, PIVOT_HEIGHT])
    add_geom(rig, frame, Shape("cylinder", (0.04, 0.6), (0, 0, 0), (0, 1, 0), "wood"))
    for side in (-1, 1):
        for lean in (-1, 1):
            top = np.array([0.0, 0.55 * side, 0.0])
            foot = np.array([0.9 * lean, 0.75 * side, -PIVOT_HEIGHT])
            mid, axis = 0.5 * (top + foot), foot - top
            half = 0.5 * np.linalg.norm(axis)
            add_geom(rig, frame, Shape("cylinder", (0.04, half), tuple(mid), tuple(axis / (2 * half)), "wood"))


def _rods(spec, rig, grip):
    top = spec.body("frame").add_body()
    top.name = "top_rod"
    hinge(top, "swing_pivot", Y_FWD, (-np.pi * 0.9, np.pi * 0.9), armature=0.0)
    l1 = ROPE - grip
    set_inertia(top, 0.8, (0, 0, -l1 / 2), (0.8 * l1 ** 2 / 12, 0.8 * l1 ** 2 / 12, 1e-4))
    for y in (-0.2, 0.2):
        add_geom(rig, top, Shape("cylinder", (0.008, l1 / 2), (0, y, -l1 / 2), (0, 0, 1), "rope"))
    top.add_site(name="rope_grip", pos=[0, 0, -l1])
    lower = top.add_body()
    lower.name = "lower_rod"
    lower.pos = np.array([0.0, 0.0, -l1])
    hinge(lower, "rope_pivot", Y_FWD, (-np.pi * 0.9, np.pi * 0.9), armature=0.0)
    l2 = grip
    set_inertia(lower, 1.5, (0, 0, -0.8 * l2), (0.06, 0.06, 0.01))
    for y in (-0.2, 0.2):
        add_geom(rig, lower, Shape("cylinder", (0.008, l2 / 2), (0, y, -l2 / 2), (0, 0, 1), "rope"))
    add_geom(rig, lower, Shape("box", (0.14, 0.22, 0.015), (0, 0, -l2 - 0.015), (0, 0, 1), "wood"))
    return lower


def _child(spec, rig, lower, human, grip):
    s = {k: (v.scaled(LIMBS) if k not in ("head", "torso", "pelvis") else v) for k, v in human.segments.items()}
    bones = rig.characters[CHARACTER]
    pelvis = segment_body(rig, lower, "pelvis", s["pelvis"], (0, 0, -grip), (0, 0, 1), "ellipsoid")
    hinge(pelvis, "seat_pivot", Y_FWD, (-np.pi, np.pi), armature=0.0)
    torso = segment_body(rig, pelvis, "torso", s["torso"], (0, 0, s["pelvis"].length), (0, 0, 1), "ellipsoid")
    head = segment_body(rig, torso, "head", s["head"], (0, 0, s["torso"].length), (0, 0, 1), "ellipsoid")
    upper_arm = segment_body(rig, torso, "upper_arm", s["upper_arm"], (0, 0, s["torso"].length * 0.92), (0, 0, -1))
    forearm = segment_body(rig, upper_arm, "forearm", s["forearm"], (0, 0, -s["upper_arm"].length), (0, 0, -1))
    hand = segment_body(rig, forearm, "hand", s["hand"], (0, 0, -s["forearm"].length), (0, 0, -1), "ellipsoid")
    hand.add_site(name="palm", pos=[0, 0, -s["hand"].com_offset])
    thigh = segment_body(rig, pelvis, "thigh", s["thigh"], (0.02, 0, 0.05), (0, 0, -1))
    shank = segment_body(rig, thigh, "shank", s["shank"], (0, 0, -s["thigh"].length), (0, 0, -1))
    foot = segment_body(rig, shank, "foot", s["foot"], (-0.03, 0, -s["shank"].length), (1, 0, 0), "ellipsoid")
    bones += [b.name for b in (pelvis, torso, head, upper_arm, forearm, hand, thigh, shank, foot)]
    hinge(torso, "waist", Y_BACK, _rom("waist"))
    hinge(upper_arm, "shoulder", Y_FWD, _rom("shoulder"))
    hinge(forearm, "elbow", Y_FWD, _rom("elbow"))
    hinge(hand, "wrist", Y_FWD, _rom("wrist"))
    hinge(thigh, "hip", Y_FWD, _rom("hip"))
    hinge(shank, "knee", Y_BACK, _rom("knee"))
    hinge(foot, "ankle", Y_FWD, _rom("ankle"))
    # the arms move the upper body about the seat (the loop is closed at the rope), so their servos are
    # tuned to that load; every other joint to the limb beyond it
    upper_body = ["pelvis", "torso", "head"]
    distal = {"waist": ["torso", "head"], "shoulder": upper_body, "elbow": upper_body, "wrist": ["hand"],
              "hip": ["thigh", "shank", "foot"], "knee": ["shank", "foot"], "ankle": ["foot"]}
    gains = {}
    for joint, (kind, wn, zeta) in SERVOS.items():
        limbs = 1 if joint == "waist" else LIMBS
        _, gains[joint] = joint_servo(spec, [s[n] for n in distal[joint]], kind, joint, wn, zeta, human, limbs)
    return gains




def default_child():
    return bodies.child()
