"""Vanilla (asynchronous) siteswaps: validation, landing states and transitions (physics_facts section 5).

A siteswap lists throws, one per beat, the hands alternating; a throw of n is thrown again n beats later
(odd throws cross to the other hand, even ones come back to the thrower; 2 is a ball held in the hand,
0 an empty beat). A pattern is valid when the average of the throws is a whole number of balls (the
average theorem) and no two balls land on the same beat, i.e. the values (t_i + i) mod n are all
distinct (the permutation test). 432 averages 3 but fails: 4+0 and 3+1 both land on beat 1 (mod 3).

The landing state before a beat is the set of coming beats at which a ball lands, as a bit mask (bit i:
a ball lands i beats from now). Transitions between patterns search these states breadth first.
"""
from collections import deque

from ..errors import InputError

MAX_THROW = 7
BALLS = (3, 5)
OPTION = "--pattern"


def parse(text, option=OPTION):
    """The throws of siteswap `text` (a string of digits), checked; InputError with the reason if not."""
    text = str(text).strip()
    allowed = "a vanilla siteswap: digits 0-7 whose average is 3 to 5 balls (e.g. 3, 51, 531, 441)"
    if not text or not text.isdigit():
        raise InputError(option, text, f"not a siteswap; {allowed}")
    values = [int(c) for c in text]
    if max(values) > MAX_THROW:
        raise InputError(option, text, f"throws go up to {MAX_THROW}; {allowed}")
    check(values, text, option)
    return values


def check(values, text=None, option=OPTION):
    """Raise InputError unless `values` pass the average and permutation rules with 3 to 5 balls."""
    text = text or "".join(map(str, values))
    n, total = len(values), sum(values)
    if total % n:
        raise InputError(option, text, f"the average of the throws, {total}/{n}, is not a whole number of balls "
                                       "(average theorem)")
    balls = total // n
    if not BALLS[0] <= balls <= BALLS[1]:
        raise InputError(option, text, f"{balls} balls; the juggler juggles {BALLS[0]} to {BALLS[1]}")
    seen = {}
    for i, t in enumerate(values):
        land = (t + i) % n
        if land in seen:
            j = seen[land]
            raise InputError(option, text, f"two balls land together: the throws {values[j]} (beat {j}) and {t} "
                                           f"(beat {i}) both land on beat {land} (mod {n}), (t_i + i) mod n repeats")
        seen[land] = i
    return balls


def balls(values):
    return sum(values) // len(values)


def state(values, phase):
    """Landing state just before throw number `phase` of the periodic pattern `values`."""
    n, mask = len(values), 0
    for back in range(1, MAX_THROW * n + 1):
        t = values[(phase - back) % n]
        if t - back >= 0:
            mask |= 1 << (t - back)
    return mask


def throw(mask, value):
    """The state after throwing `value` from state `mask`, or None where the throw is not possible."""
    has_ball = mask & 1
    if value == 0:
        return mask >> 1 if not has_ball else None
    if not has_ball or (mask >> 1) & (1 << (value - 1)):
        return None
    return (mask >> 1) | (1 << (value - 1))


#: throws tried first in a transition: ordinary throws before holds, empty beats and quick passes
PREFERRED = (3, 4, 5, 2, 6, 1, 7, 0)
#: how many throws longer than the shortest a transition may be to keep its passes' arrivals (transition):
#: a 1 caught off its own throw comes at another time and place. Into 531 (whose 1 passes a 5), a 3 landing
#: on its first 1 came low and wide 0.15 s after the hand's 5, and the hand missed it; measured on the 56
#: switches between two of cascade, shower, fountain, 441, 531, 423, 5241 and 42 (10 s each, 1.75 m), the
#: shower, the fountain, 423 and 42 into 531 keep every ball with the arrivals kept (55 of 56, 51 before)
SPARE_THROWS = 2
#: the least throw after which a hand's next 1 must pass the ball its pattern gives it (_arrivals_kept): the
#: hand comes down from high to catch for the pass. Asked of every 1, the rule's changed transitions also
#: lost the cascade into 441 (6 s each: a collision 2.5 s after the switch) and 42 into 51414
HIGH_BEFORE_PASS = 5


