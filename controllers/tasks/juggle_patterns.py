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
like the cascade, even ones rise inside and fall outside the same hand (6s wider where a hand throws them
two beats apart, `wide_sixes`), 1s are quick low passes, 2s are held, 0s are empty beats.

Timing: throws fall on beats b apart, hands alternating, and a ball stays in the hand for the dwell D
before it is thrown again, so a throw of n flies n b - D. Shannon's theorem (F + D) H = (V + D) N,
with H = 2 hands, N balls and V the hand's empty time, ties the flight F of the pattern's average throw
to the dwell and the beat: b = (F + D) / N and V = 2 b - D. A 1-throw flies b - D'; the hand that catches
it uses a shorter dwell D' so the pass flies at least `MIN_PASS` s.
"""
from dataclasses import dataclass, replace

from ..errors import InputError
from . import siteswap

NAMED = {"cascade": "3", "shower": "51", "fountain": "4440"}
#: name: (beat s, dwell s). The hand reverses the ball's g F of velocity within the dwell, scooping about
#: g F D / 8 deep; Juggling Lab's cascade (F 0.59 s, D 0.45 s) would scoop 32 cm, past the arm's reach
#: at that height, so the dwell ratio here is 0.5 (a 16 cm scoop) at 3.8 throws/s: its 3s fall 2.6 m/s
#: into the hand, whose forearm turns under 600 deg/s matching them (at 0.27 s, 2.7 m/s and 615 deg/s:
#: more than a 24 fps bake keeps within a degree of the 200 Hz trace). The shower is faster so its 5s
#: stay about 1 m high; the fountain's 4s rise 0.5 m.
TIMING = {"cascade": (0.26, 0.26), "shower": (0.22, 0.18), "fountain": (0.24, 0.24)}
DEFAULT_TIMING = (0.26, 0.26)
#: a siteswap without 1s whose highest throw is a named pattern's takes that pattern's timing, so its highest
#: throws fly as the name's do (a 4-ball fountain, 4, keeps going on the fountain's, not on 0.26 s)
TIMING_BY_HIGHEST = {3: TIMING["cascade"], 4: TIMING["fountain"]}
PASS_TIMING = (0.22, 0.18)   # a siteswap with 1s: the shower's, so the hop fits between the beats
SLOW_STEPS = 15       # the default beat may grow by up to 0.15 s to fit a siteswap (juggle_patterns._slowed)
#: s: the shortest dwell a default timing takes (a timing of the user's own may go down to MIN_DWELL). 5511 fits
#: only at 0.08 s, where its 5s fly 1.57 s and the hand has 0.08 s to turn a 7.7 m/s fall into as fast a throw:
#: it dropped all three balls, the first at 2.1 s (40 s, 1.75 m). No other siteswap of up to five throws needs a dwell
#: under 0.15 s, so the 0.09 here is where the search stopped before (0.18 - 0.10 rounding under 0.08)
SLOW_DWELL = 0.09
MIN_PASS = 0.25       # s: the shortest 1-throw: a 7 cm hop that lifts clear of the cup's lips
MIN_DWELL = 0.08      # s: the hand needs this long to stop a ball and throw it again
#: s: the least beat for a 1 caught and passed straight back: each pass flies the beat less the dwell
BACK_TO_BACK_BEAT = MIN_PASS + MIN_DWELL
MIN_VACANT = 0.12     # s: the empty hand needs the 0.05 s follow and a short meet
EASY_VACANT = 0.2     # s: what a default timing leaves it, so the meet is not a lunge (juggle_patterns._slowed)
MAX_FLIGHT = 1.6      # s: a 3 m rise; higher throws leave the camera and the arm's accuracy
DWELL_RANGE = (0.05, 1.0)
FLIGHT_RANGE = (0.15, 2.0)

#: lateral offsets from the midline (m, outward positive) by kind of throw
X_HANDS = 0.34        # in front of the shoulders, forearms a little above level
GEOMETRY = {
    "cross": {"release": 0.08, "catch": 0.28},
    # a fountain's ball rises inside and falls outside, 16 cm apart: a hand's two columns pass 2 cm clear
    # of each other at 13 cm, so a throw 1 cm off hit the falling ball
    "self": {"release": 0.15, "catch": 0.31},
    "pass": {"release": 0.16, "catch": 0.10},   # a 1 hops across, low, from outside the passing hand's footprint
    # a 6 in a pattern where a hand throws 6s two beats apart (wide_sixes, WIDE_AFTER): each drifts 24 cm out
    # instead of 16, so two of them cross 2 b / F of that drift apart, 9.6 cm at the default timing (6.4 cm
    # on the self path: under a ball's 7 cm, and 64, 62 and 60 met at the tops of their 6s every cycle)
    "wide": {"release": 0.12, "catch": 0.36},
}
#: the same hand's throw two beats before a 6 that makes the pattern's 6s wide: another 6 (the crossing
#: above), or an empty beat or a hold before it, which leave the hand's next 6 two beats after its last one
#: (2226, 2266, 2464). Measured, 30 s of every siteswap up to four throws: at 1.75 m 187 keep every ball
#: instead of 143, at 1.65 m 130 instead of 114, and none fewer at either; over 40 s at eight juggler heights
#: 64, 62, 60 and 366 keep every ball at 8 (0 or 1 before), 6222 at 6 (1), 2266 and 2464 at 5 (1), 636 at 7 (8)
WIDE_AFTER = (0, 2, 6)
#: heights. The hand turns a ball's fall into the next throw at one steady upward push, the shallowest
#: scoop the dwell allows; that puts the catch v_c^2 D / (2 (v_c + v_r)) above the bottom of the scoop
#: and the release v_r^2 D / (2 (v_c + v_r)) above it. So a fast ball is caught high and a slow throw
#: released low (the shower's left hand catches its 5s high and passes low).
Z_BOTTOM = 0.97
Z_TOP = 1.38          # the highest release the arm reaches well
#: the highest catch: a hand matching a fast ball's fall has to rise above the catch point first, and past
#: this it reaches up into the ball (a cascade's 3 caught for a 4 in a transition would be met at 1.29 m)
Z_CATCH_TOP = 1.25
MIN_SPEED = 0.3       # m/s: the least vertical speed counted
REST_PUSH = 0.12      # s: a throw from rest (a held ball) is one steady push at least this long
#: m/s^2: a quintic from rest to the release peaks at 1.5 v / T, 44 m/s^2 for a fountain's 3.5 m/s 4 in
#: REST_PUSH; a faster throw pushes longer to stay under it, as far as the arm's height range allows
#: (rest_push). Measured: 522 keeps its balls 16-30 s instead of 1.7 s; at 34 the fountain's 4s changed and
#: it dropped a ball
REST_PEAK = 46.0
#: the share of the arriving ball's velocity the hand matches at the catch: all of it (the paper's meet), but
#: in patterns with 1s less, the soft contact and the closing fingers taking the rest; matching it all would
#: send the hand on a long climb to get above a fast ball after it dropped away from a pass (the shower's
#: left hand has 0.26 s to meet a 5 falling at 3.6 m/s). Measured over juggler heights 1.70-1.85 m: 441 and
#: 531 keep every ball at 0.75-0.8 but not at 0.9 or 0.7; the shower, whose passes are tight, only at 0.7.
CATCH_MATCH = {"default": 1.0, "with passes": 0.8, "tight passes": 0.7}
#: m/s: the fastest fall the hand matches; a faster ball is met with its velocity scaled down to this fall
#: (and without the line-up of a full match, juggle_hand._meet_path), the soft cup and the fingers taking
#: the rest. Matching a 5's 5 m/s fall sent the hand on a climb above the catch point that it had no
#: time for after its own throw. Measured over juggler heights 1.70-1.85 m, 40 s: at 3.8, 522 and 552 keep
#: every ball at 8 of 8 heights and the 5-ball 5 at 7 (with no cap 552 and 5 dropped within 3 s, and 522
#: at 4 heights); at 4.2, 552 and 5 dropped within 4 s at most heights, and at 3.6-3.7 the 5-ball 5 did.
#: The fountain's 4s (3.5 m/s) are still matched in full.
MATCH_TOP = 3.8
G = 9.81
REST = (0.30, 0.18, 1.08)   # where an empty hand waits at the start: x, lateral, z
#: the positions above are a 1.75 m juggler's; they scale with the juggler's height (Pattern.size), so a
#: tall juggler's hands are not left low and close with the forearms hanging
REFERENCE_HEIGHT = 1.75


@dataclass(frozen=True)
class Pattern:
    name: str
    values: tuple
    beat: float
    dwell: float
    size: float = 1.0     # the juggler's height over REFERENCE_HEIGHT: hand positions scale, throw heights not

    @property
    def balls(self):
        return siteswap.balls(self.values)

    @property
    def flight(self):
        """Shannon's F: the flight of the pattern's average throw."""
        return self.balls * self.beat - self.dwell


def sized(p, height):
    """Pattern p for a juggler `height` m tall."""
    return replace(p, size=height / REFERENCE_HEIGHT)


def kind(value):
    if value == 1:
        return "pass"
    return "cross" if value % 2 else "self"


def wide_sixes(p):
    """Whether p's 6s take the wide path: a hand throws one two beats after a 6, a hold or an empty beat."""
    n = len(p.values)
    return any(v == 6 and p.values[(i - 2) % n] in WIDE_AFTER for i, v in enumerate(p.values))


