"""The unicycle's controller, as the paper gives it, with constant gains.

The wheel torque is tau = k_phi phi + k_phidot phidot + k_xdot (xdot_d - xdot), tau positive driving the
wheel forward. phi is the lean of the whole system's centre of mass about the hub, not the stem's angle:
the bent legs move the balance point to a stem angle of about -0.04 rad, which the gains read as a lean
and turn into a standing offset of tens of cm (measured_notes.md). k_xdot is negative in this form: to
speed up, the wheel is first held back so the rider leans forward.

There is no hub motor: the legs make tau. A preload P presses along each lower leg; the preloads' own
torque on the wheel is taken off tau, and each leg takes the share 1/2 + 1/2 sin(theta) sign(rest) of the
rest (theta: its pedal's crank angle from the top, forward positive; the other pedal is half a turn on, so
its share is 1 - weight), pushed along its crank's tangent. A foot can only press, and only push sideways
so far (the cradle, unicycle_model), so a planned force is then slid along its crank, which changes no
torque, to the nearest force that presses at least PRESS_MIN with |across| <= GRIP along; what a leg
cannot push at all (the top leg near dead centre, its shank steep) goes to the other leg.

The hip and knee torques that put force F on the pedal through a massless leg are the Jacobian transpose:
for a hinge j with axis a_j at p_j and the foot at p_f, the foot moves by a_j x (p_f - p_j) per radian, so
tau_j = a_j . ((p_f - p_j) x F). In the lower leg's frame (f_x across, forward; f_z along, toward the
knee), with ul, ll the upper and lower leg and alpha the knee's flexion, that is tau_knee = -ll f_x (a
force along the shank passes through the knee) and tau_hip = ll f_x + ul (f_x cos(alpha) + f_z sin(alpha))
for this model's hip about -y and knee about +y; the paper prints the same up to the hip's sign, garbled.
The legs here have mass, so each also holds its own weight, and the pedal feels F.

The state machine only switches between position control (xdot_d = k_x (x_d - x), limited to the maximum
speed) and velocity control (xdot_d the target), following the user's schedule.
"""
import math

import mujoco
import numpy as np

from ..fsm import Machine, State, Transition
from .unicycle_model import PHASE, SIDES, leg_ik

# Gains: the poles of the lumped wheel-and-pendulum model of the default rider (77 kg above the wheel,
# its centre of mass 0.77 m over the hub, 10.6 kg m^2 about it) placed at -12, -3.5 and -2.4 +- 0.6i.
# The notes' LQR gains (548, 144, -84, 0.8) are that model's poles at -12, -3.0 and -1.36 +- 1.18i: they
# ride, but overshoot every target by 4 cm, which leaves "x=3:8" 1 cm of its 5 cm three seconds later.
K_PHI = 782.0      # N m / rad
K_PHIDOT = 229.0   # N m s / rad
K_XDOT = -168.0    # N s
K_X = 0.87         # 1/s: desired speed per metre of position error
ACCEL = 1.0        # m/s^2: xdot_d moves to a new command at most this fast (a step would ask k_xdot times
                   # it of the wheel at once, more than a foot at dead centre can push)
