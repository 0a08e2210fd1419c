"""One hand's controller: the paper's four states, each planning a quintic path for the palm.

- meet: the hand rises to the falling ball and meets it at the catch height with the ball's velocity
  and gravity's acceleration, so the ball settles into the cup instead of bouncing; it lines up under
  the ball's path a little before, so no lip strikes the ball as the cup closes in. The catch is
  re-planned every control tick from the ball's fitted parabola until `STOP_REPLAN` before it. A hand
  high above the ball (just after a fast throw of its own) drops beside the ball first (_from_above), one
  diving under a pass's catch point dives out of the pass's way (_dive_out), and one that would take the
  arm far past a joint's range matches less of the fall (REACH_SLACK).
- decelerate and accelerate (ball in hand): one quintic from the catch to the release, which reverses
  the ball's fall and delivers the throw's velocity at the release point on the beat, the palm falling
  there with gravity's acceleration so the ball leaves it at once; it is split where its vertical
  velocity changes sign. Entering accelerate, collision avoidance checks the throw; a hand resting its
  ball for a throw from rest checks it while it waits too, and carries the ball to the moved push's start.
- follow: the finger and thumb, opening since just before the release (Grip.lead), are clear of the
  ball, and the hand follows it for 0.05 s in x and y while it slows in z, so nothing touches it.
Phase correction is in the dwell: whenever the ball is caught, the carry ends on the beat's own time,
so a late catch shortens the dwell and an early one lengthens it.
"""
from dataclasses import dataclass

import numpy as np

from ..fsm import Machine, State, Transition
from . import juggle_ik as ik
from . import juggle_patterns as jp
from . import siteswap
from .juggle_model import SEAT, SIDES
from .juggle_plan import G, Axes, Chain, Quintic, flight

STATES = ("meet", "decelerate", "accelerate", "follow")
FOLLOW = 0.05         # s the hand follows the released ball (the paper's 0.05 s)
FOLLOW_PULL = 15.0    # m/s^2 the hand slows in z while following: more than g, so the ball lifts off
PASS_PULL = 60.0      # m/s^2: after a 1 the hand drops away, so the slow hop clears the cup
#: s before the catch the fingers start to close (GRIPS): a quick grip meets the ball ~40 ms later, a
#: gentle one ~0.1 s later, the ball resting on the cup's lips meanwhile
CLOSE_LEAD = 0.02
STOP_REPLAN = 0.055   # s before the catch the meet stops re-planning (the notes: 50-60 ms)
REPLAN_TOL = (5e-4, 1e-3)   # s, m: a new estimate closer than this keeps the plan
REST_MOVE = 0.25      # s to carry a held ball to its rest point
REST_ACCEL_MAX = 20.0  # m/s^2: the hardest a caught ball is stopped and moved on its way to rest
REST_BACK = 0.04      # m: the rest point is nearer the body than the release (the low hand reaches less)
REST_VZ = 2.6         # m/s: a typical throw, for the rest point of a ball held with no throw decided
LOOK_MARGIN = 0.03    # s: a hand resting its ball stops looking for balls to clear this long before its push
MIN_SPEED = 0.3       # m/s: the least vertical speed counted in sharing the dwell
LONG_DWELL = 1.3      # x the pattern's dwell: a longer hold rests the ball in between
MEET_FULL = 0.16      # s: a meet at least this long matches the ball's velocity in full
MEET_LONG = 0.3       # s: the longest meet; an empty hand with longer to wait waits at the catch point
MIN_MEET = 0.02       # s: the shortest meet planned
#: m: the heights a release may move to (a 1.75 m juggler's, see Pattern.size). A 5 thrown after a 3's catch
#: rises 0.44 m from the bottom of the scoop at one steady push; capped at 1.35 (1.45 before), the hand pushes
#: harder and lets go lower, clear of the balls crossing above, and 534, 453, 51414, 50505, 55550, 612
#: and the 5-ball cascade keep every ball 40 s at all eight heights (1.33-1.37 do about as well, 1.30
#: drops the 5-ball patterns). No named pattern releases that high.
RELEASE_Z = (0.95, 1.35)
#: m: how far below where one steady push would end a capped release must be for the carry to push harder
#: (_capped_scoop): a 6's or a 7's is 0.3-0.4 m below, a 5's at most 0.12 (53), and those keep the steady push.
#: Measured, 40 s at eight juggler heights (1.65-1.85 m): 633 kept every ball at 6 (none before), 5-ball
#: patterns did no better pushing harder (51414 and 55550 at 6 instead of 8 with a 1 cm threshold)
CAPPED_RISE = 0.15
#: m: how far under where the bent arm reaches (juggle_ik.lowest) a steady scoop may turn up: there the soft
#: reach (juggle_ik.REACH_SOFT) leaves the wrist 2.5 mm short of its target, 8 cm under it 5 cm short, and the
#: palm, pulled in toward the shoulder, swings sideways under the ball (Hand._bottom_of_scoop). Measured, 30 s
#: at 1.75 m, of the 358 siteswaps of up to four throws that repeat no shorter one: 271 keep every ball with
#: 2 cm (261 before; 11 more, 4174 lost), 269 with none (73, 615 and 714 lost)
REACH_DIP = 0.02
MIN_PUSH = 0.06       # s: the shortest push up to a capped release
#: rad: how far past a joint's range (juggle_model) a planned meet may take the arm. Further, the meet matches
#: REACH_BACKOFF as much of the fall, up to REACH_TRIES times: a fast fall matched in full sends the palm up
#: to meet it, and a small juggler's (1.2-1.4 m) rose above its shoulder, a joint (mostly the wrist, past its
#: 70 degrees of extension) 30-100 degrees past its range; the palm tipped and the finger struck the ball
#: (the 1.2 m fountain dropped within 2.3 s at each of 21 tempos and dwells). A 1.75 m juggler's named
#: patterns go at most 10 degrees past (the fountain's and 531's meets), its 6s' meets 26 (46, 62, 64): all
#: keep their paths. Measured, 30 s with the rehearsal: the 1.2 m fountain and the issue's 60 s schedule at
#: 1.3 and 1.35 m keep every ball (they dropped before); of the 358 siteswaps, 325 at 1.75 m (324 before,
#: none lost) and 283 at 1.6 m (287: 1663's rotations lost). At 20 degrees the small fountains kept their
#: balls at earlier tries, but of the 324 at 1.75 m 150 kept them at their own tempo (at 28, 167; before, 174)
REACH_SLACK = np.radians(28.0)
REACH_BACKOFF = 0.75
REACH_TRIES = 4
LINE_UP = 0.05        # s before the catch the hand is under the ball's line, moving with it across
VIA_ABOVE = 0.15      # m: a hand this far above the catch point of a pass gets under it first
VIA_LEAD = 0.07       # s before the catch the hand is under the catch point
VIA_DIP = 0.03        # m: how far under
VIA_ACROSS = 0.5      # of the way across a meet from above goes by then (_meet_path)
ABOVE_MARGIN = 0.02   # m: a palm less than this below where it would hold the ball is above it (_from_above)
#: m: the least distance, ball centre to seat, a pass is predicted to keep from the catching hand while it
#: dives under the catch point (_dive_out), and from the hand that threw it (_clear_own_pass). At 1.75 m the
#: shower's passes keep 0.089-0.09 from the diving hand; at 1.4 m 0.072, and the right palm's inner lip came
#: down on the pass 0.07 s after its throw
VIA_CLEAR = 0.088
DIVE_TRIES = 3        # how many times over the shortfall a dive moves out, at most (_dive_out)
DIVE_SAMPLES = 30     # times along the dive where the pass's distance is found (_dive_gap)
NOMINAL_FALL = -2.5   # m/s: the fall assumed for a ball not yet thrown
#: s into a meet from which the hand's own pass, just thrown, counts as closed in on (_clear_own_pass): at the
#: start it has only just left the palm
PASS_LOOK = 0.04
#: of a meet's time that a hand clearing its own pass takes to get across under the catch point
#: (_clear_own_pass). The 1.2 m shower, 30 s at its own timing: 0.25-0.5 keep every ball, 0.2 dropped at 1.7 s
PASS_ACROSS = 0.35