def lateral(p, value, end):
    """How far out from the midline (m, for a 1.75 m juggler) a throw of `value` in p leaves the hand (`end`
    "release") or is caught ("catch")."""
    return GEOMETRY["wide" if value == 6 and wide_sixes(p) else kind(value)][end]


def speed(p, value):
    """The vertical speed a throw of `value` leaves the hand with (about g F / 2), 0 for holds."""
    if value in (None, 0, 2):
        return 0.0
    return 0.5 * G * (MIN_PASS if value == 1 else value * p.beat - p.dwell)


def match(p, arrives=None):
    """The share of a ball's velocity the hand matches at the catch in pattern p (CATCH_MATCH), for a ball
    that comes by `arrives` (a pass is caught as in a pattern with passes, also in a transition)."""
    if 1 not in p.values and arrives != 1:
        return CATCH_MATCH["default"]
    return CATCH_MATCH["tight passes" if tight_passes(p) else "with passes"]


def shift(p, value):
    """How early a 1 is thrown before its beat, so that the pass flies MIN_PASS and the catching hand
    still has the full dwell (the shower's passing hand runs this much ahead)."""
    return max(0.0, MIN_PASS + p.dwell - p.beat) if value == 1 else 0.0


def _heights(p, arrives, value):
    vr = max(speed(p, value), MIN_SPEED)
    bottom = Z_BOTTOM * p.size
    if arrives in (None, 0, 2):     # a held ball is thrown from rest: one steady push up
        return bottom, min(bottom + 0.5 * vr * rest_push(vr, p.size), Z_TOP * p.size)
    flight = arrives * p.beat + shift(p, arrives) - shift(p, value) - p.dwell
    vc = max(match(p, arrives) * 0.5 * G * flight, MIN_SPEED)
    k = p.dwell / (2 * (vc + vr))
    return min(bottom + vc * vc * k, Z_CATCH_TOP * p.size), min(bottom + vr * vr * k, Z_TOP * p.size)


