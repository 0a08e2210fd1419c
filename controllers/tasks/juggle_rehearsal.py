"""Rehearsal: the juggler tries a clip before the bake, at tempos near its own or, at a timing given, its ways.

The paper's juggler juggles at the timing it is given, and so does this one where the user gives a dwell or a
flight: there it tries only its own ways (WAYS: the feed-forward at the tick's start or ahead, collision
avoidance at the push or as the carry is planned, as in the rounds below) at that timing, and the bake
juggles the first that kept every ball, else the one that kept them longest. A schedule is tried in those
ways at its patterns' timings first, and where those are their own (no dwell or flight given), then at the
tempos below, every pattern's beat and dwell moved together (_schedule_options). Where the user gives neither
a dwell nor a flight, the pattern's default timing (juggle_patterns.resolve) is where the juggler starts, not
a promise: it juggles the clip at it and, if a ball drops or two meet in the air, stops there and juggles it
at each of TEMPOS in turn (the beat and the dwell moved together, so the empty hand's time moves by the same),
and the bake juggles the first tempo that kept every ball to the clip's end. Where none did, it tries them
again with the arms' feed-forward formed ahead, at the tick's end
(juggle_control.JuggleController._feed_forward_ahead), then at SLOWER with either feed-forward, then all of
those again with collision avoidance looking as each carry is planned, not only at its push
(juggle_hand.Hand._avoid_early), then, at its own beat, with the dwell alone moved by each of DWELLS in each
of the four ways (`dwells`), and failing that the bake juggles the try that kept them longest. A rehearsal is
the bake's own deterministic simulation, so the same inputs and seed choose the same tempo; the try that kept
every ball is the bake itself, which the operator and the command line keep instead of simulating it again
(Trial.as_bake). The trials are runs in their own right (Trial, yielded by `rehearse`): the operator and the
command line make them in steps (staged.Staged), so the status bar and stderr show them and Esc stops them
like the bake.

Measured on every siteswap of up to four throws (383, 30 s, 1.75 m): 188 keep every ball at the default tempo,
230 with the tempos (744, 753 and 447 among the 42 more; of those with a 7, 42 of 163 instead of 21), 261 with
the second round too (615 and 6451 among the 31 more; at 1.65 m, 132, 193 and 244), each try covering the
clip's first 10 s, and 276 with each covering the whole clip (1227, 267 and 7702 among the 15 more, each kept
through 10 s by a tempo that dropped a ball later; at 1.65 m, 268, 552 among the 24 more), and 285 with the
third round, 40 ms slower (17, 71, 1623 and 5313 and their rotations; at 1.65 m, 272); none that kept them
before stops. Measured again on the code of 2026-12-21, the first three rounds keep 297 (281 at 1.65 m), and
the fourth, collision avoidance as each carry is planned, 317 (296): 615, 2374 and the rotations of 0673,
0677, 1757, 2675 and 5357 among the 20 more. Each tempo tried alone, 20 ms faster gained 28, 20 ms slower 8
and 40 ms faster 30, overlapping. The named patterns, and every pattern that one of the tempos keeps through
the clip, juggle exactly as before: the feed-forward ahead is tried only after them all, 40 ms slower after
both, and the avoidance early after all of those. At a timing given: the default timings of the 358 of them
that repeat no shorter one, given as the user's, keep every ball in 236 instead of 164 in the first way alone
(30 s, 1.75 m), and 94 of 96 switches between two siteswaps (10 s each) instead of 88.
"""
from dataclasses import replace

from ..errors import InputError, SimulationError
from ..sim import Runner
from . import juggle_patterns as jp

TEMPOS = (0.0, -0.02, 0.02, -0.04)   # s added to the default beat and dwell, in the order tried
#: s added in the third round, after TEMPOS at both feed-forwards: 40 ms slower kept 17, 71, 1623 (and its
#: rotations) and 5313, where 60 and 80 ms faster kept none (since the scoop turns up within the arm's reach,
#: juggle_hand.REACH_DIP, those keep their balls in the first two rounds, and 1344 and 3441 kept theirs in this
#: one until a hand resting its ball looked for balls to clear while it waited, juggle_hand.Hand._look_while_resting:
#: now at their own tempo)
SLOWER = (0.04,)
#: s added to the dwell alone (the beat kept), in the order tried, in the fifth round, after all of the others:
#: a shorter dwell leaves the empty hand longer for its next catch and the balls fly longer; a longer one gives
#: the carry longer and the balls shorter, lower flights
DWELLS = (-0.02, 0.02, -0.04, 0.04)
RATE = 10.0                  # Hz: the trace of a try made in one go (staged.drive), which nobody keeps
MISSES = ("drop", "collision")
AHEAD = {"feed_forward": "ahead"}   # what marks a try with the feed-forward ahead in `tried`
EARLY = {"avoidance": "carry"}      # ... and one whose collision avoidance looks as the carry is planned
#: events of a try between two looks for its first miss (a try stops there: what follows is not needed)
CHECK_EVENTS = 100