@dataclass(frozen=True)
class Grip:
    """How finger and thumb move: their open and closed set points (degrees), the rate the set point moves
    between them (deg/s) and how long before the release they start to open (s)."""
    open: float
    closed: float
    rate: float
    lead: float


#: - gentle: where the hands meet the balls' fall in full (patterns without passes), a ball arrives nearly at
#:   rest in the cup, and finger and thumb close around it from walls leaning out 20 degrees at 350 deg/s. A
#:   step swung them at 1700 deg/s: more than a 24 fps bake keeps within a degree of the 200 Hz trace (the
#:   contract's check); at 350, with the palm's turn, under 600. They start to open 60 ms before the release:
#:   their set point takes ~40 ms to come back to the ball. Closed is past where they meet a seated ball
#:   (~105) by what makes the finger's pull the grip's cap (GRIP_TORQUE / kp, 13 degrees).
#: - quick: where it does not (patterns with passes), the ball still moves in the cup: they snap shut from
#:   wide open, and open 30 ms before the release (the notes: +-30 ms).
GRIPS = {"gentle": Grip(70.0, 118.0, 350.0, 0.06), "quick": Grip(45.0, 125.0, 1e4, 0.03)}
GRAB_RATE = 1e4       # deg/s: a grab (Hand._rest) closes at once, as fast as the servo swings the finger
#: s: the shortest dwell a gentle grip fits: its fingers close (48 degrees at 350 deg/s, 0.14 s) and start to open
#: its lead before the release. In a shorter dwell the grip is quick: the cascade at a dwell of 0.16 s dropped
#: balls at every flight of 0.4-1.1 s with the gentle grip, the ball rolling to the cup's lip in the carry
#: across, and keeps them with the quick one at 0.5-1.2 s (30 s each)
GENTLE_DWELL = (GRIPS["gentle"].closed - GRIPS["gentle"].open) / GRIPS["gentle"].rate + GRIPS["gentle"].lead
#: s before the release a gentle grip starts to open for a throw of HIGH_THROW or more (Hand._open_lead): its
#: fingers take ~0.14 s to open at 350 deg/s. Measured, 40 s at eight juggler heights (1.65-1.85 m), every
#: ball kept at: 645 8 (4 at the grip's 0.06 s lead), 264 8 (5), 4633 6 (4), 7333 8 (7); at 0.08-0.10 s,
#: 7333 did worse (4-6), and for the quick grip, whose fingers snap open, a longer lead dropped 612 and 6312
HIGH_LEAD = 0.12
HIGH_THROW = 6


