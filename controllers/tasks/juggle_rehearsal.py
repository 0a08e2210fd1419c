"""Rehearsal: a juggler left to pick its own tempo tries it before the bake.

The paper's juggler juggles at the timing it is given. Here, where the user gives neither a dwell nor a
flight, the pattern's default timing (juggle_patterns.resolve) is where the juggler starts, not a promise:
it juggles the first REHEARSAL seconds at it and, if a ball drops or two meet in the air, at each of
TEMPOS in turn (the beat and the dwell moved together, so the empty hand's time moves by the same), and
the bake juggles the first tempo that kept every ball. Where none did, it tries them again with the arms'
feed-forward formed ahead, at the tick's end (juggle_control.JuggleController._feed_forward_ahead), and
failing that the bake juggles the try that kept them longest. A rehearsal is the bake's own deterministic
simulation, so the same inputs and seed choose the same tempo. The trials are runs in their own right
(Trial, yielded by `rehearse`): the operator and the command line make them in steps (staged.Staged), so
the status bar and stderr show them and Esc stops them like the bake.

Measured on every siteswap of up to four throws (383, 30 s, 1.75 m): 188 keep every ball at the default
tempo, 230 with the tempos (744, 753 and 447 among the 42 more; of those with a 7, 42 of 163 instead of 21),
261 with the second round too (615 and 6451 among the 31 more; at 1.65 m, 132, 193 and 244), and none that
kept them before stops. Each tempo tried alone, 20 ms faster gained 28, 20 ms slower 8 and 40 ms faster 30,
overlapping. The named patterns, and every pattern that one of the tempos keeps through the rehearsal,
juggle exactly as before: the feed-forward ahead is tried only after them all.
"""
from dataclasses import replace

from ..errors import InputError, SimulationError
from ..sim import Runner
from . import juggle_patterns as jp

REHEARSAL = 10.0             # s juggled at each tempo tried (of the failures, 9 in 10 show within 5 s)
TEMPOS = (0.0, -0.02, 0.02, -0.04)   # s added to the default beat and dwell, in the order tried
RATE = 10.0                  # Hz: a rehearsal's trace is not kept (and the motion does not depend on its rate)
MISSES = ("drop", "collision")
AHEAD = {"feed_forward": "ahead"}   # what marks a try of the second round in `tried`


def tempos(p):
    """Pattern p at each of TEMPOS that Shannon's theorem and the hands' time allow (p itself first)."""
    out = []
    for step in TEMPOS:
        q = replace(p, beat=round(p.beat + step, 4), dwell=round(p.dwell + step, 4)) if step else p
        try:
            jp.check_timing(q, "--pattern")
        except InputError:
            continue
        out.append(q)
    return out


def rehearse(build, pattern, seconds):
    """Generator: yields each try's Trial for the caller to run to its end (staged.drive, staged.Staged),
    and returns (pattern, ahead, tried): the tempo to juggle `pattern` at, whether with the feed-forward
    ahead, and what each try did.

    `build(p, seconds, ahead)` makes the Scenario of pattern p for that many seconds. `tried` lists, per
    try, its beat, dwell and the time of its first drop or collision (None: it kept every ball), and
    `"feed_forward": "ahead"` for a try of the second round."""
    tried, best, best_miss = [], (pattern, False), -1.0
    options = [(q, ahead) for ahead in (False, True) for q in tempos(pattern)]
    for k, (q, ahead) in enumerate(options):
        trial = Trial(build(q, min(seconds, REHEARSAL), ahead), f"rehearsing tempo {k + 1} of {len(options)}")
        yield trial
        miss = trial.first_miss()
        tried.append({"beat": q.beat, "dwell": q.dwell, "first_miss": miss, **(AHEAD if ahead else {})})
        if miss is None:
            return q, ahead, tried
        if miss > best_miss:
            best, best_miss = (q, ahead), miss
    return (*best, tried)


class Trial:
    """One tempo rehearsed, run in steps by whoever drives the rehearsal; its trace is not kept. A failed
    simulation ends the trial, at the time it failed, instead of the bake."""

    def __init__(self, scn, label):
        self.runner, self.label, self.failed_at, self.finished = Runner(scn, RATE), label, None, False

    @property
    def done(self):
        return self.finished

    @property
    def fraction(self):
        return 1.0 if self.finished else self.runner.fraction

    def advance(self, events=None):
        """Run up to `events` more events (all when None); return the fraction done."""
        if self.finished:
            return 1.0
        try:
            self.runner.advance(events)
            if self.runner.done:
                self.runner.result()   # the full run's last check: no non-finite state
                self.finished = True
        except SimulationError:
            self.failed_at, self.finished = float(self.runner.scn.data.time), True
        return self.fraction

    def first_miss(self):
        """When the trial first dropped a ball or had two meet, or failed outright; None if never."""
        if not self.finished:
            self.advance()
        if self.failed_at is not None:
            return self.failed_at
        misses = [e["t"] for e in self.runner.scn.controller.events if e["kind"] in MISSES]
        return min(misses) if misses else None
