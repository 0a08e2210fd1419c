"""The throw program: beats, the throw on each beat, which ball lands where, and pattern transitions.

Beat k falls at time t_k, the hands alternating (even beats the right hand). A beat's throw value is
committed when its hand catches the ball for it (in beat order), so a pattern change requested by the
user takes effect at the next catch, the paper's "waiting until the first ball in a pattern is caught":
from the landing state there, the shortest transition throws (siteswap.transition; up to two more where
that gives the new pattern's passes the balls they pass in it) lead into the new pattern, whose beat,
dwell, release and catch positions then apply. Beat times already promised to a ball in the air never
move.
"""
from collections import deque
from dataclasses import dataclass, field

from . import juggle_patterns as jp
from . import siteswap


AIR_START = 0.1       # s: balls in the air at the start left their hand at least this long before it
#: the highest throw a pattern starts on, where it can: both first throws are from rest, and a 6 or a 7 from
#: rest left 30 cm off its catch (the shoulder at its strength). 633 starts as 336 and 645 as 456; over 40 s
#: at eight juggler heights (1.65-1.85 m) 633 then kept every ball at all eight (at six started on its 6),
#: and 645 at four (three)
REST_HIGHEST = 5
#: the highest first throw made from a catch where no start has it low enough from rest: its ball starts in the air and
#: the hand, empty, meets it first. Of every siteswap up to four throws, 30 s at 1.75 m, 8 more keep every ball and none
#: fewer (7 more at 1.65 m); over 40 s at eight juggler heights 036 keeps every ball at 8 (2 from rest), 636 at 8 (0; 7
#: with wide 6s, juggle_patterns.wide_sixes), 063 at 7 (2), 267 at 4 (2), 612 still at 8. A 7 stays from rest: 73 kept
#: its balls at 1.75 m only from rest, 37 only from the air
AIR_HIGHEST = 6
#: s from the start to that first catch, at least (beat 0 comes later if need be), about the longest meet
#: (juggle_hand.MEET_LONG): at 0.2 s 1627 and 6271 lost their balls, at 0.3 s fewer patterns kept theirs
AIR_MEET = 0.25


def hand_of(k):
    """0 left, 1 right: the right hand throws on even beats."""
    return 1 - (k % 2)


@dataclass
class Slot:
    k: int
    t: float
    pattern: int
    value: int = None         # the throw on this beat, once committed
    ball: int = None          # the ball that is thrown on this beat
    arrives: int = None       # the throw that brings it (its value)
    catch_time: float = None  # when the hand is to catch it (None: held from an earlier beat)
    catch_point: tuple = None
    shift: float = None       # how early its throw leaves, fixed when its ball is promised (a 1's, see jp.shift)
    expects: int = None       # the throw its ball was promised for, as the program then stood

    @property
    def hand(self):
        return hand_of(self.k)


