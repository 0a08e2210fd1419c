"""The pumping controller of figure 4: four states on the swing's angle and velocity, plus coasting.

Moving forward (behind and ahead of the pivot) the child leans back and extends the legs; moving backward
the arms pull the body toward the lower rod and the legs bend. The states behind-forward and
ahead-backward share the laws of their neighbours and only stop false transitions near the bottom.
The swing's phase is read from the line between the pivot and the whole system's centre of mass, a clean
signal (the top rod whips against the lower rod). Each lean starts once the swing has climbed past
`ANTICIPATE` of the last amplitude on that side and, being slow, lands at the extreme; no state is left
for an extreme within `MIN_DWELL` of entering it, nor within `START_DWELL` of the release. Coasting settles
into the middle of the two postures and holds it; pumping resumes at once in the phase the swing is in.
"""
import math

import numpy as np

from ..fsm import Machine, State, Transition
from ..servo import ServoBank
from .schedule import Commands, command_at

#: start the next lean once the swing has climbed past this fraction of the last amplitude on that side.
#: The notes switched at 0.9-0.95 with stepped set points; here a lean takes 0.55-0.8 s (see RAMP), about
#: a quarter of a period, so it starts early in the climb and lands as the swing reaches the extreme
ANTICIPATE = 0.3
#: seconds a state is held before "nears the extreme" may fire: a pose change jerks the centre of mass
#: (at release, and at each lean), which reverses its measured velocity for a few steps and would
#: otherwise pass for the extreme; the lean itself comes about 0.3 s after the bottom
MIN_DWELL = 0.15
#: the same hold after the release from rest, where the first pose change jerks the body hardest
START_DWELL = 0.5
#: seconds over which a set point moves to the new posture, on a minimum-jerk path: a child swings its
#: limbs over a good part of a second, not in a step (a stepped set point whips the light links at
#: thousands of deg/s)
RAMP = 0.55
#: per-joint ramp seconds where they differ from `RAMP`: the legs are light and far from the seat, so
#: a fast leg swing whips the shank and foot; the arms and trunk carry the pump and may move faster
JOINT_RAMP = {"hip": 0.8, "knee": 0.8, "ankle": 0.8}
#: the first move, from the release pose, is slower still, for every joint: the body starts from rest and
#: the whole swing answers it (a fast first move whips the legs and flips the hand about the wrist)
START_RAMP = 1.0
#: seconds to settle into the coasting pose (slowly, so settling neither pumps nor brakes)
COAST_RAMP = 1.5
POSTURES_DEG = {
    # joint set points in degrees, flexion positive; the shoulder is solved so the hands reach the rope.
    # Wide but inside the range of motion (limits.ROM_DEG): lying back with the legs stretched up and the
    # feet pointed, then sitting up, swinging the thighs well down (the leg swing carries most of the pump),
    # tucking the legs and pulling on the rope; the pull-in wrist is bent back to where the closed loop
    # carries it, so the hand does not snap across its range when the pose changes
    "lean_back": {"waist": -17.0, "hip": 122.0, "knee": 0.0, "ankle": -43.0, "elbow": 9.0, "wrist": 0.0},
    "pull_in": {"waist": 22.0, "hip": 48.0, "knee": 90.0, "ankle": -2.0, "elbow": 90.0, "wrist": -20.0},
}
PHASES = ("behind_forward", "ahead_forward", "ahead_backward", "behind_backward")
LAW = {"behind_forward": "lean_back", "ahead_forward": "lean_back",
       "ahead_backward": "pull_in", "behind_backward": "pull_in"}


