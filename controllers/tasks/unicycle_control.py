"""The unicycle's controller, as the paper gives it, with constant gains.

The wheel torque is tau = k_phi phi + k_phidot phidot + k_xdot (xdot_d - xdot), tau positive driving the
wheel forward. phi is the lean of the whole system's centre of mass about the hub, not the stem's angle:
the bent legs move the balance point to a stem angle of about -0.04 rad, which the gains read as a lean
and turn into a standing offset of tens of cm (measured_notes.md). The gains came from an LQR on a lumped
wheel-and-pendulum model (the notes); k_xdot is negative in this form: to speed up, the wheel is first
held back so the rider leans forward.

There is no hub motor: the legs make tau. Each leg takes the share 1/2 + 1/2 sin(theta) sign(tau) (theta:
its pedal's crank angle from the top, forward positive; the other leg's theta is half a turn on, so its
share is 1 - weight). The force a foot should put on its pedal is a preload P along the lower leg plus a
part lambda along the crank's tangent t, lambda chosen so the pair gives exactly the leg's share:
c x (P e + lambda t) = w tau. The hip and knee torques that put force F on the pedal through a massless
leg are the Jacobian transpose: for a hinge j with axis a_j at p_j and the foot at p_f, the foot moves
by a_j x (p_f - p_j) per radian, so tau_j = a_j . ((p_f - p_j) x F). In the lower leg's frame (f_x across,
forward; f_z along, toward the knee), with ul, ll the upper and lower leg and alpha the knee's flexion,
that is tau_knee = -ll f_x (a force along the shank passes through the knee) and
tau_hip = ll f_x + ul (f_x cos(alpha) + f_z sin(alpha)), for this model's hip about -y and knee about +y;
the paper prints the same up to the hip's sign, garbled.

The state machine only switches between position control (xdot_d = k_x (x_d - x), limited to the
maximum speed) and velocity control (xdot_d the target), following the user's schedule.
"""
import math

import mujoco
import numpy as np

from ..fsm import Machine, State, Transition
from .unicycle_model import PHASE, SIDES

K_PHI = 782.0      # N m / rad
K_PHIDOT = 229.0   # N m s / rad
K_XDOT = -168.0    # N s
K_X = 0.87         # 1/s: desired speed per metre of position error
G = 9.81
PRELOAD = 150.0
GRIP = 1.3         # across / pressing the force plan keeps to (the pedal's cradle gives up at 1.7)
PRESS_MIN = 75.0   # N: the least pressing the plan allows
GRIP = 1.3         # across / pressing the force plan keeps to (the pedal's cradle gives up at 1.7)
PRESS_MIN = 75.0   # N: the least pressing the plan allows
ACCEL = 1.0        # m/s^2: the desired speed moves toward each command at most this fast    # N along each lower leg; the notes' lowest pressing force with it was 117 N
MODES = ("position", "velocity")
COMMAND_MODE = {"x": "position", "v": "velocity"}


def command_at(plan, t):
    """(mode letter, value) in force at t; the last command holds after the plan ends."""
    end = 0.0
    for letter, value, seconds in plan:
        end += seconds
        if t < end - 1e-12:
            return letter, value
    return plan[-1][0], plan[-1][1]