def tempos(p, steps=TEMPOS):
    """Pattern p at each of `steps` that Shannon's theorem and the hands' time allow (TEMPOS: p itself
    first)."""
    return _allowed(shifted(p, step) for step in steps)


def shifted(p, step):
    """Pattern p with `step` seconds added to its beat and its dwell (p itself at 0)."""
    return replace(p, beat=round(p.beat + step, 4), dwell=round(p.dwell + step, 4)) if step else p


def schedule_steps(patterns, steps):
    """The `steps` (s, none of them 0) that every one of a schedule's `patterns` allows as a tempo
    (tempos)."""
    return [step for step in steps if step and all(len(tempos(p, (step,))) == 1 for p in patterns)]


def dwells(p, steps=DWELLS):
    """Pattern p with its dwell moved by each of `steps`, its beat kept, where the timing allows."""
    return _allowed(replace(p, dwell=round(p.dwell + step, 4)) for step in steps)


def _allowed(timings):
    out = []
    for q in timings:
        try:
            jp.check_timing(q, "--pattern")
        except InputError:
            continue
        out.append(q)
    return out


#: the ways a timing given by the user is rehearsed, in the order tried: the rounds above at its one tempo
WAYS = [{"ahead": ahead, "avoid_early": early} for early in (False, True) for ahead in (False, True)]


def rehearse(build, pattern, own_timing=True, schedule=None):
    """Generator: yields each try's Trial for the caller to run to its end (staged.drive, staged.Staged),
    and returns (pattern, way, tried): the tempo to juggle `pattern` at, how (`way`: whether with the
    feed-forward ahead, whether with collision avoidance early), and what each try did.

    `build(p, way)` makes the Scenario of the clip with pattern p, made `way` (keywords of juggle._build).
    Where the user gave the timing (`own_timing` False: a dwell or a flight of their own), the juggler keeps
    it and only the ways are tried (WAYS).
    A schedule (`schedule`: its Patterns; `pattern` None) is tried in the ways at its patterns' timings
    first, and, where those are their own, then at each tempo the patterns all allow, every pattern's beat
    and dwell moved together (_schedule_options): there `build(step, way)` takes the seconds added, and the
    first item returned is that step.
    `tried` lists, per try, its beat, dwell (for a schedule, the step as `tempo`, where not 0) and the time
    of its first drop or collision (None: it kept every ball), with `"feed_forward": "ahead"` for a try with
    the feed-forward ahead and `"avoidance": "carry"` for one with collision avoidance early."""
    if schedule is not None:
        options = _schedule_options(schedule, own_timing)
    elif own_timing:
        options = [(q, {"ahead": ahead, "avoid_early": early}) for early in (False, True)
                   for steps in (TEMPOS, SLOWER) for ahead in (False, True) for q in tempos(pattern, steps)]
        options += [(q, way) for way in WAYS for q in dwells(pattern)]
    else:
        options = [(pattern, way) for way in WAYS]
    what = "tempo" if own_timing and schedule is None else "try"
    tried, best, best_miss = [], options[0], -1.0
    for k, (q, way) in enumerate(options):
        trial = Trial(build(q, way), f"rehearsing {what} {k + 1} of {len(options)}")
        yield trial
        miss = trial.first_miss()
        if schedule is not None:
            timing = {"tempo": q} if q else {}
        else:
            timing = {"beat": q.beat, "dwell": q.dwell}
        tried.append({**timing, "first_miss": miss, **_marks(way)})
        if miss is None:
            return q, way, tried
        if miss > best_miss:
            best, best_miss = (q, way), miss
    return (*best, tried)