class SwingController:
    signal_shapes = {"sig_swing_angle": (), "sig_knee": (), "sig_knee_desired": (), "sig_elbow": (),
                     "sig_elbow_desired": (), "sig_command": ()}

    def __init__(self, model, data, schedule, postures, rng, variation=0.0, control_dt=0.01):
        self.model, self.data, self.schedule = model, data, schedule
        self.commands = Commands(schedule)
        self.postures, self.rng, self.variation, self.dt = postures, rng, variation, control_dt
        self.servos = ServoBank(model, data, list(postures["lean_back"]))
        self._ramp = None  # [(actuator id, set point at the start, target, seconds)] while moving
        self._ramp_start = 0.0
        self.pivot = data.body("frame").xpos[[0, 2]].tolist()   # the frame is fixed: its pivot never moves
        self.q = {n: model.jnt_qposadr[model.joint(n).id] for n in ("swing_pivot", "knee", "elbow")}
        self.a = {n: model.actuator(n).id for n in ("knee", "elbow")}
        self.amp = {"front": None, "back": None}
        self._side, self._reach = None, 0.0   # the side the swing is on, and how far it has gone there
        self.phi_prev = None
        self.obs = {"phi": 0.0, "phidot": 0.0, "t": 0.0, "in_state": 0.0, "command": "pump"}
        self._since = 0.0  # when the current state was entered
        self.events = []
        self.machine = self._machine()
        self.machines = [self.machine]

    def _machine(self):
        states = [State(p, LAW[p]) for p in PHASES] + [State("coast", None)]
        front = lambda: ANTICIPATE * self.amp["front"] if self.amp["front"] else np.inf
        back = lambda: ANTICIPATE * self.amp["back"] if self.amp["back"] else np.inf
        settled = lambda o: o["in_state"] > MIN_DWELL and o["t"] > START_DWELL
        at_front = lambda o: settled(o) and (o["phidot"] < 0 or o["phi"] > front())
        at_back = lambda o: settled(o) and (o["phidot"] > 0 or o["phi"] < -back())
        coast = lambda o: o["command"] == "coast"
        pump = [
            Transition("behind_forward", "ahead_forward", lambda o: o["phi"] > 0, "passes the bottom"),
            Transition("ahead_forward", "ahead_backward", at_front, "nears the front extreme"),
            Transition("ahead_backward", "behind_backward", lambda o: o["phi"] < 0, "passes the bottom"),
            Transition("behind_backward", "behind_forward", at_back, "nears the back extreme"),
        ]
        # coasting starts at the next extreme, where the next lean would have begun: the body has finished
        # its last move there, so the pose it holds adds nothing (cutting a lean short mid-swing would)
        to_coast = [Transition("ahead_forward", "coast", lambda o: coast(o) and at_front(o), "user: coast"),
                    Transition("behind_backward", "coast", lambda o: coast(o) and at_back(o), "user: coast")]
        # pumping resumes at once, in the phase the swing is in: waiting for the next extreme would lose the
        # half-cycle in progress, and the first extremes after a coast must already gain
        resume = lambda o: o["command"] == "pump"
        from_coast = [
            Transition("coast", "ahead_forward", lambda o: resume(o) and o["phi"] >= 0 and o["phidot"] >= 0,
                       "user: pump"),
            Transition("coast", "ahead_backward", lambda o: resume(o) and o["phi"] >= 0 and o["phidot"] < 0,
                       "user: pump"),
            Transition("coast", "behind_backward", lambda o: resume(o) and o["phi"] < 0 and o["phidot"] < 0,
                       "user: pump"),
            Transition("coast", "behind_forward", lambda o: resume(o) and o["phi"] < 0 and o["phidot"] >= 0,
                       "user: pump"),
        ]
        return Machine("pump", states, to_coast + pump + from_coast, initial=PHASES[0])

    def start(self, start_angle):
        """Enter the phase the swing starts in, released from rest at `start_angle`."""
        phase = "ahead_backward" if start_angle > 0 else "behind_forward"
        self.machine.force(phase, 0.0)
        self._apply(self.machine.state)

    def _observe(self, t):
        cx, _, cz = self.data.subtree_com[1].tolist()  # the frame's subtree: rods and child
        phi = math.atan2(cx - self.pivot[0], self.pivot[1] - cz)
        phidot = 0.0 if self.phi_prev is None else (phi - self.phi_prev) / self.dt
        self.phi_prev = phi
        o = self.obs
        o["phi"], o["phidot"], o["command"] = phi, phidot, self.commands.at(t)
        o["t"], o["in_state"] = t, t - self._since
        return o

    def _track_amplitude(self, o):
        """The last amplitude on each side: the farthest the swing went there, kept when it crosses the
        bottom (coasting included, so the first lean after a coast is timed right)."""
        side = "front" if o["phi"] > 0 else "back"
        if side != self._side:
            if self._side is not None:
                self.amp[self._side] = self._reach
            self._side, self._reach = side, 0.0
        self._reach = max(self._reach, abs(o["phi"]))

    def control(self, t):
        self._advance_ramp(t)
        o = self._observe(t)
        self._track_amplitude(o)
        before = self.machine.current
        new = self.machine.step(o, t)
        if new is None:
            return
        self._since = t
        if new.name == "coast":
            self._coast(t)
        self.events.append({"t": round(t, 6), "kind": "state", "machine": "pump", "from": before, "to": new.name})
        self._apply(new, t)

    def _coast(self, t):
        """Settle into the middle of the two postures and hold it: the swing then hangs where it hangs on
        average while pumping, so resuming does not shift the middle of its oscillation."""
        mid = {k: 0.5 * (self.postures["lean_back"][k] + self.postures["pull_in"][k]) for k in self.servos.ids}
        ctrl = self.data.ctrl
        self._ramp = [(i, float(ctrl[i]), mid[name], COAST_RAMP) for name, i in self.servos.ids.items()]
        self._ramp_start = t

    def _apply(self, state, t=0.0):
        if state.law is None:
            return
        target = dict(self.postures[state.law])
        if self.variation > 0:
            jitter = self.rng.normal(0.0, np.radians(3.0) * self.variation, len(target))
            target = {k: v + j for (k, v), j in zip(target.items(), jitter)}
        ctrl = self.data.ctrl
        self._ramp = [(i, float(ctrl[i]), float(target[name]),
                       START_RAMP if t < START_DWELL else JOINT_RAMP.get(name, RAMP))
                      for name, i in self.servos.ids.items()]
        self._ramp_start = t
        self._advance_ramp(t)

    def _advance_ramp(self, t):
        """Move the set points along the minimum-jerk path s^3 (10 - 15 s + 6 s^2) toward the posture.

        Plain floats, joint by joint: on seven numbers this is cheaper than numpy's per-call cost, and it
        runs at every control tick."""
        if self._ramp is None:
            return
        ctrl, elapsed, done = self.data.ctrl, t - self._ramp_start, True
        for i, begin, goal, duration in self._ramp:
            s = min(1.0, max(0.0, elapsed / duration))
            ctrl[i] = begin + (goal - begin) * (s * s * s * (10.0 - 15.0 * s + 6.0 * s * s))
            done = done and s >= 1.0
        if done:
            self._ramp = None

    derived_signals = ("sig_swing_angle", "sig_knee", "sig_knee_desired", "sig_elbow", "sig_elbow_desired",
                       "sig_command")

    def signals(self):
        return {}

    def derive(self, arrays):
        """The figure 5 signals, computed from the recorded state after the run (cheaper than per sample)."""
        q, a, qpos, ctrl = self.q, self.a, arrays["qpos"], arrays["ctrl"]
        pumping = np.array([command_at(self.schedule, t) == "pump" for t in arrays["t"]], dtype=float)
        return {"sig_swing_angle": qpos[:, q["swing_pivot"]], "sig_knee": qpos[:, q["knee"]],
                "sig_knee_desired": ctrl[:, a["knee"]], "sig_elbow": qpos[:, q["elbow"]],
                "sig_elbow_desired": ctrl[:, a["elbow"]], "sig_command": pumping}