class UnicycleController:
    signal_shapes = {"sig_x": (), "sig_xdot": (), "sig_x_desired": (), "sig_xdot_desired": (),
                     "sig_stem_angle": (), "sig_pedal_force": (2, 2), "sig_mode": ()}

    def __init__(self, model, data, geo, plan, max_speed, control_dt, drive="legs", posture=0.0):
        self.model, self.data, self.geo, self.dt = model, data, geo, control_dt
        self.plan, self.max_speed, self.drive, self.posture = plan, max_speed, drive, posture
        self.q = {n: model.jnt_qposadr[model.joint(n).id] for n in ("hub_x", "hub_z", "stem", "wheel_axle")}
        self.v = {n: model.jnt_dofadr[model.joint(n).id] for n in ("hub_x", "hub_z", "stem", "wheel_axle")}
        self.frame = model.body("frame").id
        self.legs = {s: self._leg_ids(s) for s in SIDES}
        self.pivot = model.actuator("seat_pivot").id
        self.hub = model.actuator("hub_motor").id if drive == "hub" else None
        self.cradle = {model.geom(f"cradle_{s}{k}").id: i for i, s in enumerate(SIDES) for k in (0, 1)} \
            if drive == "legs" else {}
        self.forces = np.zeros((2, 2))
        self.obs = {"command": plan[0][0]}
        self.x_desired, self.xdot_desired, self.tau = math.nan, 0.0, 0.0
        self.events = []
        self.machine = Machine("mode", [State(m, m) for m in MODES], [
            Transition("position", "velocity", lambda o: o["command"] == "v", "user: velocity control"),
            Transition("velocity", "position", lambda o: o["command"] == "x", "user: position control"),
        ], initial=COMMAND_MODE[plan[0][0]])
        self.machines = [self.machine]

    def _leg_ids(self, side):
        m = self.model
        return {"thigh": m.body(f"thigh_{side}").id, "shank": m.body(f"shank_{side}").id,
                "sole": m.site(f"sole_{side}").id, "pedal": m.body(f"pedal_{side}").id,
                "hip": m.actuator(f"hip_{side}").id, "knee": m.actuator(f"knee_{side}").id,
                "pelvis_q": m.jnt_qposadr[m.joint("seat_pivot").id], "phase": PHASE[side],
                "masses": (m.body(f"thigh_{side}").mass[0], m.body(f"shank_{side}").mass[0])}

    def start(self):
        """Set the posture, and the first command's controls, at t = 0."""
        self.data.ctrl[self.pivot] = self.posture
        self.control(0.0)

    # ---------------------------------------------------------------- the paper's law

    def control(self, t):
        letter, value = command_at(self.plan, t)
        self.obs["command"] = letter
        before = self.machine.current
        if self.machine.step(self.obs, t) is not None:
            self.events.append({"t": round(t, 6), "kind": "state", "machine": "mode", "from": before,
                                "to": self.machine.current})
        self.xdot_desired = self._desired_speed(value)
        self.tau = self._wheel_torque()
        if self.drive == "hub":
            self.data.ctrl[self.hub] = self.tau
            self._place_legs()
        else:
            self._drive_pedals(self.tau)

    def _desired_speed(self, value):
        """The speed the command asks for, reached at ACCEL: a step in xdot_d would ask k_xdot times
        the step of the wheel at once, more than a foot can push sideways at a dead centre."""
        if self.machine.current == "velocity":
            self.x_desired, wanted = math.nan, value
        else:
            self.x_desired = value
            error = value - self.data.qpos[self.q["hub_x"]]
            wanted = max(-self.max_speed, min(self.max_speed, K_X * error))
        step = ACCEL * self.dt
        return self.xdot_desired + max(-step, min(step, wanted - self.xdot_desired))

    def _wheel_torque(self):
        phi, phidot = self.lean()
        xdot = self.data.qvel[self.v["hub_x"]]
        return K_PHI * phi + K_PHIDOT * phidot + K_XDOT * (self.xdot_desired - xdot)

    def lean(self):
        """(phi, phidot): the whole system's centre of mass about the hub, from vertical, forward positive."""
        m, d = self.model, self.data
        mujoco.mj_subtreeVel(m, d)
        com, hub = d.subtree_com[self.frame], d.xpos[self.frame]
        dx, dz = com[0] - hub[0], com[2] - hub[2]
        vel = d.subtree_linvel[self.frame]
        vx, vz = vel[0] - d.qvel[self.v["hub_x"]], vel[2] - d.qvel[self.v["hub_z"]]
        return math.atan2(dx, dz), (dz * vx - dx * vz) / (dx * dx + dz * dz)

    def crank_angle(self, leg):
        """The leg's pedal angle from the top, forward positive (the wheel's absolute angle plus its phase)."""
        q = self.data.qpos
        return q[self.q["stem"]] + q[self.q["wheel_axle"]] + leg["phase"]

    def _drive_pedals(self, tau):
        """Each leg's share of tau, as a pedal force; what a leg cannot push goes to the other leg."""
        c = self.geo.crank
        legs = [self._lever(leg) for leg in self.legs.values()]
        # the preloads' own torque on the wheel; the shares make the rest, so the wheel gets tau
        rest = tau - sum(PRELOAD * arm_a for _, _, arm_a, _, _ in legs)
        sign = 1.0 if rest >= 0 else -1.0
        plans = []
        for leg, theta, arm_a, arm_b, _ in legs:
            lam = (0.5 + 0.5 * math.sin(theta) * sign) * rest / c      # newtons along the crank's tangent
            plans.append(pedal_force(PRELOAD + lam * arm_a / c, lam * arm_b / c, arm_a, arm_b))
        for i, j in ((0, 1), (1, 0)):                                   # a leg's shortfall to the other
            if plans[i][2] and not plans[j][2]:
                a, b, _, short = plans[j]
                lam = short / c
                a, b = a + lam * legs[i][2] / c, b + lam * legs[i][3] / c
                plans[i] = pedal_force(plans[i][0] + lam * legs[i][2] / c, plans[i][1] + lam * legs[i][3] / c,
                                       legs[i][2], legs[i][3])
        for (leg, _, _, _, ((ex, ez), (nx, nz))), (along, across, _, _) in zip(legs, plans):
            hip_torque, knee_torque = self._leg_torques(leg, along * ex + across * nx, along * ez + across * nz)
            self.data.ctrl[leg["hip"]] = hip_torque
            self.data.ctrl[leg["knee"]] = knee_torque

    def _lever(self, leg):
        """(leg, theta, A, B, axes): the wheel torque per newton pressing along the lower leg (A) and
        across it (B), A = (c x e)_y and B = (c x n)_y, with e the leg's axis from knee to foot and
        n = (-e_z, e_x) across it."""
        theta = self.crank_angle(leg)
        cx, cz = self.geo.crank * math.sin(theta), self.geo.crank * math.cos(theta)
        ex, ez = self._leg_axis(leg)
        nx, nz = -ez, ex
        return leg, theta, cz * ex - cx * ez, cz * nx - cx * nz, ((ex, ez), (nx, nz))

    def _leg_axis(self, leg):
        r = self.data.xmat[leg["shank"]]      # the shank's -z is its axis from knee to foot
        return -r[2], -r[8]

    def _leg_torques(self, leg, fx, fz):
        """Jacobian transpose of the massless leg (hip about -y, knee about +y: build.Y_FWD, Y_BACK), plus
        the torques that hold the leg's own weight, so the pedal feels F as if the leg were massless."""
        d = self.data
        foot, knee, hip = d.site_xpos[leg["sole"]], d.xpos[leg["shank"]], d.xpos[leg["thigh"]]
        moment_hip = (foot[2] - hip[2]) * fx - (foot[0] - hip[0]) * fz       # ((p_f - p_j) x F)_y
        moment_knee = (foot[2] - knee[2]) * fx - (foot[0] - knee[0]) * fz
        thigh_com, shank_com = d.xipos[leg["thigh"]], d.xipos[leg["shank"]]
        m_thigh, m_shank = leg["masses"]
        # gravity (0, 0, -g m) at a centre of mass r from the joint has the moment (r x F)_y = g m r_x
        weight_hip = G * (m_thigh * (thigh_com[0] - hip[0]) + m_shank * (shank_com[0] - hip[0]))
        weight_knee = G * m_shank * (shank_com[0] - knee[0])
        return -moment_hip + weight_hip, moment_knee - weight_knee

    # ---------------------------------------------------------------- --drive hub

    def _place_legs(self):
        """Servo set points that put each foot on its pedal (two-link inverse kinematics, knee forward)."""
        d, g = self.data, self.geo
        pitch = d.qpos[self.q["stem"]] + d.qpos[self.legs["l"]["pelvis_q"]]
        for leg in self.legs.values():
            hip, pedal = d.xpos[leg["thigh"]], d.xpos[leg["pedal"]]
            hip_q, knee_q = leg_ik(pedal[0] - hip[0], pedal[2] - hip[2], g.thigh, g.shank, pitch)
            d.ctrl[leg["hip"]] = hip_q
            d.ctrl[leg["knee"]] = knee_q

    # ---------------------------------------------------------------- the trace

    def pedal_forces(self):
        """(2, 2): each cradle's contact forces on its foot, in the lower leg's frame (across, along)."""
        d, out = self.data, self.forces
        out[:] = 0.0
        if not self.cradle or d.ncon == 0:
            return out
        con = d.contact
        for geoms, frame, adr in zip(con.geom, con.frame, con.efc_address):
            foot = 1 if geoms[1] in self.cradle else (0 if geoms[0] in self.cradle else -1)
            if foot < 0 or adr < 0:
                continue
            leg = self.cradle[geoms[foot]]
            # the normal points from geom 0 to geom 1; a positive normal force pushes geom 1 along it
            f = d.efc_force[adr] * (1.0 if foot == 1 else -1.0) * frame[:3]
            r = d.xmat[self.legs[SIDES[leg]]["shank"]]
            out[leg, 0] += f[0] * r[0] + f[1] * r[3] + f[2] * r[6]
            out[leg, 1] += f[0] * r[2] + f[1] * r[5] + f[2] * r[8]
        return out

    def signals(self):
        d, q = self.data, self.q
        return {"sig_x": d.qpos[q["hub_x"]], "sig_xdot": d.qvel[self.v["hub_x"]], "sig_x_desired": self.x_desired,
                "sig_xdot_desired": self.xdot_desired, "sig_stem_angle": d.qpos[q["stem"]],
                "sig_pedal_force": self.pedal_forces(), "sig_mode": float(self.machine.index)}


