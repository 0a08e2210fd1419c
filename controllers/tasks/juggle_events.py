"""What the juggler did, as the contract's events and signals: throw, catch, drop, collision, transition.

Who holds each ball follows the hands: a ball is the hand's from the catch (the ball settled in the cup)
to the throw (the release on the beat). Drops and ball-ball collisions are watched every tick: a free
ball below the hands is dropped, and a free ball whose velocity changed by more than gravity while far
from both hands has hit another ball.
"""
import numpy as np

from .juggle_model import BALL_RADIUS
from .juggle_plan import G

DROP_Z = 0.7           # m: a free ball this low has passed every hand
CATCH_DIST = 0.02      # m from the seat: the ball is in the cup
MISS_AFTER = 0.08      # s after the planned catch with no ball in the cup: missed
KICK = 0.2             # m/s of unexplained velocity change in one tick: the ball was hit
NEAR_HAND = 0.15       # m: closer than this to a palm, a change of velocity is the hand's doing


class Recorder:
    def __init__(self, n_balls, model, ctrl):
        self.ctrl, self.nb = ctrl, n_balls
        self.holder = np.full(n_balls, -1)
        self.events, self.timeline = [], []
        self.now = 0.0
        self.catch_due = {}
        self._dropped, self._hits = set(), {}
        self._vel = None
        self._fall = float(G[2] * ctrl.dt)         # a free ball's change of vertical velocity in one tick
        self._seen_transitions = 0
        self._avoided = set()    # (release time, ball) of each throw avoidance has moved, logged once

    def hold(self, ball, hand, t=0.0):
        self.holder[ball] = hand
        self.timeline.append((t, ball, hand))

    def tick(self, t, pos, vel):
        """Drops and collisions, with a cheap test first (this runs every control tick).

        On plain floats: for a handful of balls a loop is cheaper than a dozen numpy calls, and the
        squared kick is summed in the same order. `vel` may be a live view of the state: it is copied."""
        self.now = t
        if min(pos[:, 2].tolist()) < DROP_Z:
            self._drops(t, pos)
        now = vel.tolist()
        if self._vel is not None:
            kick2 = [_kick2(v, u, self._fall) if held < 0 else 0.0
                     for v, u, held in zip(now, self._vel, self.holder.tolist())]
            if max(kick2) > KICK * KICK:
                self._collisions(t, pos, np.sqrt(kick2))
        self._vel = now
        prog = self.ctrl.program
        while self._seen_transitions < len(prog.transitions):
            tt, a, b = prog.transitions[self._seen_transitions]
            self._event(tt, "transition", **{"from": prog.patterns[a].name, "to": prog.patterns[b].name})
            self._seen_transitions += 1

    def _drops(self, t, pos):
        for b in np.nonzero((self.holder < 0) & (pos[:, 2] < DROP_Z))[0]:
            if b not in self._dropped:
                self._dropped.add(b)
                self._event(t, "drop", ball=int(b))

    def _collisions(self, t, pos, kick):
        free = self.holder < 0
        palms = self.ctrl.data.site_xpos[self.ctrl.palm_site]
        far = np.linalg.norm(pos[:, None] - palms[None], axis=2).min(axis=1) > NEAR_HAND
        for a in np.nonzero(free & far & (kick > KICK))[0]:
            gap = np.linalg.norm(pos - pos[a], axis=1)
            gap[a] = np.inf
            b = int(np.argmin(gap))
            pair = (min(a, b), max(a, b))
            if gap[b] < 2 * BALL_RADIUS + 0.02 and t - self._hits.get(pair, -1.0) > 0.1:
                self._hits[pair] = t
                self._event(t, "collision", balls=[int(pair[0]), int(pair[1])])

    def thrown(self, t, ball, hand, catch_time):
        self.holder[ball] = -1
        self.timeline.append((t, ball, -1))
        self.catch_due[ball] = catch_time
        self._event(t, "throw", ball=int(ball), hand=int(hand))

    def check_catch(self, side, ball, t, t_catch, seat):
        if np.linalg.norm(self.ctrl.hist[-1, ball] - seat) < CATCH_DIST:
            self.holder[ball] = side
            self.timeline.append((t, ball, side))
            self._event(t, "catch", ball=int(ball), hand=int(side))
            return "caught"
        return "missed" if t > t_catch + MISS_AFTER else "waiting"

    def avoided(self, t, ball):
        """Log that avoidance moved the throw of `ball` at `t`, once however often it looks (a hand resting
        its ball looks at every throw, juggle_hand.Hand._look_while_resting, and its push again)."""
        if (t, ball) not in self._avoided:
            self._avoided.add((t, ball))
            self._event(t, "avoid", ball=int(ball))

    def _event(self, t, kind, **fields):
        self.events.append({"t": round(float(t), 6), "kind": kind, **fields})

    # ------------------------------------------------------------------ signals after the run
    def derive(self, arrays, ctrl):
        m, t = ctrl.model, arrays["t"]
        n = len(t)
        holder = np.full((n, self.nb), -1.0)
        for te, ball, h in self.timeline:
            holder[t >= te - 1e-9, ball] = h
        pattern = np.zeros(n)
        for te, _, b in ctrl.program.transitions:
            pattern[t >= te - 1e-9] = b
        hands = []
        for site in ctrl.palm_site:
            body = m.site_bodyid[site]
            hands.append(arrays["xpos"][:, body] + _rotate(arrays["xquat"][:, body], m.site_pos[site]))
        return {"sig_ball_pos": arrays["xpos"][:, ctrl.ball_body],
                "sig_ball_vel": arrays["qvel"][:, ctrl.ball_dof].reshape(n, self.nb, 3),
                "sig_hand_pos": np.stack(hands, axis=1), "sig_holder": holder, "sig_pattern": pattern}


