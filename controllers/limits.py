"""The strength model and the range of motion (physics_facts.md section 7).

Strength follows Anderson et al. (T_max = c1 m g H): adult peak torques at 75 kg and 1.75 m, scaled by
m H for another body, and by a further 0.9 for a child (children give less torque even per size; with the
m H scaling the 8-year-old lands at 0.23 of the adult, inside the sheet's 0.25 +- recommendation after the
planar model doubles the limbs). Each joint's torque is capped at the strength in its direction, so no
command asks for more than a person could give.
"""
import numpy as np

G = 9.81
REF_MASS_HEIGHT = 75.0 * 1.75
CHILD_FACTOR = 0.9

#: joint: (flexion torque, extension torque), adult N m, one side
ADULT_STRENGTH = {
    "hip": (145.0, 207.0),
    "knee": (112.0, 210.0),
    "ankle": (42.0, 122.0),     # dorsiflexion, plantarflexion
    "shoulder": (90.0, 127.0),
    "elbow": (68.5, 70.0),
    "wrist": (12.2, 7.1),
    "waist": (212.0, 300.0),    # lumbar; the gymnast set's 688 N m extension is capped for an untrained body
    "neck": (50.0, 50.0),
}

#: joint: (most extension as a negative flexion, most flexion), degrees
ROM_DEG = {
    "hip": (-30.0, 125.0),
    "knee": (0.0, 135.0),
    "ankle": (-45.0, 20.0),     # plantarflexion negative, dorsiflexion positive
    "shoulder": (-55.0, 180.0),
    "elbow": (0.0, 150.0),
    "wrist": (-70.0, 80.0),
    "waist": (-30.0, 80.0),
    "neck": (-60.0, 60.0),
}


def strength(joint, body, limbs=1):
    """(flexion, extension) torque caps in N m for `joint` of `body`; `limbs` joints acting as one."""
    flex, ext = ADULT_STRENGTH[joint]
    scale = body.mass * body.height / REF_MASS_HEIGHT * (CHILD_FACTOR if body.child else 1.0) * limbs
    return flex * scale, ext * scale


def rom(joint):
    """(low, high) joint range in radians, flexion positive."""
    lo, hi = ROM_DEG[joint]
    return np.radians(lo), np.radians(hi)