def rest_push(vz, size=1.0):
    """How long (s) a throw from rest of vertical speed vz pushes: REST_PUSH, longer for a fast throw so the
    push peaks under REST_PEAK, but no longer than the steady push from Z_BOTTOM to Z_TOP takes (522's 5s
    from rest at 0.12 s peaked at 64 m/s^2, and the arm's lag sent them 14 cm off)."""
    vz = max(vz, MIN_SPEED)
    return max(REST_PUSH, min(1.5 * vz / REST_PEAK, 2 * (Z_TOP - Z_BOTTOM) * size / vz))


def release_point(p, hand, arrives, value):
    """Where `hand` (0 left, 1 right) releases a throw of `value`, the ball having come by `arrives`."""
    side = 1.0 if hand == 0 else -1.0
    return (X_HANDS * p.size, side * lateral(p, value, "release") * p.size, _heights(p, arrives, value)[1])


def catch_point(p, hand, arrives, value):
    """Where `hand` catches a ball arriving from a throw of `arrives`, to throw it on as `value`."""
    side = 1.0 if hand == 0 else -1.0
    return (X_HANDS * p.size, side * lateral(p, arrives, "catch") * p.size, _heights(p, arrives, value)[0])


def rest_point(hand, size=1.0):
    side = 1.0 if hand == 0 else -1.0
    return (REST[0] * size, side * REST[1] * size, REST[2] * size)


