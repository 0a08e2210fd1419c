"""Helpers to build planar people and props with `mujoco.MjSpec`, and the rig description Blender draws.

Each body gets its inertia from the anthropometric tables (explicit inertial), never from geom density.
Each drawn shape is recorded as a `Shape` (cylinder, truncated cone, ellipsoid, box) in the body's frame,
and a matching MuJoCo geom is added (a cone is simulated as a cylinder of its mean radius).
"""
from dataclasses import dataclass, field

import mujoco
import numpy as np

from . import limits, servo

Y_FWD = (0.0, -1.0, 0.0)   # a hinge about -y: positive turns -z toward +x (flexion of hip, shoulder...)
Y_BACK = (0.0, 1.0, 0.0)   # a hinge about +y: positive turns -z toward -x (flexion of the knee)


@dataclass(frozen=True)
class Shape:
    kind: str                 # "cylinder", "cone", "ellipsoid", "box", "sphere"
    size: tuple               # cylinder (r, half), cone (r_start, r_end, half), ellipsoid/box (x, y, z), sphere (r,)
    pos: tuple = (0.0, 0.0, 0.0)
    axis: tuple = (0.0, 0.0, 1.0)   # the long axis, in the body frame
    material: str = "skin"


@dataclass
class Rig:
    """Which bodies form each character's armature, which are props, and what each body looks like."""
    characters: dict = field(default_factory=dict)   # armature name -> [body names, root first]
    props: list = field(default_factory=list)
    shapes: dict = field(default_factory=dict)       # body name -> [Shape]
    curves: dict = field(default_factory=dict)       # custom property on the armature -> (character, signal)

    def draw(self, body, shape):
        self.shapes.setdefault(body, []).append(shape)


def new_spec(name, timestep=0.001):
    spec = mujoco.MjSpec()
    spec.modelname = name
    spec.option.timestep = timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
    spec.compiler.autolimits = True
    spec.compiler.degree = False
    return spec


def set_inertia(body, mass, com, diag):
    body.explicitinertial = True
    body.mass = float(mass)
    body.ipos = np.asarray(com, dtype=float)
    body.inertia = np.asarray(diag, dtype=float)


def _align(axis):
    """Quaternion turning +z onto `axis`."""
    q = np.zeros(4)
    mujoco.mju_quatZ2Vec(q, np.asarray(axis, dtype=float))
    return q


def add_geom(rig, body, shape, collide=False, **kw):
    """Record `shape` for drawing and add the MuJoCo geom that stands for it."""
    rig.draw(body.name, shape)
    g = body.add_geom()
    g.pos = np.asarray(shape.pos, dtype=float)
    g.quat = _align(shape.axis)
    if shape.kind in ("cylinder", "cone"):
        g.type = mujoco.mjtGeom.mjGEOM_CYLINDER
        r = shape.size[0] if shape.kind == "cylinder" else 0.5 * (shape.size[0] + shape.size[1])
        g.size = [r, shape.size[-1], 0]
    elif shape.kind == "ellipsoid":
        g.type = mujoco.mjtGeom.mjGEOM_ELLIPSOID
        g.size = list(shape.size)
    elif shape.kind == "sphere":
        g.type = mujoco.mjtGeom.mjGEOM_SPHERE
        g.size = [shape.size[0], 0, 0]
    else:
        g.type = mujoco.mjtGeom.mjGEOM_BOX
        g.size = list(shape.size)
    if not collide:
        g.contype = 0
        g.conaffinity = 0
    for key, value in kw.items():
        setattr(g, key, value)
    return g


