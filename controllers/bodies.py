"""Body segments from a height and a mass (physics_facts.md sections 1 and 2).

Adults use Dempster's data as tabulated by Winter (mass fraction, centre of mass and radius of gyration as
fractions of segment length); children use the 8-year-old mass fractions interpolated between Jensen's
6- and 12-year-old tables, with Winter's length fractions and radii of gyration. Inertias come from the
radii of gyration, I = m (k L)^2, never from the drawn shapes' density.
"""
from dataclasses import dataclass

import numpy as np

#: segment: (length as a fraction of height, COM from the proximal end, k about the COM), Winter's Table 4.1
#: and Fig. 4.1. The trunk is split at the waist (L4-L5) into pelvis and torso, in Dempster's proportions.
GEOMETRY = {
    "head": (0.182, 0.50, 0.495),
    "torso": (0.202, 0.55, 0.406),
    "pelvis": (0.086, 0.40, 0.406),
    "upper_arm": (0.186, 0.436, 0.322),
    "forearm": (0.146, 0.430, 0.303),
    "hand": (0.108, 0.506, 0.297),
    "thigh": (0.245, 0.433, 0.323),
    "shank": (0.246, 0.433, 0.302),
    "foot": (0.152, 0.50, 0.475),
}

#: mass fractions of one side's limbs and of the midline segments
ADULT_MASS = {"head": 0.081, "torso": 0.355, "pelvis": 0.142, "upper_arm": 0.028, "forearm": 0.016,
              "hand": 0.006, "thigh": 0.100, "shank": 0.0465, "foot": 0.0145}
_CHILD_TRUNK = 0.426
CHILD_MASS = {"head": 0.155, "torso": _CHILD_TRUNK * 0.355 / 0.497, "pelvis": _CHILD_TRUNK * 0.142 / 0.497,
              "upper_arm": 0.0267, "forearm": 0.0143, "hand": 0.0083, "thigh": 0.0933, "shank": 0.0483,
              "foot": 0.0197}

#: widths of the drawn shapes, as fractions of height (drawing only: inertia does not come from them)
WIDTH = {"head": 0.060, "torso": 0.090, "pelvis": 0.085, "upper_arm": 0.024, "forearm": 0.020,
         "hand": 0.020, "thigh": 0.036, "shank": 0.028, "foot": 0.022}

HUMAN_HEIGHT = (0.9, 2.2)
HUMAN_MASS = (12.0, 160.0)


@dataclass(frozen=True)
class Segment:
    name: str
    mass: float
    length: float
    com: float
    k_com: float
    radius: float

    @property
    def com_offset(self):
        """Distance of the centre of mass from the proximal joint, in metres."""
        return self.com * self.length

    @property
    def inertia_com(self):
        """Transverse moment of inertia about the centre of mass, kg m^2."""
        return self.mass * (self.k_com * self.length) ** 2

    def inertia_about_proximal(self):
        return self.inertia_com + self.mass * self.com_offset ** 2

    def diag_inertia(self):
        """Principal inertias for a segment along its local z axis: transverse, transverse, axial."""
        transverse = self.inertia_com
        axial = min(0.5 * self.mass * self.radius ** 2, transverse)
        return np.array([transverse, transverse, axial])

    def scaled(self, factor):
        """The segment standing for `factor` limbs moving as one (a planar model's pair of legs)."""
        return Segment(self.name, self.mass * factor, self.length, self.com, self.k_com, self.radius * factor ** 0.5)


@dataclass(frozen=True)
class Body:
    """A person: height, mass, whether a child, and their segments by name."""
    height: float
    mass: float
    child: bool
    segments: dict

    def __getitem__(self, name):
        return self.segments[name]


def check_human(height, mass, height_option="--height", mass_option="--mass"):
    """InputError, naming the task's own option, unless `height` (m) and `mass` (kg) are a human's."""
    from .errors import InputError

    for option, value in ((height_option, height), (mass_option, mass)):
        if not isinstance(value, (int, float)):
            raise InputError(option, value, "a number")
    if not (np.isfinite(height) and HUMAN_HEIGHT[0] <= height <= HUMAN_HEIGHT[1]):
        raise InputError(height_option, height, f"a human height is {HUMAN_HEIGHT[0]} to {HUMAN_HEIGHT[1]} m")
    if not (np.isfinite(mass) and HUMAN_MASS[0] <= mass <= HUMAN_MASS[1]):
        raise InputError(mass_option, mass, f"a human mass is {HUMAN_MASS[0]} to {HUMAN_MASS[1]} kg")
    bmi = mass / height ** 2
    if not 9.0 <= bmi <= 60.0:
        raise InputError(mass_option, mass, f"{mass} kg at {height} m is outside human build (BMI 9 to 60)")


def build_body(height, mass, child=False):
    """Segments for a person of `height` (m) and `mass` (kg); `child` picks the 8-year-old mass fractions."""
    fractions = CHILD_MASS if child else ADULT_MASS
    segments = {}
    for name, (length, com, k) in GEOMETRY.items():
        segments[name] = Segment(name, fractions[name] * mass, length * height, com, k, WIDTH[name] * height)
    return Body(height, mass, child, segments)


def child(height=1.28, mass=25.8):
    """The paper's eight-year-old (CDC 50th percentile: 1.28 m, 25.8 kg)."""
    return build_body(height, mass, child=True)


def adult(height=1.75, mass=75.0):
    return build_body(height, mass, child=False)