def _schedule_options(patterns, own_timing):
    """(step, way) of a schedule's tries: each of WAYS at its patterns' timings (step 0), then, at their own
    timings, the rounds a pattern's tempos are tried in (rehearse), at the steps all its patterns allow.

    The ways at its timings come first, so a schedule they keep juggles as it did before tempos were tried
    (the issue's schedule, in the first way at 1.55-2.0 m). Measured before the small juggler's dive moved
    out from a pass (juggle_hand.Hand._dive_out), the issue's schedule at 1.6 and 1.5 m dropped a ball in
    the shower 1.3-2.6 s after its switch in every way, and kept them 20 and 40 ms slower; since, the ways keep
    it at 1.4-1.6 m; of the 24 switches between two of cascade, shower and fountain at 1.3-1.45 m (3 s,
    then 5 s), 18 keep every ball in the ways, 3 more at a tempo moved (the shower into the cascade at 1.35
    m 20 ms slower, with the feed-forward ahead), and 3, out of the shower at 1.3 and 1.35 m, not at all."""
    options = [(0.0, way) for way in WAYS]
    if own_timing:
        options += [(step, {"ahead": ahead, "avoid_early": early}) for early in (False, True)
                    for steps in (TEMPOS, SLOWER) for ahead in (False, True)
                    for step in schedule_steps(patterns, steps)]
    return options


def _marks(way):
    """What marks a try in `tried` beyond its tempo: its feed-forward ahead, its avoidance early."""
    return {**(AHEAD if way["ahead"] else {}), **(EARLY if way["avoid_early"] else {})}


class Trial:
    """One tempo rehearsed, run in steps by whoever drives the rehearsal; it stops at its first miss. A
    failed simulation ends the trial, at the time it failed, instead of the bake.

    Its run records at RATE unless the driver asks for the bake's own trace rate and frames first
    (`record_as`); then a trial that kept every ball to the end is the bake (`as_bake`)."""

    def __init__(self, scn, label):
        self.scn, self.label = scn, label
        self.runner, self.recorded = None, None
        self.failed_at, self.finished, self._seen = None, False, 0

    def record_as(self, trace_rate, frame_times):
        """Record as the bake records, so that this trial can be the bake; before it starts."""
        assert self.runner is None, "record_as comes before the trial's first advance"
        self.recorded = (trace_rate, frame_times)

    @property
    def done(self):
        return self.finished

    @property
    def fraction(self):
        return 1.0 if self.finished else (self.runner.fraction if self.runner else 0.0)

    def advance(self, events=None):
        """Run up to `events` more events (all when None), looking for a miss every CHECK_EVENTS; return
        the fraction done."""
        if self.finished:
            return 1.0
        if self.runner is None:
            self.runner = Runner(self.scn, *(self.recorded or (RATE,)))
        left = events
        try:
            while not self.runner.done and (left is None or left > 0):
                chunk = CHECK_EVENTS if left is None else min(left, CHECK_EVENTS)
                self.runner.advance(chunk)
                left = None if left is None else left - chunk
                if self._missed():
                    self.finished = True
                    return self.fraction
            if self.runner.done:
                self.runner.result()   # the full run's last check: no non-finite state
                self.finished = True
        except SimulationError:
            self.failed_at, self.finished = float(self.scn.data.time), True
        return self.fraction

    def _missed(self):
        events = self.scn.controller.events
        new, self._seen = events[self._seen:], len(events)
        return any(e["kind"] in MISSES for e in new)

    def first_miss(self):
        """When the trial first dropped a ball or had two meet, or failed outright; None if never."""
        if not self.finished:
            self.advance()
        if self.failed_at is not None:
            return self.failed_at
        misses = [e["t"] for e in self.scn.controller.events if e["kind"] in MISSES]
        return min(misses) if misses else None

    def as_bake(self, scn):
        """This trial's Runner, run to its end, as the bake of `scn`: where it recorded as the bake records,
        kept every ball to the end, and was built as `scn` is (the same parameters, and the same meta but
        the rehearsal's, which `scn` carries and the result takes); else None."""
        if self.recorded is None or self.runner is None or not self.runner.done or self.first_miss() is not None:
            return None
        own, other = self.scn, scn
        if (own.task, own.params, own.seed, own.seconds) != (other.task, other.params, other.seed, other.seconds) \
                or _but_rehearsal(own.extra_meta) != _but_rehearsal(other.extra_meta):
            return None
        own.extra_meta = other.extra_meta
        return self.runner


def _but_rehearsal(meta):
    """A scenario's meta without what its rehearsal tried."""
    return {k: v for k, v in meta.items() if k != "rehearsal"}