PRELOAD = 150.0    # N along each lower leg; the notes' lowest pressing force with it was 117 N
PRESS_MIN = 75.0   # N: the least pressing a planned pedal force may have
GRIP = 1.3         # the most across force per pressing force planned (the cradle holds up to 1.7)
G = 9.81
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

    def __init__(self, model, data, geo, plan, max_speed, control_dt, drive="legs"):
        self.model, self.data, self.geo, self.dt = model, data, geo, control_dt
        self.plan, self.max_speed, self.drive = plan, max_speed, drive
        joints = ("hub_x", "hub_z", "stem", "wheel_axle", "seat_pivot")
        self.q = {n: model.jnt_qposadr[model.joint(n).id] for n in joints}
        self.v = {n: model.jnt_dofadr[model.joint(n).id] for n in joints}
        self.frame = model.body("frame").id
        self.legs = [self._leg_ids(s) for s in SIDES]
        self.hub = model.actuator("hub_motor").id if drive == "hub" else None
        # each sole's force sensor reads (x across, y, z along): keep x and z, left then right
        self.sensors = np.array([model.sensor_adr[model.sensor(f"pedal_force_{s}").id] + k for s in SIDES
                                 for k in (0, 2)]) if drive == "legs" else None
        self.obs = {"command": plan[0][0]}
        letter, value = plan[0][:2]   # the trace's first sample comes before the first control step
        self.x_desired, self.xdot_desired, self.tau = (value if letter == "x" else math.nan), 0.0, 0.0
        self.desired_log = [(-math.inf, self.x_desired, self.xdot_desired)]  # (t, x_d, xdot_d) per control tick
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
                "phase": PHASE[side],
                "masses": (float(m.body(f"thigh_{side}").mass[0]), float(m.body(f"shank_{side}").mass[0]))}

    # ---------------------------------------------------------------- the paper's law

    def control(self, t):
        d = self.data
        letter, value = command_at(self.plan, t)
        self.obs["command"] = letter
        before = self.machine.current
        if self.machine.step(self.obs, t) is not None:
            self.events.append({"t": round(t, 6), "kind": "state", "machine": "mode", "from": before,
                                "to": self.machine.current})
        q, v = d.qpos.tolist(), d.qvel.tolist()     # plain floats: Python's arithmetic on them is fast
        self.xdot_desired = self._desired_speed(value, q[self.q["hub_x"]])
        self.desired_log.append((t, self.x_desired, self.xdot_desired))
        phi, phidot = self.lean(v)
        self.tau = K_PHI * phi + K_PHIDOT * phidot + K_XDOT * (self.xdot_desired - v[self.v["hub_x"]])
        if self.drive == "hub":
            d.ctrl[self.hub] = self.tau
            self._place_legs()
        else:
            self._drive_pedals(self.tau, q[self.q["stem"]] + q[self.q["wheel_axle"]])

    def _desired_speed(self, value, x):
        if self.machine.current == "velocity":
            self.x_desired, wanted = math.nan, value
        else:
            self.x_desired = value
            wanted = max(-self.max_speed, min(self.max_speed, K_X * (value - x)))
        step = ACCEL * self.dt
        return self.xdot_desired + max(-step, min(step, wanted - self.xdot_desired))

    def lean(self, v):
        """(phi, phidot): the whole system's centre of mass about the hub, from vertical, forward positive."""
        m, d = self.model, self.data
        mujoco.mj_subtreeVel(m, d)
        (cx, _, cz), (hx, _, hz) = d.subtree_com[self.frame].tolist(), d.xpos[self.frame].tolist()
        vx, _, vz = d.subtree_linvel[self.frame].tolist()
        dx, dz = cx - hx, cz - hz
        vx, vz = vx - v[self.v["hub_x"]], vz - v[self.v["hub_z"]]
        return math.atan2(dx, dz), (dz * vx - dx * vz) / (dx * dx + dz * dz)

    def _drive_pedals(self, tau, wheel):
        c, d = self.geo.crank, self.data
        frames = [self._frames(leg) for leg in self.legs]
        levers = [self._lever(wheel + leg["phase"], f[3]) for leg, f in zip(self.legs, frames)]
        rest = tau - sum(PRELOAD * arm_a for _, arm_a, _, _ in levers)     # what the preloads leave
        sign = 1.0 if rest >= 0 else -1.0
        plans = []
        for theta, arm_a, arm_b, _ in levers:
            lam = (0.5 + 0.5 * math.sin(theta) * sign) * rest / c          # N along the crank's tangent
            plans.append(pedal_force(PRELOAD + lam * arm_a / c, lam * arm_b / c, arm_a, arm_b))
        for i, j in ((0, 1), (1, 0)):                                       # a shortfall to the other leg
            if plans[i][2] and not plans[j][2]:
                lam, (_, arm_a, arm_b, _) = plans[j][3] / c, levers[i]
                plans[i] = pedal_force(plans[i][0] + lam * arm_a / c, plans[i][1] + lam * arm_b / c, arm_a, arm_b)
        ctrl = d.ctrl
        for leg, f, (_, _, _, (ex, ez)), (along, across, _, _) in zip(self.legs, frames, levers, plans):
            # across is along n = (-e_z, e_x)
            ctrl[leg["hip"]], ctrl[leg["knee"]] = leg_torques(leg["masses"], along * ex - across * ez,
                                                              along * ez + across * ex, f)

    def _frames(self, leg):
        """(hip, knee, foot, shank's rotation, thigh's and shank's centres of mass) as plain lists."""
        d = self.data
        return (d.xpos[leg["thigh"]].tolist(), d.xpos[leg["shank"]].tolist(), d.site_xpos[leg["sole"]].tolist(),
                d.xmat[leg["shank"]].tolist(), d.xipos[leg["thigh"]].tolist(), d.xipos[leg["shank"]].tolist())

    def _lever(self, theta, r):
        """(theta, A, B, e): the wheel torque per newton a foot presses along its lower leg (A) and pushes
        across it (B), A = (c x e)_y and B = (c x n)_y, with e the leg's axis from knee to foot, n = (-e_z, e_x)
        across it, and theta the pedal's angle (the wheel's absolute angle plus its phase)."""
        cx, cz = self.geo.crank * math.sin(theta), self.geo.crank * math.cos(theta)
        ex, ez = -r[2], -r[8]                                                # the shank's -z: knee to foot
        return theta, cz * ex - cx * ez, -cz * ez - cx * ex, (ex, ez)

    def _place_legs(self):
        """--drive hub: servo set points that put each foot on its pedal (inverse kinematics)."""
        d, g = self.data, self.geo
        pitch = d.qpos[self.q["stem"]] + d.qpos[self.q["seat_pivot"]]
        for leg in self.legs:
            hip, pedal = d.xpos[leg["thigh"]], d.xpos[leg["pedal"]]
            d.ctrl[leg["hip"]], d.ctrl[leg["knee"]] = leg_ik(pedal[0] - hip[0], pedal[2] - hip[2], g, pitch)

    # ---------------------------------------------------------------- the trace

    derived_signals = tuple(signal_shapes)

    def signals(self):
        return {}

    def derive(self, arrays):
        """The contract's signals from the recorded state, after the run (cheaper than at every sample).

        The pedal forces are the model's force sensors at the soles: a sensor reports the force the child
        (the massless foot) puts on its parent, so the pedal's push on the foot is its negative, read in
        the sole's frame, which is the lower leg's (x across, z along). The desired values hold from one
        control tick to the next; a sample at a tick comes before that tick's control.
        """
        qpos, qvel, t = arrays["qpos"], arrays["qvel"], arrays["t"]
        ticks = np.array([row[0] for row in self.desired_log])
        held = np.array([row[1:] for row in self.desired_log])[np.searchsorted(ticks, t, side="left") - 1]
        forces = np.zeros((len(t), 2, 2))
        if self.sensors is not None:
            forces.reshape(len(t), 4)[:] = -arrays["sensordata"][:, self.sensors]
        return {"sig_x": qpos[:, self.q["hub_x"]], "sig_xdot": qvel[:, self.v["hub_x"]],
                "sig_x_desired": held[:, 0], "sig_xdot_desired": held[:, 1], "sig_stem_angle": qpos[:, self.q["stem"]],
                "sig_pedal_force": forces, "sig_mode": arrays["state_mode"].astype(float)}