class Hand:
    def __init__(self, side, ctrl):
        self.side, self.ctrl, self.program = side, ctrl, ctrl.program
        self.obs = {"t": 0.0}
        self.machine = self._machine()
        self.seg = None
        self.k = None            # the beat the hand works toward
        self.ball = None         # the ball in hand or on its way
        self.value = None        # the throw it will make on beat k
        self.t_catch = self.t_split = self.t_release = self.t_end = np.inf
        self.rested = False   # whether the coming throw starts from rest
        self.rest_release = None  # a throw from rest's release before collision avoidance moves it
        self.rest_shift = 0.0     # how far collision avoidance has moved it in x while the hand rests
        self._rest_seen = None    # the balls' release times when the resting hand last looked
        self.target = None       # (t, palm position, velocity) of the planned catch
        self.caught = self.throwing = False
        self.t_decide = np.inf
        self.release = None      # (position, velocity, acceleration) of the palm at the release
        self.passed = None       # the ball of the hand's last throw where that throw was a pass (a 1)

    def _machine(self):
        ts = [Transition("meet", "decelerate", lambda ob: ob["t"] >= self.t_catch, "meets the ball"),
              Transition("decelerate", "accelerate", lambda ob: ob["t"] >= self.t_split, "the ball stops falling"),
              Transition("accelerate", "follow", lambda ob: ob["t"] >= self.t_release, "release"),
              Transition("follow", "meet", lambda ob: ob["t"] >= self.t_end, "the ball is away")]
        return Machine(f"hand_{SIDES[self.side]}", [State(s) for s in STATES], ts, initial="meet")

    # ------------------------------------------------------------------ start
    def start_holding(self, k, ball):
        """At rest with `ball` in the cup, at the bottom of its first throw on beat k; returns the palm."""
        self.k, self.ball, self.caught = k, ball, True
        self.value, self.throwing = self.program.peek(k), True
        palm = self.bottom(np.array([0.0, 0.0, REST_VZ]))
        self.seg = Quintic(0.0, 0.0, palm, np.zeros(3), np.zeros(3), palm, np.zeros(3), np.zeros(3))
        self.machine.force("decelerate", 0.0)
        self.fingers(True)
        self._decide(0.0, from_rest=True)
        rest = self.seg.at(self.seg.t1)
        self.seg = Quintic(0.0, 0.0, rest, np.zeros(3), np.zeros(3), rest, np.zeros(3), np.zeros(3))
        self.ctrl.plan(self.side, self.seg, 0.0)
        return rest

    def start_empty(self, after, palm):
        self.seg = Quintic(0.0, 0.0, palm, np.zeros(3), np.zeros(3), palm, np.zeros(3), np.zeros(3))
        self.machine.force("meet", 0.0)
        self._enter_meet(0.0, after)

    # ------------------------------------------------------------------ every tick
    def tick(self, t, t_next):
        if (self.rested and self.throwing and self.machine.current == "decelerate"
                and t_next < self.t_split - LOOK_MARGIN):
            self._look_while_resting(t)
        self.obs["t"] = t_next
        state = self.machine.step(self.obs, t)
        if state is not None:
            getattr(self, f"_enter_{state.name}")(t)
        cur = self.machine.current
        if cur == "meet":
            self._track(t, t_next)
            if t_next + CLOSE_LEAD >= self.t_catch:
                self.fingers(True)
        elif cur == "decelerate":
            self._confirm(t)
            if not self.throwing and t_next >= self.t_decide:
                self._decide(t)
        elif cur == "accelerate" and t_next + self._open_lead() >= self.t_release:
            self.fingers(False)

    def grip(self):
        """How the fingers take the coming ball: gently in a pattern whose hands meet its fall in full (no
        passes: juggle_patterns.match) and whose dwell fits the gentle grip (GENTLE_DWELL), else quickly
        (GRIPS). A fall past juggle_patterns.MATCH_TOP is met at that speed, and still gently (522 and 552
        keep every ball with either grip, 40 s at eight juggler heights)."""
        slot = self.program.slot(self.k)
        p = self.program.patterns[slot.pattern]
        gentle = jp.match(p, slot.arrives) >= 1.0 and p.dwell >= GENTLE_DWELL
        return GRIPS["gentle" if gentle else "quick"]

    def _open_lead(self):
        """How long before the release finger and thumb start to open: the grip's lead, or HIGH_LEAD for a
        high throw from a gentle grip (the ball is pressed into the cup by the push meanwhile)."""
        grip = self.grip()
        if grip.rate < GRAB_RATE and self.value >= HIGH_THROW:
            return max(grip.lead, HIGH_LEAD)
        return grip.lead

    def fingers(self, closed, grab=False):
        grip = self.grip()
        self.ctrl.fingers(self.side, grip.closed if closed else grip.open, GRAB_RATE if grab else grip.rate)

    # ------------------------------------------------------------------ meet
    def _enter_meet(self, t, after=None):
        after = self.k if after is None else after
        self.k, self.ball, self.caught, self.target = after + 2, None, False, None
        self.throwing = False
        self.fingers(False)
        self.t_catch = np.inf
        self._track(t, max(self.seg.t1, t + self.ctrl.dt), force=True)

    def _track(self, t, t_from, force=False):
        """Aim at the ball for beat k: its fitted flight, its planned flight, or the beat's nominal catch."""
        prog = self.program
        k = self.k
        for _ in range(siteswap.MAX_THROW + 1):
            if prog.will_land(k):
                break
            k += 2
        else:
            return     # nothing comes to this hand (the left in 60, a one-handed column): it waits as it is
        self.k = k
        slot = prog.slot(self.k)
        if slot.ball is not None and slot.catch_time is None:
            return     # held from an earlier beat: never the case after a throw
        self.ball = slot.ball
        old = self.target
        if not force and old is not None and t_from > old[0] - STOP_REPLAN:
            return     # too near the catch to re-plan: no estimate needed
        est = self.ctrl.predict(self.ball, slot) if self.ball is not None else None
        if est is None:
            pat = prog.patterns[prog.current]
            t_c = slot.catch_time if slot.catch_time is not None else prog.throw_time(self.k) - pat.dwell
            point = list(slot.catch_point or jp.catch_point(pat, self.side, 3, 3))
            vel = [0.0, 0.0, NOMINAL_FALL]
        else:
            t_c, point, vel = est
            point = [point[0], point[1], point[2] - SEAT]
        if not force and old is not None and abs(t_c - old[0]) < REPLAN_TOL[0] and _near(point, old[1], REPLAN_TOL[1]):
            return
        t_c = max(t_c, t_from + MIN_MEET)     # a ball (nearly) past its catch: no path of no length
        # a short meet matches only part of the fall: matching it all would throw the hand up first
        share = jp.match(prog.patterns[slot.pattern], slot.arrives) * min(1.0, (t_c - t_from) / MEET_FULL)
        share = min(share, jp.MATCH_TOP / max(abs(vel[2]), jp.MATCH_TOP))
        start = self.seg.state(t_from)
        for _ in range(REACH_TRIES):
            self._plan_meet(t_from, t_c, start, point, [v * share for v in vel], share >= 1.0, est, slot)
            if self.ctrl.overreach[self.side] <= REACH_SLACK:
                break
            share *= REACH_BACKOFF

    def _plan_meet(self, t_from, t_c, start, point, vel, full, est, slot):
        """Plan the meet from `start` (the palm's position, velocity and acceleration at t_from) to `point`,
        the ball to be met at t_c with velocity `vel` (`full`: all of the ball's)."""
        self.target = (t_c, point, vel)
        self.t_catch = t_c
        p0, v0, a0 = start
        point, vel, pass_ = np.array(point), np.array(vel), slot.arrives == 1
        self.seg = self._meet_path(t_from, t_c, p0, v0, a0, point, vel, pass_, full)
        if est is not None and not pass_ and p0[2] - point[2] >= VIA_ABOVE and self._from_above(est, t_from):
            self.seg = self._meet_path(t_from, t_c, p0, v0, a0, point, vel, pass_, full, above=True)
        if est is not None and pass_ and isinstance(self.seg, Chain):
            self.seg = self._dive_out(est, t_from, lambda out: self._meet_path(
                t_from, t_c, p0, v0, a0, point, vel, pass_, full, out=out))
        if self.passed is not None and self.ctrl.rec.holder[self.passed] < 0:
            self.seg = self._clear_own_pass(t_from, t_c, p0, v0, a0, point, vel)
        self.ctrl.plan(self.side, self.seg, t_from)

    def _dive_out(self, est, t_from, path):
        """The pass's meet (`path(out)`, diving under the catch point moved `out` across) that keeps the pass
        (est: its catch time, centre and velocity) VIA_CLEAR from the seat while the hand dives: the dive as
        planned where it does, else moved out, away from the ball, by its shortfall, twice it, three times
        (DIVE_TRIES), the first that does (the last if none). A small juggler's hands are closer together,
        and its dive from a high throw of its own passes beside the low pass as it comes across."""
        seg = self.seg
        gap, away = _dive_gap(seg, est, t_from)
        if gap >= VIA_CLEAR:
            return seg
        for k in range(1, DIVE_TRIES + 1):
            seg = path(away * (k * (VIA_CLEAR - gap)))
            if _dive_gap(seg, est, t_from)[0] >= VIA_CLEAR:
                break
        return seg

    def _clear_own_pass(self, t_from, t_c, p0, v0, a0, point, vel):
        """The meet planned (self.seg), or one that keeps clear of the pass this hand has just thrown, still in
        the air: where the pass, flying as seen, comes closer than VIA_CLEAR to the seat after PASS_LOOK, the
        hand goes across first, to under the catch point for PASS_ACROSS of the meet, and there takes up the
        ball's velocity across, while its height follows the meet planned; taken where it keeps the pass
        further off. A small juggler's hands are close together: at 1.2 m the shower's passing hand, on its
        way in and up to the falling 5, struck its own pass with the finger 0.15 s after throwing it. (Going
        under the catch point at rest and rising from there, the hand had too little time to match a 7's
        fall, and 17 lost its balls.)"""
        t_look, t_via = t_from + PASS_LOOK, t_from + PASS_ACROSS * (t_c - t_from)
        seen = self.ctrl.seen(self.passed)
        if seen is None or t_c - t_via < 2 * LINE_UP or t_c - t_from >= MEET_LONG + MEET_FULL:
            return self.seg
        gap = _flight_gap(self.seg, seen, t_look, t_c, self.ctrl.step_dt)
        if gap >= VIA_CLEAR:
            return self.seg
        rest, flat = np.zeros(3), np.array([vel[0], vel[1], 0.0])
        across = Chain(Quintic(t_from, t_via, p0, v0, a0, point, rest, rest),
                       Quintic(t_via, t_c, point, rest, rest, point, flat, rest))
        seg = Axes(across, self.seg)
        return seg if _flight_gap(seg, seen, t_look, t_c, self.ctrl.step_dt) > gap else self.seg

    def _from_above(self, est, t_from):
        """Whether the planned meet comes down on the ball (est: its catch time, centre and velocity): the
        palm, anywhere before the line-up, less than ABOVE_MARGIN below where it would hold the ball then
        (the ball's centre less SEAT). After a fast throw the hand is high over the next, slower ball (53:
        a 5, then a 3 for the same hand 0.26 s later), and dropping straight to the catch it ran
        alongside the ball and struck it with the fingers."""
        t_c, centre, v = est
        taus = np.linspace(LINE_UP, max(LINE_UP, t_c - t_from), 10)
        under = centre[2] - v[2] * taus + 0.5 * G[2] * taus ** 2 - SEAT
        return bool(np.any(self.seg.at(t_c - taus)[:, 2] > under - ABOVE_MARGIN))

    @staticmethod
    def _meet_path(t0, t_c, p0, v0, a0, point, vel, pass_, full, above=False, out=None):
        """A quintic to the catch. A meet that matches the ball's velocity in full (`full`) lines up under
        the ball first (_lined_up); one for a pass (a 1) seen from high above is two quintics: first down
        under the catch point, then up to it, so the hand does not come down on the low ball on its way
        across. So is one that would come down on the ball (`above`, _from_above), its first quintic going
        only VIA_ACROSS of the way across, so the hand drops clear of the ball beside it. `out` (m, x and y)
        moves the point a pass's meet dives under (_dive_out).

        A long wait (MEET_LONG and MEET_FULL more) goes to the catch point first, at rest, and from there
        makes the meet of MEET_LONG: one quintic over the whole wait rises far above the catch to come down
        at the ball's speed, where the ball falls onto the open fingers. So for a meet that matches part of
        the fall too (a 4 falling faster than MATCH_TOP): in 450 the right hand, empty for a beat after its
        4, rose 0.5 m above the catch into that 4 coming down. Waiting at the catch point, 40 s at eight
        juggler heights (1.65-1.85 m), 450 keeps every ball at 5 (0 before), 720 at 5 (3), 1564 at 7 (4),
        5155 at 8 (5), 4413 at 2 (3)."""
        start, rest = t_c - MEET_LONG, np.zeros(3)
        if not (pass_ or above) and start - t0 >= MEET_FULL:
            wait = Quintic(t0, start, p0, v0, a0, point, rest, rest)
            meet = (_lined_up(start, t_c, point, rest, rest, point, vel) if full
                    else Quintic(start, t_c, point, rest, rest, point, vel, G))
            return Chain(wait, meet)
        if full and not (pass_ or above):
            return _lined_up(t0, t_c, p0, v0, a0, point, vel)
        t_via = t_c - VIA_LEAD
        if not (pass_ or above) or p0[2] - point[2] < VIA_ABOVE or t_via - t0 < VIA_LEAD:
            return Quintic(t0, t_c, p0, v0, a0, point, vel, G)
        via = point - np.array([0.0, 0.0, VIA_DIP])
        if above:
            via[:2] = p0[:2] + VIA_ACROSS * (point[:2] - p0[:2])
        if out is not None:
            via[:2] += out
        via_v = np.array([vel[0], vel[1], 0.0])
        first = Quintic(t0, t_via, p0, v0, a0, via, via_v, np.zeros(3))
        return Chain(first, Quintic(t_via, t_c, via, via_v, np.zeros(3), point, vel, G))

    # ------------------------------------------------------------------ decelerate
    def _enter_decelerate(self, t):
        self.caught = False
        self.fingers(True)
        self._decide(t, from_catch=True)

    def _confirm(self, t):
        """Log the catch once the ball sits in the cup; a ball that never arrives is given up."""
        if self.caught or self.ball is None:
            return
        verdict = self.ctrl.check_catch(self.side, self.ball, t, self.t_catch)
        if verdict == "caught":
            self.caught = True
        elif verdict == "missed":
            self.program.lose(self.ball)
            self.machine.force("meet", t)
            self._enter_meet(t)

    def _decide(self, t, from_catch=False, from_rest=False):
        """Commit the throw on beat k: a hold (2) rests the ball; a throw plans the carry to the release."""
        t0 = self.t_catch if from_catch else t
        self.rest_shift, self._rest_seen = 0.0, None
        value = self.program.commit(self.k, t)
        slot = self.program.slot(self.k)
        self.value, self.throwing, self.t_split = value, value not in (0, 2), np.inf
        if not self.throwing:
            self.k += 2
            self.t_decide = self.program.throw_time(self.k) - self._push(REST_VZ) - REST_MOVE
            self._rest(t0, np.array([0.0, 0.0, REST_VZ]), self.t_decide)
            return
        # a ball caught too late to throw on time is thrown as soon as the hand can stop it and throw again,
        # still for its promised catch
        t_throw = self.t_release = max(self.program.throw_time(self.k), t0 + jp.MIN_DWELL)
        # a long hold rests the ball; "long" against the dwell its catch was promised with, too (a ball
        # caught on the fountain's dwell is carried, not rested, when the shower's shorter one takes over)
        promised = t_throw - slot.catch_time if slot.catch_time is not None else 0.0
        if from_rest or t_throw - t0 > LONG_DWELL * max(self.program.patterns[slot.pattern].dwell, promised):
            # thrown from rest: released where one push from the rest point ends (jp._heights for a held ball)
            self.release = self.rest_release = self.ctrl.release_state(self.side, slot, self._rest_release(),
                                                                       t_throw=t_throw, rested=True)
            self.rested = True
            self.t_split = t_throw - self._push(self.release[1][2])
            self._rest(t0, self.release[1], self.t_split)
            return
        self.release = self.ctrl.release_state(self.side, slot, t_throw=t_throw)
        self.rested = False
        p0, v0, a0 = self.seg.state(t0)
        self.release = self._release_for_carry(slot, p0, v0, t_throw - t0)
        if self.ctrl.avoid_early:
            self._avoid_early(slot)
        self.t_split, bottom = self._bottom_of_scoop(p0, v0, a0, t0, t_throw)
        self.seg = Quintic(t0, self.t_split, p0, v0, a0, *bottom)
        self.ctrl.plan(self.side, self.seg, t0)

    def _release_for_carry(self, slot, p0, v0, dwell):
        """The release, at the height where one steady upward push from the bottom of the scoop ends.

        The catch fixes where the scoop starts and how fast the ball falls into it; the throw's speed fixes
        how far the push rises. The release point moves up or down to where both meet, and its velocity is
        solved again for the promised catch, so the carry never dips or jerks (a few fixed-point steps)."""
        release = self.release
        size = self.program.patterns[slot.pattern].size
        at = release[0].copy()
        for _ in range(3):
            _, fall, rise = _scoop(dwell, v0, release[1])
            at[2] = np.clip(p0[2] - fall + rise, RELEASE_Z[0] * size, RELEASE_Z[1] * size)
            release = self.ctrl.release_state(self.side, slot, at, t_throw=self.t_release)
        return release

    def _avoid_early(self, slot):
        """Collision avoidance as the carry is planned, by a controller made `avoid_early` (the rehearsal's
        fourth round, juggle_rehearsal): the release moves before the scoop is planned, so the hand moves
        across over the whole carry instead of its push alone; the push looks again (_enter_accelerate) for
        balls thrown since. 615's first 6, moved three radii forward at its push, left 0.36 m/s off its line
        along x and dropped; moved as its carry was planned, 0.11 m/s. But the scoop then turns up under the
        moved release, where the bent arm's lowest reach (juggle_ik.lowest) may be higher: 73's 7s, moved
        three radii forward, turned up 3.5 cm higher and left 0.36 m/s short up (0.1 m/s over, moved at the
        push). So it is a round of its own, after the others."""
        shift = self.ctrl.avoid(self.side, slot, self.release)
        if shift:
            self.release = self.ctrl.release_state(self.side, slot, self.release[0], shift, self.t_release)

    def _bottom_of_scoop(self, p0, v0, a0, t0, t1):
        """(time, state) where the carry turns up. Across (x, y) the hand follows one quintic from catch
        to release, so the ball is not shaken sideways; in z the fall and the throw each get a share of
        the dwell in proportion to their speed, at one steady upward push, the shallowest scoop the dwell
        allows. A release capped far below where that push would end (_capped_scoop) pushes harder, from
        no lower than the bent arm reaches: 744's was planned 10 cm under it (0.88 m against 0.98), the arm
        hung straight, and the push up from there swung the palm 0.3-0.5 m/s forward and back. Kept above
        it, 40 s at eight juggler heights (1.65-1.85 m): 4633 keeps every ball at 8 (6 before), 5623 at 7
        (4), 73 at 5 (3), 753 at 3 (1). A steady scoop turns up no more than REACH_DIP under that: in 741 a 7
        thrown 0.16 s after its hand caught a 1 was to turn up 8 cm under it, the wrist fell short, the palm
        swung 4 cm back in 30 ms, and the ball rolled out of the cup and left 4.6 m/s too slow."""
        pr, vr, ar = self.release
        dwell = t1 - t0
        t_dec, fall, rise = _scoop(dwell, v0, vr)
        down, up = max(-v0[2], MIN_SPEED), max(vr[2], MIN_SPEED)
        push = (down + up) / dwell
        z = 0.5 * (p0[2] - fall + pr[2] - rise)
        capped = p0[2] - fall - (pr[2] - rise) > CAPPED_RISE
        if capped:
            t_dec, z, push = _capped_scoop(dwell, p0[2], pr[2], down, up)
        across = Quintic(t0, t1, p0, v0, np.array([0.0, 0.0, a0[2]]), pr, vr, ar)
        p, v, a = across.state(t0 + t_dec)
        # no lower than the bent arm reaches (juggle_ik.lowest), where a capped release's hard push starts well;
        # a steady one, no more than REACH_DIP under it
        reach = ik.lowest(self.ctrl.geo, p[0], p[1], self.side)
        z = max(z, reach if capped else reach - REACH_DIP)
        p[2], v[2], a[2] = z, 0.0, push
        return t0 + t_dec, (p, v, a)

    def bottom(self, v):
        """Where a throw of velocity v starts from rest: one push (jp.rest_push) back along v from the
        release, so the push is straight (a pass from rest does not swing out first to come back)."""
        x, y, z = self._rest_release()
        return np.array([x + self.rest_shift - REST_BACK, y, z]) - 0.5 * np.asarray(v) * self._push(v[2])

    def _rest_release(self):
        """Where beat k's throw is released when it is thrown from rest (whatever the ball arrived by)."""
        pattern = self.program.patterns[self.program.slot(self.k).pattern]
        return jp.release_point(pattern, self.side, None, self.value if self.throwing else 3)

    def _push(self, vz):
        return jp.rest_push(vz, self.program.patterns[self.program.slot(self.k).pattern].size)

    def _rest(self, t0, v, until):
        """Carry the ball to the bottom of the coming throw and hold it there (unless it is there already).

        The fingers grab it: stopping it hard at the bottom swung a gently closing finger flat (the
        ball's push and the finger's own weight beat the grip's cap), and the ball rolled out."""
        self.fingers(True, grab=True)
        rest = self.bottom(v)
        p0, v0, a0 = self.seg.state(t0)
        if np.abs(p0 - rest).max() < 1e-6 and not v0.any():
            return
        # no harder than REST_ACCEL_MAX on the ball, stopping its fall and moving it (a quintic from rest to
        # rest peaks at 5.77 d / T^2): a hold caught late and carried across in a rush flings it out
        move = max(float(np.clip(until - t0, 0.05, REST_MOVE)), float(np.abs(v0).max()) / REST_ACCEL_MAX,
                   float(np.sqrt(5.77 * np.abs(rest - p0).max() / REST_ACCEL_MAX)))
        self.seg = Quintic(t0, t0 + move, p0, v0, a0, rest, np.zeros(3), np.zeros(3))
        self.ctrl.plan(self.side, self.seg, t0)

    def _look_while_resting(self, t):
        """Collision avoidance for a throw from rest, while the hand rests: at the first tick and again
        whenever a ball has been thrown since, and until LOOK_MARGIN before the push. Where it moves the
        release, the ball is carried to the moved push's bottom, so the push itself stays straight; the
        push looks once more (_enter_accelerate) for balls thrown after the last look.

        Why: a push from rest is short (about 0.12 s for a 7, jp.rest_push). Moved three radii forward at
        its push, 37's first 7 left 0.32 m/s off its line along x, came down 25 cm in front of the catching
        hand, and no try of 37's rehearsal kept its five balls past 2.74 s; moved while the hand waited, it
        left 0.07 m/s off, and 37 keeps every ball for 30 s. (Moved once, as the rest was planned, it saw
        only the balls already in the air then, and changed no siteswap.)"""
        seen = tuple(self.ctrl.released)
        if seen == self._rest_seen:
            return
        self._rest_seen = seen
        slot = self.program.slot(self.k)
        shift = self.ctrl.avoid(self.side, slot, self.rest_release)
        if shift == self.rest_shift:
            return
        self.rest_shift = shift
        self.release = self.ctrl.release_state(self.side, slot, self.rest_release[0], shift, self.t_release,
                                               rested=True)
        self._rest(t, self.release[1], self.t_split)

    # ------------------------------------------------------------------ accelerate, follow
    def _enter_accelerate(self, t):
        slot = self.program.slot(self.k)
        shift = self.ctrl.avoid(self.side, slot, self.release)
        if shift:
            self.release = self.ctrl.release_state(self.side, slot, self.release[0], shift, self.t_release,
                                                   rested=self.rested)
        p0, v0, a0 = self.seg.state(self.t_split)
        self.seg = Quintic(self.t_split, self.t_release, p0, v0, a0, *self.release)
        self.ctrl.plan(self.side, self.seg, self.t_split)

    def _enter_follow(self, t):
        if self.ball is not None:
            self.ctrl.thrown(self.side, self.ball, self.program.slot(self.k), self.release, self.t_release)
        self.passed = self.ball if self.value == 1 else None
        self.seg = follow_path(self.t_release, self.release, self.value)
        self.t_end = self.t_release + FOLLOW
        self.ctrl.plan(self.side, self.seg, self.t_release)
        self.t_release = np.inf


