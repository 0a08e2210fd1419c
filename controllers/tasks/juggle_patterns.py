"""The juggling patterns: each is release positions, catch positions and flight times (the paper's
"Juggling Patterns"), with one catching and throwing routine for all of them.

Named patterns:
- cascade = siteswap 3: every throw crosses, thrown inside (8 cm from the midline) and caught outside
  (28 cm), so each throw passes under the arriving balls (physics_facts section 5: 7 and 30 cm).
- shower = 51: the right hand throws every ball high across (5), the left passes it straight back low (1).
- fountain = 4440: our reading for three balls, hands that never pass a ball: the right hand keeps two
  balls going in a column of 4s, the left hand one ball, every throw the same 4 in height, the left
  throwing on alternate left beats (the 0). 42 would leave the left hand holding its ball still.
Any other vanilla siteswap with 3 to 5 balls juggles with the same geometry by throw: odd throws cross
like the cascade, even ones rise inside and fall outside the same hand, 1s are quick low passes, 2s are
held, 0s are empty beats.

Timing: throws fall on beats b apart, hands alternating, and a ball stays in the hand for the dwell D
before it is thrown again, so a throw of n flies n b - D. Shannon's theorem (F + D) H = (V + D) N,
with H = 2 hands, N balls and V the hand's empty time, ties the flight F of the pattern's average throw
to the dwell and the beat: b = (F + D) / N and V = 2 b - D. A 1-throw flies b - D'; the hand that catches
it uses a shorter dwell D' so the pass flies at least `MIN_PASS` s.
"""
from dataclasses import dataclass

from ..errors import InputError
from . import siteswap

NAMED = {"cascade": "3", "shower": "51", "fountain": "4440"}
#: name: (beat s, dwell s). The hand reverses the ball's g F of velocity within the dwell, scooping about
#: g F D / 8 deep; Juggling Lab's cascade (F 0.59 s, D 0.45 s) would scoop 32 cm, past the arm's reach
#: at that height, so the dwell ratio here is 0.5 (a 17 cm scoop) at 3.7 throws/s. The shower is faster
#: so its 5s stay about 1 m high; the fountain's 4s rise 0.5 m.
TIMING = {"cascade": (0.27, 0.27), "shower": (0.22, 0.18), "fountain": (0.23, 0.26)}
DEFAULT_TIMING = (0.26, 0.26)
MIN_PASS = 0.12       # s: the shortest 1-throw, long enough for the catching hand to meet it
MIN_DWELL = 0.08      # s: the hand needs this long to stop a ball and throw it again
MIN_VACANT = 0.12     # s: the empty hand needs the 0.05 s follow and a short meet
MAX_FLIGHT = 1.6      # s: a 3 m rise; higher throws leave the camera and the arm's accuracy
DWELL_RANGE = (0.05, 1.0)
FLIGHT_RANGE = (0.15, 2.0)

#: lateral offsets from the midline (m, outward positive) and heights (m) by kind of throw
X_HANDS = 0.34        # in front of the shoulders, forearms a little above level
Z_RELEASE = 1.16
Z_CATCH = 1.20
GEOMETRY = {
    "cross": {"release": 0.08, "catch": 0.28},
    "self": {"release": 0.17, "catch": 0.30},
    "pass": {"release": 0.10, "catch": 0.12},
}
Z_PASS_CATCH = 1.14   # a pass is caught low, under the high throws
REST = (0.30, 0.18, 1.08)   # where a hand holding a ball (2) waits: x, lateral, z


@dataclass(frozen=True)
class Pattern:
    name: str
    values: tuple
    beat: float
    dwell: float

    @property
    def balls(self):
        return siteswap.balls(self.values)

    @property
    def flight(self):
        """Shannon's F: the flight of the pattern's average throw."""
        return self.balls * self.beat - self.dwell


def kind(value):
    if value == 1:
        return "pass"
    return "cross" if value % 2 else "self"


def release_point(hand, value):
    """Where hand (0 left, 1 right) releases a throw of `value` (x, y, z in the world)."""
    side = 1.0 if hand == 0 else -1.0
    return (X_HANDS, side * GEOMETRY[kind(value)]["release"], Z_RELEASE)


def catch_point(hand, value):
    """Where hand catches a ball that arrives from a throw of `value`."""
    side = 1.0 if hand == 0 else -1.0
    z = Z_PASS_CATCH if value == 1 else Z_CATCH
    return (X_HANDS, side * GEOMETRY[kind(value)]["catch"], z)


def rest_point(hand):
    side = 1.0 if hand == 0 else -1.0
    return (REST[0], side * REST[1], REST[2])


def catch_dwell(pattern, value):
    """The dwell for a ball arriving from a throw of `value`: a pass must fly at least MIN_PASS."""
    if value == 1:
        return min(pattern.dwell, pattern.beat - MIN_PASS)
    return pattern.dwell


def resolve(text, dwell=None, flight=None, option="--pattern"):
    """The Pattern for `text` (a name or a siteswap) with the user's dwell and flight, checked."""
    name = str(text).strip().lower()
    values = siteswap.parse(NAMED.get(name, name), option)
    beat, d = TIMING.get(name, DEFAULT_TIMING)
    if dwell is not None:
        d = _in_range("--dwell", dwell, DWELL_RANGE, "a dwell in seconds")
    n = siteswap.balls(values)
    if flight is not None:
        f = _in_range("--flight", flight, FLIGHT_RANGE, "a flight time in seconds")
        beat = (f + d) / n      # Shannon: (F + D) 2 = (V + D) N, and the hand's cycle V + D is two beats
    pattern = Pattern(name, tuple(values), beat, d)
    _check_timing(pattern, dwell is not None)
    return pattern


def _in_range(option, value, bounds, what):
    if not (isinstance(value, (int, float)) and bounds[0] <= value <= bounds[1]):
        raise InputError(option, value, f"{what}, from {bounds[0]:g} to {bounds[1]:g}")
    return float(value)


def _check_timing(p, user_dwell):
    option = "--dwell" if user_dwell else "--flight"
    value = p.dwell if user_dwell else round(p.flight, 4)
    vacant = 2 * p.beat - p.dwell
    shannon = (f"Shannon's theorem (F + D) H = (V + D) N with F = {p.flight:.3f} s, D = {p.dwell:.3f} s, "
               f"H = 2, N = {p.balls} gives a beat of {p.beat:.3f} s")
    if vacant < MIN_VACANT:
        raise InputError(option, value, f"the dwell is at least as long as the beat allows: {shannon} and leaves the "
                                        f"empty hand {vacant:.3f} s (V); it needs {MIN_VACANT} s, so the dwell must be "
                                        f"under {2 * p.beat - MIN_VACANT:.3f} s")
    if 1 in p.values and p.beat - MIN_PASS < MIN_DWELL:
        raise InputError(option, value, f"{shannon}, too short for a 1-throw to fly {MIN_PASS} s and be held "
                                        f"{MIN_DWELL} s; use a longer flight or dwell")
    if p.dwell < MIN_DWELL:
        raise InputError(option, value, f"a dwell of at least {MIN_DWELL} s is needed to stop and throw a ball")
    highest = max(p.values) * p.beat - p.dwell
    if highest > MAX_FLIGHT:
        raise InputError(option, value, f"{shannon}, so the {max(p.values)}s fly {highest:.2f} s; keep them under "
                                        f"{MAX_FLIGHT} s (a lower flight or a shorter dwell)")
