"""Juggling (the paper's figures 8 and 9): cascade, shower, fountain, any vanilla siteswap, transitions."""
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from .. import bodies
from ..errors import InputError
from ..sim import Scenario
from ..staged import drive
from . import juggle_ik as ik
from . import juggle_model
from . import juggle_patterns as jp
from . import juggle_rehearsal as rehearsal
from .common import check_range, check_seconds
from .juggle_control import AVOID_SHIFTS, CLEAR, JuggleController
from .juggle_events import outcome  # noqa: F401 (the task's summary of a finished run, tasks.outcome)
from .juggle_model import BALL_RADIUS, SEAT
from .juggle_plan import flight, throw_velocity
from .juggle_program import Program, hand_of
from .juggle_scatter import Scatter

CONTROL_DT = 0.01     # re-plan and servo targets at 100 Hz (the notes: every 10 ms is enough)
FIRST_THROW = 0.3     # s: the right hand's first throw, from rest
DEFAULT_SECONDS = 60.0
HOLD_FINGERS = 100.0  # deg: finger and thumb resting on a held ball at the start


@dataclass(frozen=True)
class Settings:
    seconds: float = None
    pattern: str = None
    schedule: str = None
    dwell: float = None
    flight: float = None
    height: float = 1.75
    mass: float = 75.0
    variation: float = 0.0
    seed: int = 0

    def resolved(self):
        """Validated settings: the pattern (or schedule) checked, `seconds` filled in."""
        if self.pattern is not None and self.schedule is not None:
            raise InputError("--schedule", self.schedule, "give --pattern or --schedule, not both")
        plan = parse_schedule(self.schedule, self.dwell, self.flight) if self.schedule else None
        pattern = None if plan else (self.pattern if self.pattern is not None else "cascade")
        if pattern is not None:
            jp.resolve(pattern, self.dwell, self.flight)
        if self.seconds is not None:
            seconds = self.seconds
        else:
            seconds = sum(s for _, s in plan) if plan else DEFAULT_SECONDS
        check_seconds(seconds)
        bodies.check_human(self.height, self.mass)
        variation = check_range("--variation", self.variation, 0, 1, "a number, 0 for none")
        return Settings(float(seconds), None if pattern is None else str(pattern).strip().lower(),
                        self.schedule and ",".join(f"{p.name}:{s:g}" for p, s in plan), self.dwell, self.flight,
                        float(self.height), float(self.mass), variation, int(self.seed))


OPTIONS = [
    ("--pattern", "pattern", str, "cascade, shower, fountain (siteswap 4440) or a vanilla siteswap such as 531"),
    ("--schedule", "schedule", str, 'patterns with durations in seconds, e.g. "cascade:15,shower:15,fountain:15"'),
    ("--dwell", "dwell", float, "seconds a ball stays in the hand (default: the pattern's)"),
    ("--flight", "flight", float, "seconds of flight of the pattern's average throw (Shannon's F)"),
    ("--height", "height", float, "the juggler's height in metres (default 1.75)"),
    ("--mass", "mass", float, "the juggler's mass in kg (default 75)"),
    ("--variation", "variation", float, "0..1: seeded scatter of each throw's aim and height, so no two are alike"),
]


def parse_schedule(text, dwell=None, flight=None):
    """[(Pattern, seconds)] from "name:seconds,..."; every pattern with the same number of balls."""
    allowed = ('patterns with durations, e.g. "cascade:15,shower:15,fountain:15" '
               '(cascade, shower, fountain or siteswaps)')
    out = []
    for part in str(text).split(","):
        name, sep, dur = part.strip().partition(":")
        try:
            seconds = float(dur)
        except ValueError:
            seconds = math.nan
        if not sep or not name.strip() or not (math.isfinite(seconds) and seconds > 0):
            raise InputError("--schedule", text, f"{part.strip()!r} is not a pattern with a duration; {allowed}")
        try:
            out.append((jp.resolve(name, dwell, flight, option="--schedule"), seconds))
        except InputError as e:
            if e.option != "--schedule":
                raise
            raise InputError("--schedule", text, f"{name.strip()!r} is not a pattern ({e.allowed})") from None
    if len({p.balls for p, _ in out}) > 1:
        raise InputError("--schedule", text, "every pattern in a schedule needs the same number of balls")
    return out