@dataclass
class Program:
    patterns: list            # Pattern objects, indexed by sig_pattern
    current: int = 0
    slots: dict = field(default_factory=dict)
    queue: deque = field(default_factory=deque)   # (value, pattern) committed next, before the pattern
    phase: int = 0
    committed: int = 0        # the first beat whose value is not committed yet
    pending: int = None       # a pattern asked for, switched to at the next commit
    transitions: list = field(default_factory=list)   # (t, from, to) as they happen

    def start(self, t0):
        """Beat 0 at t0 (or AIR_MEET past the dwell), the pattern in steady state before it: (balls in hands,
        balls in the air).

        Balls landing on beats 0 and 1 start in the right and left hands, unless that beat's throw is a 6 with
        no lower start (AIR_HIGHEST); each other ball is in the air on the throw that brings it, thrown on a
        beat before 0. Returns ({beat: ball} held, [(ball, throw slot, landing slot)] in the air)."""
        p = self.patterns[self.current]
        self.phase = siteswap.start_phase(list(p.values), REST_HIGHEST)
        n = len(p.values)
        # a first throw past REST_HIGHEST, up to AIR_HIGHEST, is made from a catch: its ball is in the air
        caught = {b for b in (0, 1) if REST_HIGHEST < p.values[(self.phase + b) % n] <= AIR_HIGHEST}
        if caught:
            t0 = max(t0, p.dwell + AIR_MEET)
        self.slots[0] = Slot(0, t0, self.current)
        held, air, ball = {}, [], 0
        for back in range(1, siteswap.MAX_THROW * n + 1):
            value = p.values[(self.phase - back) % n]
            land = value - back
            if land < 0 or value == 0:
                continue
            # a throw the steady state would make after the start is made before it, a little higher
            thrown = Slot(-back, min(t0 - back * p.beat - jp.shift(p, value), -AIR_START), self.current, value)
            target = self.slot(land)
            target.ball, target.arrives = ball, value
            if land in (0, 1) and land not in caught:
                held[land] = ball
            else:
                self._promise(thrown, target, thrown.t)
                air.append((ball, thrown, target))
            ball += 1
        return held, air

    def slot(self, k):
        """Beat k, its time fixed when first asked for (at the beat of the pattern then in force)."""
        known = self.slots.get(k)
        if known is not None:
            return known
        last = max(self.slots)
        while last < k:
            prev = self.slots[last]
            self.slots[last + 1] = Slot(last + 1, prev.t + self.patterns[self.current].beat, self.current)
            last += 1
        return self.slots[k]

    def request(self, pattern):
        self.pending = None if pattern == self.current else pattern

    def commit(self, k, t):
        """The throw on beat k (committing every beat before it in order); switches pattern if asked."""
        while self.committed <= k:
            s = self.slot(self.committed)
            if self.pending is not None:
                self._switch(s.k, t)
            s.value, s.pattern = self._next_value()
            if s.ball is None and s.value:
                s.value = 0       # its ball was dropped: the beat stays empty
            self.committed += 1
            if s.value:
                self._land(s)
        return self.slots[k].value

    def _next_value(self):
        if self.queue:
            return self.queue.popleft()
        p = self.patterns[self.current]
        value = p.values[self.phase]
        self.phase = (self.phase + 1) % len(p.values)
        return value, self.current

    def _switch(self, k, t):
        mask = 0
        for i in range(siteswap.MAX_THROW + 1):
            s = self.slots.get(k + i)
            if s is not None and s.ball is not None:
                mask |= 1 << i
        new, old = self.patterns[self.pending], self.patterns[self.current]
        before = [self.slots[j].value for j in (k - 2, k - 1) if j in self.slots and j < self.committed]
        landing = [self.slots[k + i] if mask >> i & 1 else None for i in range(mask.bit_length())]
        promised = [s.expects if s else None for s in landing]
        arrivals = [s.arrives if s else None for s in landing]
        rules = dict(promised=promised, before=before, tight=jp.tight_passes(new),
                     tight_beats=self._tight_beats(k, old, new, len(promised)),
                     passes_in_a_row=min(old.beat, new.beat) >= jp.BACK_TO_BACK_BEAT - 1e-9, arrivals=arrivals)
        # no throw higher than either pattern's, if the rules allow it (a 6 between fountain and shower fails)
        for highest in (max(max(new.values), max(old.values)), siteswap.MAX_THROW):
            try:
                throws, phase = siteswap.transition(mask, list(new.values), highest=highest, **rules)
                break
            except ValueError:
                continue
        else:                       # balls were dropped: the new pattern cannot be reached
            self.pending = None
            return
        self.queue = deque((v, self.pending) for v in throws)
        self.transitions.append((t, self.current, self.pending))
        self.current, self.phase, self.pending = self.pending, phase, None

    def _tight_beats(self, k, old, new, settle):
        """From beat k on, as far as the beats' times are set and one beat past: whether a 1 there would leave
        its hand less than jp.EASY_VACANT after its throw two beats before (siteswap.transition's rule
        `tight`), at the times the beats keep. A beat promised to a ball keeps the old pattern's pass timing
        (its shift is set), the others take the new pattern's; the first beat not made yet comes a new beat
        after the last. The cascade into 441 passed a ball 0.19 s after its hand's 4 (one gap the cascade's
        0.26 s beat, one 441's 0.27), and the hand missed it."""
        last = max(self.slots)
        times = {j: s.t for j, s in self.slots.items() if j >= k - 2}
        times[last + 1] = times[last] + new.beat
        out = []
        for j in range(k, last + 2):
            p = old if j - k < settle else new
            gap = times[j] - times[j - 2] if j - 2 in times else 2 * new.beat   # no beat 2 before the first
            out.append(jp.tight_passes(p, gap))
        return out

    def _land(self, s):
        target = self.slot(s.k + s.value)
        target.ball, target.arrives = s.ball, s.value
        if s.value == 2:
            target.catch_time = None   # held: the ball never leaves the hand
        else:
            self._promise(s, target, self.throw_time(s.k))

    def _promise(self, thrown, target, t_throw):
        """The catch a throw aims at: its beat's throw time less the dwell, at the catch height for it. A 1
        flies at least MIN_PASS, the catching hand holding it less (in a transition, where beats come at
        the old pattern's times)."""
        p = self.patterns[thrown.pattern]
        target.shift = target.t - self.throw_time(target.k)
        target.expects = self.peek(target.k)
        target.catch_time = self.throw_time(target.k) - p.dwell
        if thrown.value == 1:
            target.catch_time = max(target.catch_time, t_throw + jp.MIN_PASS)
        target.catch_point = jp.catch_point(p, target.hand, thrown.value, self.peek(target.k))

    def throw_time(self, k):
        """When beat k's throw leaves the hand (a 1 a little before the beat, see juggle_patterns.shift); once a
        ball is promised to the beat, the time it was promised for, even if a pattern change alters the throw."""
        s = self.slot(k)
        if s.shift is not None:
            return s.t - s.shift      # its ball was promised: the hand keeps that time, whatever it throws
        committed = k < self.committed
        p = self.patterns[s.pattern if committed else self.current]
        return s.t - jp.shift(p, s.value if committed else self.peek(k))

    def lose(self, ball):
        """A ball that was not caught: the beats still waiting for it stay empty."""
        for s in self.slots.values():
            if s.ball == ball and s.k >= self.committed:
                s.ball = None

    def peek(self, k):
        """The value beat k will get if nothing changes (committed or not)."""
        if k < self.committed:
            return self.slots[k].value
        i = k - self.committed
        if i < len(self.queue):
            return self.queue[i][0]
        p = self.patterns[self.current]
        return p.values[(self.phase + i - len(self.queue)) % len(p.values)]

    def will_land(self, k):
        """Whether a ball is (or, as the program stands, will be) thrown on beat k."""
        if self.slot(k).ball is not None:
            return True
        return any(j + self.peek(j) == k for j in range(max(0, k - siteswap.MAX_THROW), k)
                   if j >= self.committed)