def segment_body(rig, parent, name, seg, pos, direction, shape="cone", taper=0.75):
    """A body for anthropometric segment `seg` at `pos` in `parent`, its long axis along `direction`."""
    body = parent.add_body()
    body.name = name
    body.pos = np.asarray(pos, dtype=float)
    direction = np.asarray(direction, dtype=float)
    diag = seg.diag_inertia()
    if abs(direction[0]) > 0.5:      # a segment along x (the foot): the axial inertia is about x
        diag = diag[[2, 0, 1]]
    set_inertia(body, seg.mass, seg.com_offset * direction, diag)
    half = 0.5 * seg.length
    center = tuple(half * direction)
    if shape == "ellipsoid":
        s = [seg.radius, seg.radius, seg.radius]
        s[int(np.argmax(np.abs(direction)))] = half
        add_geom(rig, body, Shape("ellipsoid", tuple(s), center, tuple(direction)))
    elif shape == "cylinder":
        add_geom(rig, body, Shape("cylinder", (seg.radius, half), center, tuple(direction)))
    else:
        add_geom(rig, body, Shape("cone", (seg.radius, seg.radius * taper, half), center, tuple(direction)))
    return body


def hinge(body, name, axis, joint_range, armature=0.002, damping=0.0):
    j = body.add_joint()
    j.name = name
    j.type = mujoco.mjtJoint.mjJNT_HINGE
    j.axis = np.asarray(axis, dtype=float)
    j.range = np.asarray(joint_range, dtype=float)
    j.limited = mujoco.mjtLimited.mjLIMITED_TRUE
    j.solref_limit = np.array([0.004, 1.0])
    j.armature = armature
    try:
        j.damping = np.array([damping, 0.0, 0.0])   # mujoco 4: damping is a polynomial
    except TypeError:
        j.damping = damping                        # mujoco 3.3.7 (the Intel Mac build)
    return j


def servo_actuator(spec, joint, gains, caps):
    """A position actuator on `joint`: kp and kv from `gains`; torque capped at `caps` (flexion, extension)."""
    a = spec.add_actuator()
    a.name = joint
    a.trntype = mujoco.mjtTrn.mjTRN_JOINT
    a.target = joint
    a.gaintype = mujoco.mjtGain.mjGAIN_FIXED
    a.gainprm[0] = gains.kp
    a.biastype = mujoco.mjtBias.mjBIAS_AFFINE
    a.biasprm[1] = -gains.kp
    a.biasprm[2] = -gains.kv
    a.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
    a.forcerange = np.array([-caps[1], caps[0]])
    return a


def joint_servo(spec, body_segments, joint_kind, name, wn, zeta, human, limbs=1):
    """Gains from the inertia of the distal segments about the joint, strength from the body."""
    inertia = chain_inertia(body_segments)
    g = servo.Gains(*servo.gains(inertia, wn, zeta))
    return servo_actuator(spec, name, g, limits.strength(joint_kind, human, limbs)), g


def chain_inertia(segments):
    """Inertia about the proximal joint of segments laid end to end (the straight limb)."""
    total, start = 0.0, 0.0
    for seg in segments:
        total += seg.inertia_com + seg.mass * (start + seg.com_offset) ** 2
        start += seg.length
    return total


def soft_grip(spec, name, palm, handle):
    """A hand held to a handle: MuJoCo's soft `connect` between two sites.

    A soft equality is an implicit spring and damper along each axis (solref 0.01 s, damping ratio 1): the
    paper's pair of orthogonal springs and dampers, and, being implicit, stable at the 1 ms step where an
    explicit spring of that stiffness computed in Python would need a smaller step and a call every step.
    """
    eq = spec.add_equality()
    eq.name = name
    eq.type = mujoco.mjtEq.mjEQ_CONNECT
    eq.objtype = mujoco.mjtObj.mjOBJ_SITE
    eq.name1, eq.name2 = palm, handle
    eq.solref = np.array([0.01, 1.0])
    eq.solimp = np.array([0.95, 0.99, 0.001, 0.5, 2.0])
    return eq


def compile_exact(spec):
    """The model compiled from the MJCF text that the trace will carry, so the two agree to the last digit.

    `to_xml` writes six significant digits; compiling the spec directly would simulate the unrounded
    numbers, and body positions recomputed from the trace's MJCF would drift by micrometres.
    """
    return mujoco.MjModel.from_xml_string(spec.to_xml())