def follow_path(t_release, release, value):
    """The palm's path in follow: on with the ball in x and y for FOLLOW, slowing in z faster than the ball,
    which falls at g; after a low pass (value 1), dropping away below it."""
    p, v, a = release
    pull = PASS_PULL if value == 1 else FOLLOW_PULL
    vz = min(0.0, v[2] - pull * FOLLOW)
    end = p + np.array([v[0], v[1], 0.5 * (v[2] + vz)]) * FOLLOW
    return Quintic(t_release, t_release + FOLLOW, p, v, a, end, np.array([v[0], v[1], vz]), np.zeros(3))


def _scoop(dwell, v_catch, v_release):
    """(time to the bottom, depth below the catch, rise to the release) of a carry at one steady push: the
    fall and the throw share the dwell in proportion to their vertical speeds."""
    down, up = max(-v_catch[2], MIN_SPEED), max(v_release[2], MIN_SPEED)
    t_dec = dwell * down / (down + up)
    return t_dec, 0.5 * down * t_dec, 0.5 * up * (dwell - t_dec)


def _capped_scoop(dwell, z_catch, z_release, down, up):
    """(time to the bottom, its height, the push up) of a carry whose release is capped (RELEASE_Z) below
    where one steady push would end, as a 6's or a 7's is: the fall stops steadily and the throw pushes
    harder over the shorter rise, both reaching the same bottom. Shared at one push, the two phases
    wanted bottoms 34-40 cm apart; the carry went to the height midway, and its split left the rise too
    little time: the palm sank to the end of its reach and waited there while a 7 rolled out of the cup
    (744). The push up takes at least MIN_PUSH."""
    t_dec = min((z_catch - z_release + 0.5 * up * dwell) / (0.5 * (down + up)), dwell - MIN_PUSH)
    return t_dec, z_catch - 0.5 * down * t_dec, up / (dwell - t_dec)