def outcome(events, meta=None):
    """(summary, warnings) of a juggle's events for the person who baked it: the catches, and a warning
    for dropped balls and for balls that met in the air, with the first time of each (a timing of the
    user's own can be one the juggler cannot keep, and the bake alone would not say so). With the run's
    `meta`, a tempo the rehearsal moved is said too (juggle_rehearsal): the bake is not at the beat the
    pattern's own timing gives."""
    times = {kind: [e["t"] for e in events if e["kind"] == kind] for kind in ("catch", "drop", "collision")}
    drops, hits = times["drop"], times["collision"]
    summary = f"{_count(len(times['catch']), 'catch', 'catches')}, " + ("no drop" if not drops else
                                                                      _count(len(drops), "drop", "drops"))
    warnings = []
    if drops:
        warnings.append(f"{_count(len(drops), 'ball', 'balls')} dropped, the first at {min(drops):.2f} s")
    if hits:
        warnings.append(f"{_count(len(hits), 'ball-ball collision', 'ball-ball collisions')} in the air, "
                        f"the first at {min(hits):.2f} s")
    return summary + _rehearsed((meta or {}).get("rehearsal", [])), warnings


def _rehearsed(tried):
    """What the rehearsal changed, for the summary: nothing where the pattern's own tempo kept its balls."""
    if len(tried) < 2:
        return ""
    if all(q.get("beat") == tried[0].get("beat") and q.get("dwell") == tried[0].get("dwell") for q in tried):
        return _rehearsed_ways(tried)
    own, kept = tried[0], [q for q in tried if q["first_miss"] is None]
    if kept:
        return f", {_at(kept[0], own)}{_way(kept[0])} ({_lost(kept[0], own)})"
    longest = max(tried, key=lambda q: q["first_miss"])
    what = "try" if _dwell_alone(longest, own) else "tempo"
    return (f", {_at(longest, own)}{_way(longest)}, the {what} that kept every ball longest in "
            f"rehearsal ({longest['first_miss']:.2f} s; none of the {len(tried)} tried kept them all)")


def _dwell_alone(q, own):
    """Whether try q moved the dwell alone (juggle_rehearsal.dwells), not the tempo (beat and dwell)."""
    return q["beat"] == own["beat"] and q["dwell"] != own["dwell"]


def _at(q, own):
    return f"at a dwell of {q['dwell']:.2f} s" if _dwell_alone(q, own) else f"at a beat of {q['beat']:.2f} s"


def _lost(q, own):
    said = f"dwell of {own['dwell']:.2f} s" if _dwell_alone(q, own) else f"{own['beat']:.2f} s"
    return f"its own {said} lost a ball at {own['first_miss']:.2f} s in rehearsal"


def _rehearsed_ways(tried):
    """_rehearsed where every try kept the timing (the user's, juggle_rehearsal.WAYS): only the way is said."""
    kept = [q for q in tried if q["first_miss"] is None]
    lost = f"the first try lost a ball at {tried[0]['first_miss']:.2f} s in rehearsal"
    if kept:
        return f",{_way(kept[0])} ({lost})"
    longest = max(tried, key=lambda q: q["first_miss"])
    which = f"the try{_way(longest)}" if _way(longest) else "the first try"
    return (f", as {which}, which kept every ball longest in rehearsal ({longest['first_miss']:.2f} s; none of "
            f"the {len(tried)} tried kept them all)")


def _way(tried):
    """How a rehearsal's try past the first round is told (juggle_rehearsal): a schedule's tempo moved, its
    feed-forward ahead, its collision avoidance early."""
    step = tried.get("tempo")
    ways = [f"every pattern's beat and dwell {abs(step) * 1000:.0f} ms {'longer' if step > 0 else 'shorter'}"] \
        if step else []
    ways += [said for key, value, said in (("feed_forward", "ahead", "the feed-forward ahead"),
                                            ("avoidance", "carry", "collision avoidance as the carry is planned"))
             if tried.get(key) == value]
    return " with " + " and ".join(ways) if ways else ""


def _count(n, one, many):
    return f"{n} {one if n == 1 else many}"


def _kick2(v, u, fall):
    """Squared change of velocity from u to v (3 floats each) beyond gravity's `fall` in z."""
    dx, dy, dz = v[0] - u[0], v[1] - u[1], v[2] - u[2] - fall
    return dx * dx + dy * dy + dz * dz


def _rotate(q, v):
    """Vector v (3,) turned by unit quaternions q (N, 4) (w, x, y, z)."""
    w, u = q[:, :1], q[:, 1:]
    c = np.cross(u, v)
    return v + 2 * w * c + 2 * np.cross(u, c)