def tight_passes(p, gap=None):
    """Whether p's early 1 leaves no time to catch for it after an ordinary throw from the same hand
    (the shower's timing: its passing hand passes every ball, so in the pattern itself it never has to),
    the throws `gap` s apart (two of p's beats unless given: a transition's beats may be another's)."""
    return (2 * p.beat if gap is None else gap) - shift(p, 1) - p.dwell < EASY_VACANT - 1e-9


def timeline(p, beats=None):
    """(throw time, hand, value) of each beat over two periods from beat 0, with the 1s thrown early."""
    n = len(p.values)
    beats = beats or 2 * n
    return [(k * p.beat - shift(p, p.values[k % n]), 1 - k % 2, p.values[k % n]) for k in range(beats)]


def resolve(text, dwell=None, flight=None, option="--pattern"):
    """The Pattern for `text` (a name or a siteswap) with the user's dwell and flight, checked."""
    name = str(text).strip().lower()
    values = siteswap.parse(NAMED.get(name, name), option)
    _check_a_timing_fits(name, values, option)
    # a named pattern's siteswap written out (4440) juggles on the name's timing
    same = next((n for n, v in NAMED.items() if tuple(siteswap.parse(v)) == tuple(values)), name)
    beat, d = TIMING.get(same, PASS_TIMING if 1 in values else TIMING_BY_HIGHEST.get(max(values), DEFAULT_TIMING))
    if dwell is not None:
        d = _in_range("--dwell", dwell, DWELL_RANGE, "a dwell in seconds")
    n = siteswap.balls(values)
    if flight is not None:
        f = _in_range("--flight", flight, FLIGHT_RANGE, "a flight time in seconds")
        beat = (f + d) / n      # Shannon: (F + D) 2 = (V + D) N, and the hand's cycle V + D is two beats
    pattern = Pattern(name, tuple(values), beat, d)
    if dwell is None and flight is None:
        pattern = _slowed(pattern)
    check_timing(pattern, "--dwell" if dwell is not None else "--flight" if flight is not None else option)
    return pattern


def _slowed(p):
    """A default timing the pattern can keep: the beat lengthened in 10 ms steps until every hand has time
    between its throws and catches (a 1 thrown early squeezes its hand's next catch, as in 441) and the
    highest throw stays under MAX_FLIGHT; where no beat does at the default dwell, shorter dwells are tried
    (7531: the 1 needs a long beat, the 7 a short one)."""
    shorter = (round(p.dwell - 0.01 * i, 4) for i in range(1, 100))
    dwells = [p.dwell] + [d for d in shorter if d >= SLOW_DWELL]
    for dwell in dwells:
        for extra in range(SLOW_STEPS + 1):
            q = Pattern(p.name, p.values, round(p.beat + 0.01 * extra, 4), dwell)
            if _keepable(q):
                return q
    return p