def _dive_gap(seg, est, t_from):
    """(the least distance between the ball's centre and the seat over the dive of a pass's meet, the first
    of `seg`'s quintics; the unit vector across, x and y, from the ball to the seat there), the ball flying
    as est (catch time, centre, velocity) says."""
    t_c, centre, v = est
    ts = np.linspace(t_from, seg.segs[0].t1, DIVE_SAMPLES)
    tau = (t_c - ts)[:, None]
    return _nearest(seg, ts, np.asarray(centre) - tau * np.asarray(v) + 0.5 * tau ** 2 * G)


def _flight_gap(seg, seen, t0, t1, dt):
    """The least distance between a ball flying as `seen` says (time, position, velocity) and the seat over
    `seg` from t0 to t1."""
    t_ref, p, v = seen
    ts = np.linspace(t0, t1, DIVE_SAMPLES)
    return _nearest(seg, ts, flight(np.asarray(p), np.asarray(v), ts - t_ref, dt))[0]


def _nearest(seg, ts, ball):
    """(the least distance between the ball's centres at times `ts` (one row a time) and the seat over `seg`
    then; the unit vector across, x and y, from the ball to the seat at that time)."""
    seat = seg.at(ts)
    seat[:, 2] += SEAT
    gaps = np.linalg.norm(ball - seat, axis=1)
    k = int(np.argmin(gaps))
    across = seat[k, :2] - ball[k, :2]
    size = float(np.hypot(*across))
    return float(gaps[k]), (across / size if size > 0 else np.zeros(2))


def _lined_up(t0, t_c, p0, v0, a0, point, vel):
    """A meet whose path across reaches the ball's line LINE_UP before the catch and then moves with it, so
    the cup is under the ball before it closes in height (not catching up sideways at the end, where a lip
    would strike the ball). In height it is the one quintic to the catch."""
    t_line = t_c - LINE_UP
    whole = Quintic(t0, t_c, p0, v0, a0, point, vel, G)
    if t_line - t0 < LINE_UP:
        return whole
    flat = np.array([vel[0], vel[1], 0.0])
    lined = point - flat * LINE_UP
    across = Chain(Quintic(t0, t_line, p0, v0, np.array([a0[0], a0[1], 0.0]), lined, flat, np.zeros(3)),
                   Quintic(t_line, t_c, lined, flat, np.zeros(3), point, flat, np.zeros(3)))
    return Axes(across, whole)


def _near(a, b, tol):
    """Whether points a and b (3 floats each) are closer than tol in every coordinate."""
    return abs(a[0] - b[0]) < tol and abs(a[1] - b[1]) < tol and abs(a[2] - b[2]) < tol