def leg_torques(masses, fx, fz, frames):
    """Hip and knee torques putting (fx, fz) on the pedal: J^T F of the massless leg (hip about -y, knee
    about +y: build.Y_FWD, Y_BACK), plus what holds the leg's own weight (`frames` from _frames)."""
    (hx, _, hz), (kx, _, kz), (px, _, pz), _, thigh_com, shank_com = frames
    moment_hip = (pz - hz) * fx - (px - hx) * fz       # ((p_f - p_j) x F)_y
    moment_knee = (pz - kz) * fx - (px - kx) * fz
    m_thigh, m_shank = masses
    # gravity (0, 0, -g m) at a centre of mass r from the joint has the moment (r x F)_y = g m r_x
    weight_hip = G * (m_thigh * (thigh_com[0] - hx) + m_shank * (shank_com[0] - hx))
    weight_knee = G * m_shank * (shank_com[0] - kx)
    return -moment_hip + weight_hip, moment_knee - weight_knee


def pedal_force(along, across, arm_a, arm_b):
    """(along, across, made, shortfall): a foot's planned force in its lower leg's frame, slid along the
    crank (direction (-B, A) there, no torque) to the nearest point that presses at least PRESS_MIN with
    |across| <= GRIP along. When that line misses the region it takes the region's corner nearest in
    torque, `made` is False, and `shortfall` is the torque left for the other leg."""
    torque = along * arm_a + across * arm_b
    da, db = -arm_b, arm_a
    lo, hi = -math.inf, math.inf
    for const, slope in ((PRESS_MIN - along, -da), (across - GRIP * along, db - GRIP * da),
                         (-across - GRIP * along, -db - GRIP * da)):   # each: const + slope mu <= 0
        if abs(slope) < 1e-12:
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