def leg_ik(dx, dz, thigh, shank, pitch):
    """(hip, knee) joint angles putting the foot at (dx, dz) from the hip, the knee forward.

    Segment angles are from straight down, forward positive: the thigh's a1 = hip - pitch (the pelvis
    pitched forward by `pitch` about +y turns its down axis back), the shank's a2 = a1 - knee.
    """
    reach = min(math.hypot(dx, dz), 0.999 * (thigh + shank))
    toward = math.atan2(dx, -dz)
    cos_knee = (thigh ** 2 + shank ** 2 - reach ** 2) / (2 * thigh * shank)   # interior angle
    cos_hip = (thigh ** 2 + reach ** 2 - shank ** 2) / (2 * thigh * reach)
    knee = math.pi - math.acos(max(-1.0, min(1.0, cos_knee)))
    a1 = toward + math.acos(max(-1.0, min(1.0, cos_hip)))
    return a1 + pitch, knee


def _within_grip(along, across, u_along, u_across):
    """How much force mu to add along the crank (which leaves the wheel's torque alone) so the foot's
    force stays inside |across| <= GRIP along; 0 when it already is, or when no mu can do it.

    `along`, `across`: the force in the lower leg's frame (across = the leg's x, here (-e_z, e_x));
    `u_along`, `u_across`: the crank's direction in that frame.
    """
    lo, hi = -math.inf, math.inf
    for side in (1.0, -1.0):          # side * (across + mu u_across) - GRIP (along + mu u_along) <= 0
        b = side * across - GRIP * along
        a = side * u_across - GRIP * u_along
        if abs(a) < 1e-12:
            if b > 0:
                return 0.0
        elif a > 0:
            hi = min(hi, -b / a)
        else:
            lo = max(lo, -b / a)
    return max(lo, min(hi, 0.0)) if lo <= hi else 0.0