def transition(mask, values, promised=(), before=(), tight=False, highest=MAX_THROW, tight_beats=(),
               passes_in_a_row=True, arrivals=()):
    """(throws, phase): the shortest throws from state `mask` into pattern `values`, entering at `phase`,
    none higher than `highest`.

    Three timing rules narrow the choice (all off by default):
    - `promised` gives, for the first beats, the throw each beat's ball was promised to its hand for (None
      for an empty beat); a ball promised for a 1 is passed or held (2) there, and no other becomes a 1.
      A 1 leaves early and is caught high and soon, another throw on the beat: a ball caught for one
      cannot be thrown as the other;
    - `tight`: no 1 from a hand whose throw two beats before was an ordinary throw (not a 1, a hold or an
      empty beat): the new pattern's early pass leaves that hand no time to catch (the shower's timing).
      `before` gives the throws on the two beats before the switch, for that rule. `tight_beats` says, for
      the first beats, whether the rule holds there (`tight` beyond): their times may be the old pattern's,
      set before the switch (441 into the cascade passes its promised 1 at 441's beat, not tight there,
      though at the cascade's it would be);
    - `passes_in_a_row` False: no 1 straight after a 1 (the ball just passed, passed straight back), which
      needs a longer beat than most patterns have (juggle_patterns.BACK_TO_BACK_BEAT).

    And one preference: `arrivals` gives, for the first beats, the throw whose ball lands there (None for
    none). Then, of the transitions up to SPARE_THROWS longer than the shortest, the first is taken where
    each 1 of the new pattern that its hand passes two beats after a throw of HIGH_BEFORE_PASS or more
    passes a ball that arrives by the pattern's own throw for that 1, or a held one (_arrivals_kept); the
    shortest where none does."""
    n = len(values)
    entries = {}
    for phase in range(n):
        entries.setdefault(state(values, phase), []).append(phase)

    settle = len(promised)

    def fits(last2, value, beat):
        rule = tight_beats[beat] if beat < len(tight_beats) else tight
        return _keeps_timing(promised[beat] if beat < settle else None, value) and \
            not (rule and value == 1 and len(last2) == 2 and last2[0] not in (0, 1, 2)) and \
            not (not passes_in_a_row and value == 1 and last2[-1:] == (1,))

    def entries_after(cur, last2, path):
        """The phases the pattern may be entered at after `path`, the timing rules kept."""
        beat, found = len(path), []
        for phase in entries.get(cur, ()):
            seq = list(last2)
            for j in range(max(2, settle - beat, len(tight_beats) - beat)):
                value = values[(phase + j) % n]
                if not fits(tuple(seq[-2:]), value, beat + j):
                    break
                seq.append(value)
            else:
                found.append(phase)
        return found

    def kept(path, phases):
        return next((phase for phase in phases if _arrivals_kept(values, phase, path, arrivals)), None)

    start = tuple(before[-2:])
    shortest = None
    phases = entries_after(mask, start, [])
    if phases:
        phase = kept([], phases)
        if phase is not None:
            return [], phase
        shortest = ([], phases[0])
    seen, queue = {(mask, start, 0, ())}, deque([(mask, start, [])])
    while queue:
        cur, last2, path = queue.popleft()
        if shortest is not None and len(path) >= len(shortest[0]) + SPARE_THROWS:
            break
        for v in PREFERRED:
            nxt = throw(cur, v) if v <= highest else None
            if nxt is None or not fits(last2, v, len(path)):
                continue
            after, seq = (last2 + (v,))[-2:], path + [v]
            phases = entries_after(nxt, after, seq)
            if phases:
                phase = kept(seq, phases)
                if phase is not None:
                    return seq, phase
                shortest = shortest or (seq, phases[0])
            key = (nxt, after, min(len(seq), settle), _in_flight(seq) if arrivals else ())
            if key not in seen:
                seen.add(key)
                queue.append((nxt, after, seq))
    if shortest is not None:
        return shortest
    raise ValueError(f"no transition from state {mask:b} into {values}")


def _in_flight(path):
    """(beats ahead, value) of the path's throws still in the air after it."""
    return tuple(sorted((j + v - len(path), v) for j, v in enumerate(path) if v and j + v >= len(path)))


def _arrivals_kept(values, phase, path, arrivals):
    """Whether each 1 of `values` that its hand passes right after a high throw (HIGH_BEFORE_PASS), entered
    at `phase` after the throws `path`, passes a ball that arrives by the throw that lands on that 1 in the
    pattern itself, or one held there (a 2), over the beats the balls in the air at the switch (`arrivals`,
    by beat) and the path's own throws reach."""
    if not arrivals:
        return True
    n, start = len(values), len(path)
    lands = {beat: v for beat, v in enumerate(arrivals) if v}
    lands.update({j + v: v for j, v in enumerate(path) if v})
    for beat in range(start, start + MAX_THROW + 1):
        at = (phase + beat - start) % n
        after_high = values[(at - 2) % n] >= HIGH_BEFORE_PASS
        if values[at] == 1 and after_high and lands.get(beat, 2) not in (2, _arriving(values, at)):
            return False
    return True


def _arriving(values, at):
    """The throw of periodic pattern `values` whose ball lands on throw number `at`."""
    return next(v for v in range(1, MAX_THROW + 1) if values[(at - v) % len(values)] == v)


def _keeps_timing(promised, value):
    """Whether a ball promised for the throw `promised` (None: no promise) may be thrown as `value`."""
    if promised is None:
        return True
    return value in (1, 2) if promised == 1 else value != 1


def start_phase(values, highest=MAX_THROW):
    """Where to start a pattern from rest with one ball in each hand: the first two throws are real throws
    (not 0 or 1), so the balls for beats 0 and 1 are already caught and the rest are in the air; of those
    starts, the first whose two throws (both from rest) are no higher than `highest`, if there is one."""
    n = len(values)
    starts = [phase for phase in range(n) if values[phase] not in (0, 1) and values[(phase + 1) % n] != 0
              and state(values, phase) & 3 == 3]
    if starts:
        low = [phase for phase in starts if max(values[phase], values[(phase + 1) % n]) <= highest]
        return (low or starts)[0]
    for phase in range(n):
        if values[phase] not in (0, 1):
            return phase
    return 0