def scenario(settings):
    """The juggle `settings` ask for, rehearsed first (juggle_rehearsal): a single pattern left at its default
    timing juggles at the first tempo near it that keeps every ball, a timing the user gave (a dwell, a
    flight) in the first of the juggler's ways that keeps every ball at it, and a schedule in the first of
    those ways at its patterns' timings, or, at their own, at the first tempo near them."""
    return drive(scenario_steps(settings))


def scenario_steps(settings):
    """scenario, as a generator (staged): yields the rehearsal's trials, returns the Scenario."""
    s = settings.resolved()
    if s.schedule:
        plan = parse_schedule(s.schedule, s.dwell, s.flight)
        step, way, tried = yield from rehearsal.rehearse(
            lambda step, way: _build(s, _shifted(plan, step), **way), None, s.dwell is None and s.flight is None,
            schedule=[p for p, _ in plan])
        return _build(s, _shifted(plan, step), tried, **way)
    pattern = jp.resolve(s.pattern, s.dwell, s.flight)
    own_timing = s.dwell is None and s.flight is None
    pattern, way, tried = yield from rehearsal.rehearse(lambda p, way: _build(s, [(p, s.seconds)], **way), pattern,
                                                        own_timing)
    return _build(s, [(pattern, s.seconds)], tried, **way)


def _shifted(plan, step):
    """A schedule's plan with `step` seconds added to every pattern's beat and dwell (rehearsal.shifted)."""
    return [(rehearsal.shifted(p, step), seconds) for p, seconds in plan]


def _build(s, plan, rehearsed=(), ahead=False, avoid_early=False):
    """The scenario of resolved settings `s` juggling `plan` ([(Pattern, seconds)]), with the tempos
    `rehearsed` before it (juggle_rehearsal.rehearse) in its meta, its arms' feed-forward formed `ahead`
    (JuggleController._feed_forward_ahead) or at the tick's start, and its collision avoidance looking as
    each carry is planned too (`avoid_early`, juggle_hand.Hand._avoid_early) or at the push alone."""
    patterns, index = _unique([jp.sized(p, s.height) for p, _ in plan])
    n_balls = patterns[0].balls
    spec, rig, geo = juggle_model.build(bodies.adult(s.height, s.mass), n_balls)
    model = spec.compile()
    data = mujoco.MjData(model)
    program = Program(patterns, current=index[0])
    ctrl = JuggleController(model, data, geo, program, n_balls, CONTROL_DT,
                            Scatter(np.random.default_rng(s.seed), s.variation), ahead=ahead,
                            avoid_early=avoid_early)
    ctrl.schedule = _switch_times(plan, index)
    start(model, data, ctrl, geo)
    params = {"seconds": s.seconds, "pattern": s.pattern, "schedule": s.schedule, "dwell": s.dwell,
              "flight": s.flight, "height": s.height, "mass": s.mass, "variation": s.variation}
    meta = {"patterns": [p.name for p in patterns],
            "pattern_timing": [{"name": p.name, "siteswap": "".join(map(str, p.values)), "beat": p.beat,
                                "dwell": p.dwell, "flight": p.flight} for p in patterns],
            "rehearsal": list(rehearsed), "feed_forward": "ahead" if ahead else "start",
            "avoidance": "carry" if avoid_early else "push"}
    return Scenario("juggle", params, spec, model, data, ctrl, CONTROL_DT, s.seconds, s.seed, rig, extra_meta=meta)


def _unique(patterns):
    names, out, index = {}, [], []
    for p in patterns:
        if p.name not in names:
            names[p.name] = len(out)
            out.append(p)
        index.append(names[p.name])
    return out, index


def _switch_times(plan, index):
    t, out = 0.0, []
    for (_, seconds), i in zip(plan, index):
        out.append((t, i))
        t += seconds
    return out[1:]