def pedal_force(along, across, arm_a, arm_b):
    """(along, across, ok, shortfall): the foot's force on its pedal in the lower leg's frame, moved along
    the crank (which leaves its torque alone) until it presses at least PRESS_MIN and keeps
    |across| <= GRIP along, inside the cradle's grip. `arm_a`, `arm_b`: wheel torque per newton along and
    across. When no force on that line can, it takes the region's nearest corner, and `shortfall` is the
    torque it leaves for the other leg.
    """
    torque = along * arm_a + across * arm_b
    da, db = -arm_b, arm_a                    # the crank's direction in the leg's frame (times its length)
    lo, hi = -math.inf, math.inf
    for const, slope in ((PRESS_MIN - along, -da), (across - GRIP * along, db - GRIP * da),
                         (-across - GRIP * along, -db - GRIP * da)):
        if abs(slope) < 1e-12:                # const + slope mu <= 0
            if const > 0:
                lo, hi = math.inf, -math.inf
        elif slope > 0:
            hi = min(hi, -const / slope)
        else:
            lo = max(lo, -const / slope)
    if lo <= hi:
        mu = max(lo, min(hi, 0.0))
        return along + mu * da, across + mu * db, True, 0.0
    corners = [(PRESS_MIN, GRIP * PRESS_MIN), (PRESS_MIN, -GRIP * PRESS_MIN)]
    a, b = min(corners, key=lambda ab: abs(ab[0] * arm_a + ab[1] * arm_b - torque))
    return a, b, False, torque - (a * arm_a + b * arm_b)
