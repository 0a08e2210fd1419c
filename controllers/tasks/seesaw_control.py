"""The riders' controllers of figure 7: one state machine per rider, flight, compression and extension.

Flight -> compression when the foot touches the ground, compression -> extension when the knee begins to
extend, extension -> flight when the foot leaves the ground. In flight the leg moves to its touchdown
posture on stiff servos; in compression the knee becomes a soft spring about its touchdown angle, which
stores the plank's energy so the system bounces passively; in extension the spring's rest angle moves
toward a straight knee by the rider's `extension` (0..1) times `KNEE_STROKE`, which adds energy to the
bounce. The two machines never look at each other: they alternate because the plank does.
"""
import numpy as np

from ..fsm import Machine, State, Transition
from ..servo import Gains, ServoBank

STATES = ("flight", "compression", "extension")
MACHINES = {"L": "rider_left", "R": "rider_right"}   # one machine per rider prefix
#: N: the sole's normal force that counts as touching (the contact's spring is stretched by about 1 mm)
TOUCH_FORCE = 1.0
#: rad/s: knee extension speed that counts as "begins to extend" (noise on the spring is far below it)
KNEE_TURN = 0.05
#: rad: how far extension = 1 moves the knee spring's rest angle (toward straight)
KNEE_STROKE = np.radians(60.0)
#: the spread of one push's extension at --variation 1 (a standard deviation, in extension units)
PUSH_SPREAD = 0.1


class Rider:
    """One rider's machine and the servos it drives; `prefix` is "L" or "R"."""

    def __init__(self, model, data, prefix, posture, spring, extension, events, rng=None, variation=0.0):
        self.prefix, self.data, self.posture, self.extension, self.events = prefix, data, posture, extension, events
        self.rng, self.variation = rng, variation
        self.spring = spring
        self.sensordata, self.qvel = data.sensordata, data.qvel   # views into MjData, read every tick
        names = [f"{prefix}_{j}" for j in posture]
        self.servos = ServoBank(model, data, names)
        knee = model.joint(f"{prefix}_knee")
        self.knee_q, self.knee_v = int(model.jnt_qposadr[knee.id]), int(model.jnt_dofadr[knee.id])
        self.touch = int(model.sensor_adr[model.sensor(f"{prefix}_touch").id])
        actuator = model.actuator(f"{prefix}_knee").id
        self.stiff = Gains(float(model.actuator_gainprm[actuator, 0]), float(-model.actuator_biasprm[actuator, 2]))
        self.obs = {"touch": 0.0, "knee_v": 0.0}
        self.machine = Machine(MACHINES[prefix], [State(s, s) for s in STATES], self._transitions(), initial="flight")

    @staticmethod
    def _transitions():
        return [
            Transition("flight", "compression", lambda o: o["touch"] > TOUCH_FORCE, "the foot touches the ground"),
            Transition("compression", "extension", lambda o: o["knee_v"] < -KNEE_TURN, "the knee begins to extend"),
            Transition("extension", "flight", lambda o: o["touch"] <= 0.0, "the foot leaves the ground"),
        ]

    def start(self):
        self._apply("flight")

    def control(self, t):
        o = self.obs
        o["touch"] = self.sensordata[self.touch]
        o["knee_v"] = self.qvel[self.knee_v]
        before = self.machine.current
        new = self.machine.step(o, t)
        if new is None:
            return
        self.events.append({"t": round(t, 6), "kind": "state", "machine": self.machine.name, "from": before,
                            "to": new.name})
        self._apply(new.law)

    def _apply(self, law):
        """The state's control law: the posture's set points, and the knee's gains and rest angle."""
        p, knee = self.prefix, f"{self.prefix}_knee"
        self.servos.apply({f"{p}_{j}": q for j, q in self.posture.items()})
        if law == "flight":
            self.servos.set_gains(knee, self.stiff)
            return
        self.servos.set_gains(knee, self.spring)
        if law == "extension":
            self.servos.set_point(knee, self.posture["knee"] - self.push() * KNEE_STROKE)

    def push(self):
        """This push's extension: the rider's own, varied from push to push when asked (seeded)."""
        if self.variation <= 0:
            return self.extension
        return float(np.clip(self.rng.normal(self.extension, PUSH_SPREAD * self.variation), 0.0, 1.0))


class SeesawController:
    """Both riders' machines, and the contract's seesaw signals (index 0 the left rider, 1 the right)."""

    signal_shapes = {"sig_plank_angle": (), "sig_contact": (2,), "sig_knee": (2,)}

    def __init__(self, model, data, postures, springs, extensions, rng=None, variation=0.0):
        """`postures`, `springs` and `extensions` are keyed by rider prefix, "L" then "R"."""
        self.data = data
        self.events = []
        self.riders = [Rider(model, data, p, postures[p], springs[p], extensions[p], self.events, rng, variation)
                       for p in ("L", "R")]
        self.machines = [r.machine for r in self.riders]
        self.plank = int(model.jnt_qposadr[model.joint("plank_pivot").id])

    def start(self):
        for r in self.riders:
            r.start()

    def control(self, t):
        for r in self.riders:
            r.control(t)

    derived_signals = tuple(signal_shapes)

    def signals(self):
        return {}

    def derive(self, arrays):
        """The contract's signals from the recorded state and touch sensors, after the run (cheaper than
        at every sample): the plank's angle, each foot on the ground, each knee."""
        qpos, touch = arrays["qpos"], arrays["sensordata"]
        return {"sig_plank_angle": qpos[:, self.plank],
                "sig_contact": np.stack([touch[:, r.touch] > TOUCH_FORCE for r in self.riders], axis=1).astype(float),
                "sig_knee": np.stack([qpos[:, r.knee_q] for r in self.riders], axis=1)}