def start(model, data, ctrl, geo):
    """Beat 0 at FIRST_THROW (or later, juggle_program.AIR_MEET): one ball resting in each hand, the others in
    the air on their way (a first 6 too, juggle_program.AIR_HIGHEST)."""
    held, air = ctrl.program.start(FIRST_THROW)
    mujoco.mj_resetData(model, data)
    dt = model.opt.timestep
    for side in (0, 1):
        beat = 1 - side                    # the right hand throws beat 0, the left beat 1
        hand = ctrl.hands[side]
        fingers = model.actuator_trnid[ctrl.fingers_act[side], 0]
        if beat in held:
            ball = held[beat]
            ctrl.rec.hold(ball, side)
            palm = hand.start_holding(beat, ball)
            _place(model, data, ctrl, ball, palm + np.array([0, 0, SEAT]), np.zeros(3))
            data.qpos[model.jnt_qposadr[fingers]] = np.radians(HOLD_FINGERS)
        else:
            palm = np.array(jp.rest_point(side, ctrl.program.patterns[0].size))
            hand.start_empty(beat - 2, palm)
            data.qpos[model.jnt_qposadr[fingers]] = np.radians(hand.grip().open)
        data.qpos[ctrl.arm_qpos[side]] = ik.solve(geo, palm, side)[0]
    placed = []
    for ball, thrown, target in air:
        lift = np.array([0, 0, SEAT])
        pat = ctrl.program.patterns[thrown.pattern]
        p0 = np.array(jp.release_point(pat, hand_of(thrown.k), thrown.value, thrown.value)) + lift
        p0, v0 = _clear_start(placed, p0, thrown, np.array(target.catch_point) + lift, target.catch_time, dt)
        placed.append((thrown.t, p0, v0, target.catch_time))
        tau = -thrown.t
        _place(model, data, ctrl, ball, flight(p0, v0, tau, dt), v0 + np.array([0, 0, -9.81]) * tau)
        ctrl.planned[ball] = (thrown.t, p0, v0)
        ctrl.released[ball] = thrown.t
        ctrl.bound[ball] = target.k
        ctrl.rec.catch_due[ball] = target.catch_time
    mujoco.mj_forward(model, data)
    bias = data.qfrc_bias[ctrl.arm_dof]
    data.act[ctrl.act_adr] = data.qpos[ctrl.arm_qpos.ravel()] + bias / ctrl.kp
    data.ctrl[:] = 0.0
    for side in (0, 1):
        # finger and thumb set points start where the fingers are, and close at the grip's own pace: the
        # ball placed in a hand is seated already, so it needs no grab (Hand._rest asked for one)
        acts = ctrl.fingers_act[side]
        data.act[model.actuator_actadr[acts]] = data.qpos[model.jnt_qposadr[model.actuator_trnid[acts, 0]]]
        ctrl.hands[side].fingers(ctrl.hands[side].caught)
    ctrl.hist[:] = data.qpos[ctrl.ball_qpos].reshape(ctrl.nb, 3)


#: where no release shift clears, the start moves a ball's whole flight along x by these many radii, its catch
#: too (the catching hand meets the ball where its fitted flight goes): in 2675 a 7 came down through the top
#: of a 6 at the start, 2.4 cm from it at best with a shifted release aimed back at the same catch, and 10.6 cm
#: with its whole flight moved three radii. Measured, every siteswap up to four throws, 30 s: 4 more keep every
#: ball at 1.75 m and at 1.65 m (2675 and its rotations), none fewer
START_MOVES = (2, -2, 3, -3)


def _clear_start(placed, p0, thrown, catch, t_catch, dt):
    """(release, velocity) of a ball in the air at the start: its throw as planned, or moved along x as
    collision avoidance moves a throw (juggle_control.avoid) where it would pass a ball already placed
    closer than two radii plus the clearance (two 5s of the 5-ball cascade's start met at their peaks),
    else its whole flight moved (START_MOVES)."""
    best = None
    tries = [(k, False) for k in (0,) + AVOID_SHIFTS] + [(k, True) for k in START_MOVES]
    for k, whole in tries:
        move = np.array([k * BALL_RADIUS, 0.0, 0.0])
        p = p0 + move
        v = throw_velocity(p, catch + move if whole else catch, t_catch - thrown.t, dt)
        gap = min((_gap((thrown.t, p, v, t_catch), other, dt) for other in placed), default=np.inf)
        if gap >= 2 * BALL_RADIUS + CLEAR:
            return p, v
        if best is None or gap > best[0]:
            best = (gap, p, v)
    return best[1], best[2]


def _gap(a, b, dt):
    """The closest two flights (throw time, release, velocity, catch time) come after the start."""
    ts = np.linspace(0.0, min(a[3], b[3]), 60)
    return float(np.linalg.norm(flight(a[1], a[2], ts - a[0], dt) - flight(b[1], b[2], ts - b[0], dt), axis=1).min())


def _place(model, data, ctrl, ball, pos, vel):
    adr = ctrl.ball_qpos[3 * ball]
    data.qpos[adr:adr + 3] = pos
    data.qpos[adr + 3:adr + 7] = (1.0, 0.0, 0.0, 0.0)
    dof = ctrl.ball_dof[3 * ball]
    data.qvel[dof:dof + 3] = vel