def _check_a_timing_fits(name, values, option):
    """Refuse, saying why, a valid siteswap that no beat and dwell fit, so the user is not sent after one.

    A 1 caught and passed straight back (711) leaves the hand no early throw to make room: each pass flies
    b - D, so back-to-back 1s need a beat of at least BACK_TO_BACK_BEAT. The highest throw flies
    max(values) b - D, least at that beat and the shortest dwell (a longer dwell needs a longer beat still), and
    where even that is past MAX_FLIGHT no timing fits."""
    n = len(values)
    if not any(values[i] == 1 and values[(i + 1) % n] == 1 for i in range(n)):
        return
    least, top = BACK_TO_BACK_BEAT, max(values)
    if top * least - MIN_DWELL > MAX_FLIGHT:
        raise InputError(option, name, f"no beat and dwell fit this siteswap: its back-to-back 1s (each flying at "
                                       f"least {MIN_PASS} s, each held at least {MIN_DWELL} s) need a beat of at "
                                       f"least {least:.2f} s, where its {top}s would fly {top * least - MIN_DWELL:.2f} "
                                       f"s, over the {MAX_FLIGHT} s the juggler throws; a siteswap whose 1s "
                                       "are apart fits (51, 531)")


def _keepable(q):
    return (2 * q.beat - q.dwell >= EASY_VACANT and _tightest(q, EASY_VACANT) is None
            and max(q.values) * q.beat - q.dwell <= MAX_FLIGHT)


def _in_range(option, value, bounds, what):
    if not (isinstance(value, (int, float)) and bounds[0] <= value <= bounds[1]):
        raise InputError(option, value, f"{what}, from {bounds[0]:g} to {bounds[1]:g}")
    return float(value)


def check_timing(p, option):
    """Refuse a timing the hands cannot keep, naming `option`: --dwell, --flight or, for a default timing
    that no beat fits, the pattern's own option."""
    value = p.dwell if option == "--dwell" else round(p.flight, 4) if option == "--flight" else p.name
    vacant = 2 * p.beat - p.dwell
    shannon = (f"Shannon's theorem (F + D) H = (V + D) N with F = {p.flight:.3f} s, D = {p.dwell:.3f} s, "
               f"H = 2, N = {p.balls} gives a beat of {p.beat:.3f} s")
    if vacant < MIN_VACANT:
        raise InputError(option, value, f"the dwell is at least as long as the beat allows: {shannon} and leaves the "
                                        f"empty hand {vacant:.3f} s (V); it needs {MIN_VACANT} s, so the dwell must be "
                                        f"under {2 * p.beat - MIN_VACANT:.3f} s")
    worst = _tightest(p)
    if worst is not None:
        raise InputError(option, value, f"{shannon}, but {worst}; use a longer flight or a shorter dwell")
    if p.dwell < MIN_DWELL:
        raise InputError(option, value, f"a dwell of at least {MIN_DWELL} s is needed to stop and throw a ball")
    highest = max(p.values) * p.beat - p.dwell
    if highest > MAX_FLIGHT:
        raise InputError(option, value, f"{shannon}, so the {max(p.values)}s fly {highest:.2f} s; keep them under "
                                        f"{MAX_FLIGHT} s (a lower flight or a shorter dwell)")


def _tightest(p, vacant=MIN_VACANT):
    """The first beat where a hand would have less than `vacant` s between a throw and its next catch, or None."""
    tl = timeline(p, 4 * len(p.values) + 2 * siteswap.MAX_THROW)
    for k, (t, hand, value) in enumerate(tl):
        if value == 0:
            continue
        land = k + value
        if land < len(tl) and value != 2 and tl[land][0] - p.dwell - t < MIN_PASS - 1e-9:
            return f"the {value} on beat {k} would fly only {tl[land][0] - p.dwell - t:.3f} s"
        prev = k - 2
        if prev >= 0 and tl[prev][2] not in (0, 2) and t - p.dwell - tl[prev][0] < vacant - 1e-9:
            return f"the hand on beat {k} would have {t - p.dwell - tl[prev][0]:.3f} s between throw and catch"
    return None
