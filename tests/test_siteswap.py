"""Siteswaps: the average and permutation rules, landing states, transitions, and the timing checks."""
import numpy as np
import pytest

from active_motion.controllers.errors import InputError
from active_motion.controllers.tasks import juggle_patterns as jp
from active_motion.controllers.tasks import juggle_program as jpg
from active_motion.controllers.tasks import siteswap
from active_motion.controllers.tasks.juggle_control import CLEAR
from active_motion.controllers.tasks.juggle_model import BALL_RADIUS
from active_motion.controllers.tasks.juggle_plan import flight as flight_at, throw_velocity


@pytest.mark.parametrize("text, balls", [("3", 3), ("51", 3), ("42", 3), ("531", 3), ("441", 3), ("522", 3),
                                         ("4440", 3), ("4", 4), ("534", 4), ("5", 5), ("744", 5)])
def test_valid_siteswaps_and_their_ball_count(text, balls):
    assert siteswap.balls(siteswap.parse(text)) == balls


def test_432_is_refused_because_two_balls_land_together():
    with pytest.raises(InputError) as e:
        siteswap.parse("432")
    assert e.value.option == "--pattern" and e.value.value == "432"
    assert "land together" in e.value.allowed and "beat 1" in e.value.allowed


def test_the_average_rule():
    with pytest.raises(InputError) as e:
        siteswap.parse("54")
    assert "average" in e.value.allowed and "9/2" in e.value.allowed


@pytest.mark.parametrize("text, why", [("8", "up to 7"), ("3a", "not a siteswap"), ("", "not a siteswap"),
                                       ("2", "2 balls"), ("6", "6 balls")])
def test_other_bad_siteswaps_say_why(text, why):
    with pytest.raises(InputError) as e:
        siteswap.parse(text)
    assert why in e.value.allowed


def test_a_pattern_starts_on_throws_it_can_make_from_rest():
    assert siteswap.start_phase([6, 3, 3]) == 0                 # any real throw will do
    assert siteswap.start_phase([6, 3, 3], highest=5) == 1      # 633 starts as 336: its 3s from rest
    assert siteswap.start_phase([6, 4, 5], highest=5) == 1      # as 456
    assert siteswap.start_phase([7, 1], highest=5) == 0         # no start without the 7: the 7 it is
    assert siteswap.start_phase([5, 3, 1], highest=5) == 0      # a start that was low already stays


def test_landing_states():
    assert siteswap.state([3], 0) == 0b111
    assert siteswap.state([5, 1], 0) == 0b1011     # before the 5: balls land now, next beat and in 3
    assert siteswap.throw(0b111, 3) == 0b111
    assert siteswap.throw(0b111, 2) is None        # beat 2 already has a ball
    assert siteswap.throw(0b110, 0) == 0b11        # an empty beat is a 0


@pytest.mark.parametrize("src, dst", [("3", "51"), ("51", "3"), ("3", "4440"), ("4440", "51"), ("441", "531")])
def test_transitions_reach_the_new_pattern(src, dst):
    a, b = siteswap.parse(src), siteswap.parse(dst)
    mask = siteswap.state(a, 0)
    throws, phase = siteswap.transition(mask, b)
    for v in throws:
        mask = siteswap.throw(mask, v)
        assert mask is not None
    assert mask == siteswap.state(b, phase)
    assert len(throws) <= 3


def test_transitions_keep_the_throws_promised_to_balls_in_the_air():
    cascade, shower = siteswap.parse("3"), siteswap.parse("51")
    mask = siteswap.state(cascade, 0)
    # balls promised to the next three beats as 3s: no 1 among them, though one would be shorter
    throws, phase = siteswap.transition(mask, shower, promised=(3, 3, 3))
    entered = throws + [shower[(phase + j) % 2] for j in range(4)]
    assert 1 not in entered[:3]
    # a ball caught for a pass (shower to fountain) is passed or held, never thrown up
    fountain = siteswap.parse("4440")
    mask = siteswap.state(shower, 0)
    promised = tuple(shower[j % 2] if mask >> j & 1 else None for j in range(mask.bit_length()))
    throws, phase = siteswap.transition(mask, fountain, promised=promised)
    for beat, want in enumerate(promised[:len(throws)]):
        if want == 1:
            assert throws[beat] in (1, 2)
        elif want is not None:
            assert throws[beat] != 1


def test_tight_passes_are_not_thrown_after_an_ordinary_throw():
    throws, phase = siteswap.transition(siteswap.state(siteswap.parse("3"), 0), siteswap.parse("51"),
                                        before=(3, 3), tight=True)
    seq = [3, 3] + throws + [siteswap.parse("51")[(phase + j) % 2] for j in range(4)]
    for i, v in enumerate(seq[2:], 2):
        if v == 1:
            assert seq[i - 2] in (0, 1, 2)


def test_a_pass_promised_at_the_old_patterns_beat_is_judged_by_its_timing():
    # 441 into the cascade, caught for its 4 with the next ball caught for a pass: that 1 must be thrown (a 2
    # would land on the ball after it), from the hand that threw a 4 two beats before. At the cascade's beat
    # such a pass is tight, at 441's, where the program had already timed it, it is not
    mask, promised, before = 0b1011, (4, 1, None, 4), (1, 4)
    with pytest.raises(ValueError):
        siteswap.transition(mask, [3], promised=promised, before=before, tight=True)
    throws, phase = siteswap.transition(mask, [3], promised=promised, before=before, tight=True,
                                        tight_beats=[False] * len(promised))
    assert throws[:2] == [4, 1]
    for v in throws:
        mask = siteswap.throw(mask, v)
    assert mask == siteswap.state([3], phase)


def test_a_pass_is_tight_where_the_beats_it_falls_between_are():
    # the cascade into 441: the ball for 441's 1 would come 0.19 s after its hand's 4, the beat before it
    # the cascade's and the one after 441's; with that beat tight the transition keeps the 1 off it
    mask = siteswap.state([3], 0)
    loose = siteswap.transition(mask, [4, 4, 1], promised=(3, 3, 3), before=(3, 3))
    tight = siteswap.transition(mask, [4, 4, 1], promised=(3, 3, 3), before=(3, 3), tight_beats=[False] * 3 + [True])
    for throws, phase in (loose, tight):
        m = mask
        for v in throws:
            m = siteswap.throw(m, v)
        assert m == siteswap.state([4, 4, 1], phase)
    def beats(throws, phase):   # the throws from two beats before the switch on
        return [3, 3] + throws + [(4, 4, 1)[(phase + j) % 3] for j in range(6)]

    was, now = beats(*loose), beats(*tight)
    assert was[2 + 3] == 1 and was[2 + 1] not in (0, 1, 2)   # the pass that was missed
    assert not (now[2 + 3] == 1 and now[2 + 1] not in (0, 1, 2))


def test_a_named_pattern_written_as_its_siteswap_keeps_the_names_timing():
    for name, values in jp.NAMED.items():
        named, written = jp.resolve(name), jp.resolve(values)
        assert (named.beat, named.dwell) == (written.beat, written.dwell)


def test_named_patterns_resolve_with_their_timing():
    cascade = jp.resolve("cascade")
    assert cascade.values == (3,) and cascade.balls == 3
    assert cascade.flight == pytest.approx(3 * cascade.beat - cascade.dwell)
    assert jp.resolve("shower").values == (5, 1)
    assert jp.resolve("fountain").values == (4, 4, 4, 0)
    assert all(v % 2 == 0 for v in jp.resolve("fountain").values)   # no ball changes hands


def test_dwell_and_flight_set_the_beat_by_shannons_theorem():
    p = jp.resolve("cascade", dwell=0.3, flight=0.6)
    # (F + D) H = (V + D) N with the hand's cycle V + D two beats
    vacant = 2 * p.beat - p.dwell
    assert (p.flight + p.dwell) * 2 == pytest.approx((vacant + p.dwell) * 3)
    assert p.beat == pytest.approx(0.3)


def test_a_dwell_as_long_as_the_beat_allows_is_refused():
    with pytest.raises(InputError) as e:
        jp.resolve("cascade", dwell=0.9, flight=0.3)
    assert e.value.option == "--dwell" and "Shannon" in e.value.allowed


def test_a_pass_needs_time_to_fly():
    p = jp.resolve("shower")
    times = jp.timeline(p)
    one = next(k for k, (_, _, v) in enumerate(times) if v == 1)
    flight = times[one + 1][0] - p.dwell - times[one][0]
    assert flight >= jp.MIN_PASS - 1e-9


@pytest.mark.parametrize("text", ["7531", "741", "75751"])
def test_a_default_timing_keeps_sevens_under_the_highest_flight(text):
    # the 1 asks for a long beat and the 7 for a short one: a shorter dwell lets both fit
    p = jp.resolve(text)
    assert max(p.values) * p.beat - p.dwell <= jp.MAX_FLIGHT + 1e-9
    assert p.dwell >= jp.MIN_DWELL and jp._tightest(p) is None


def test_a_timing_nobody_asked_for_is_refused_naming_the_pattern_not_a_flight():
    # a default timing the search could not fit: the user gave no --flight, so the error names --pattern
    with pytest.raises(InputError) as e:
        jp.check_timing(jp.Pattern("771", (7, 7, 1), 0.3, 0.1), "--pattern")
    assert e.value.option == "--pattern" and e.value.value == "771" and "7s fly" in e.value.allowed


@pytest.mark.parametrize("text", ["711", "6411", "66111"])
@pytest.mark.parametrize("timing", [{}, {"dwell": 0.1, "flight": 0.9}])
def test_back_to_back_passes_no_timing_fits_are_refused_saying_so(text, timing):
    # a 1 passed straight back needs a beat of MIN_PASS + MIN_DWELL, where the highest throw flies too long:
    # the error says no timing fits, instead of sending the user after a longer flight or a shorter dwell
    with pytest.raises(InputError) as e:
        jp.resolve(text, **timing)
    assert e.value.option == "--pattern" and e.value.value == text
    assert "no beat and dwell fit" in e.value.allowed and "longer flight" not in e.value.allowed
    top, least = max(map(int, text)), jp.MIN_PASS + jp.MIN_DWELL
    assert f"{top * least - jp.MIN_DWELL:.2f} s" in e.value.allowed
    for beat in (0.2, least, 0.5):   # and indeed none does, at any dwell from the shortest
        for dwell in (jp.MIN_DWELL, 0.12, 0.2):
            with pytest.raises(InputError):
                jp.check_timing(jp.Pattern(text, tuple(map(int, text)), beat, dwell), "--pattern")


def test_back_to_back_passes_with_low_throws_keep_a_timing_of_your_own():
    # 5511 fits at the shortest dwell, which no default timing takes (SLOW_DWELL): a user's timing is checked
    assert jp.resolve("5511", dwell=0.08, flight=0.91).dwell == 0.08
    with pytest.raises(InputError) as e:
        jp.resolve("5511")
    assert "no beat and dwell fit" not in e.value.allowed


def test_a_first_six_with_no_lower_start_is_thrown_from_a_catch():
    """036 has no start whose two first throws are 5 or lower: the 6's ball starts in the air, its hand
    empty, and beat 0 waits until the hand has had time to meet it (juggle_program.AIR_HIGHEST)."""
    six = jp.resolve("036")
    program = jpg.Program([six])
    held, air = program.start(0.3)
    first = [six.values[(program.phase + b) % 3] for b in (0, 1)]
    high = first.index(6)
    assert sorted(first) == [3, 6] and high not in held and 1 - high in held
    caught = next(target for _, _, target in air if target.k == high)
    assert caught.catch_time == pytest.approx(program.throw_time(high) - six.dwell)
    assert caught.catch_time >= jpg.AIR_MEET - 1e-9 and program.slot(0).t > 0.3
    # a pattern with a start low enough keeps both first balls in hand, and beat 0 where it was asked for
    program = jpg.Program([jp.resolve("633")])
    held, _ = program.start(0.3)
    assert sorted(held) == [0, 1] and program.slot(0).t == 0.3


def _closest_same_hand_sixes(p):
    """How close two 6s a hand throws two beats apart come, each from its release to its catch point."""
    right, flight = 1, 6 * p.beat - p.dwell
    start, end = np.array(jp.release_point(p, right, 6, 6)), np.array(jp.catch_point(p, right, 6, 6))
    v = throw_velocity(start, end, flight, 0.001)
    taus = np.linspace(2 * p.beat, flight, 400)    # both in the air: from the second one's release
    apart = flight_at(start, v, taus, 0.001) - flight_at(start, v, taus - 2 * p.beat, 0.001)
    return np.linalg.norm(apart, axis=1).min()


def test_sixes_a_hand_throws_two_beats_apart_pass_clear_of_each_other(monkeypatch):
    """On the self path (in 15 cm, out 31 cm) two 6s of 64 from the right hand cross 6.4 cm apart, less than a
    ball's 7 cm: the wide path spreads them (juggle_patterns.wide_sixes). Patterns whose hands never throw 6s
    two beats apart keep the self path."""
    wide = ["64", "62", "60", "366", "2226", "2266", "2464", "036"]
    plain = ["633", "645", "612", "264", "4633", "1564", "456", "cascade", "fountain"]
    assert all(jp.wide_sixes(jp.resolve(t)) for t in wide) and not any(jp.wide_sixes(jp.resolve(t)) for t in plain)
    p = jp.resolve("64")
    assert abs(jp.catch_point(p, 1, 6, 6)[1]) - abs(jp.release_point(p, 1, 6, 6)[1]) > 0.2
    assert _closest_same_hand_sixes(p) > 2 * BALL_RADIUS + CLEAR
    monkeypatch.setitem(jp.GEOMETRY, "wide", jp.GEOMETRY["self"])
    assert _closest_same_hand_sixes(p) < 2 * BALL_RADIUS
    monkeypatch.undo()
    # elsewhere a 6 keeps the self path, as 4s do
    q = jp.resolve("645")
    assert jp.release_point(q, 1, 6, 6)[1] == -jp.GEOMETRY["self"]["release"]


def test_a_transition_passes_no_ball_straight_back_where_the_beat_is_too_short():
    # 531 into 5241 (beat 0.26 s): the shortest transition, 5 1 and into 5241 at its 1, passes a ball and
    # passes it straight back (held 0.09 s, it left without its pass's speed and dropped); back-to-back 1s
    # need a beat of juggle_patterns.BACK_TO_BACK_BEAT
    mask, values = 0b10011, [5, 2, 4, 1]
    rules = dict(highest=5, promised=[3, 1, None, None, 1], before=[1, 5], tight=True,
                 tight_beats=[False] * 5 + [True])

    def beats(throws, phase):
        return rules["before"] + throws + [values[(phase + j) % 4] for j in range(8)]

    def in_a_row(seq):
        return any(a == b == 1 for a, b in zip(seq, seq[1:]))

    assert in_a_row(beats(*siteswap.transition(mask, values, **rules)))
    throws, phase = siteswap.transition(mask, values, passes_in_a_row=False, **rules)
    assert not in_a_row(beats(throws, phase))
    for v in throws:
        mask = siteswap.throw(mask, v)
    assert mask == siteswap.state(values, phase)


def test_a_transition_gives_the_new_patterns_passes_the_balls_they_pass_in_the_pattern():
    """423 into 531 at 1.75 m (the rules Program._switch gave): the shortest transition, 4 4 0, has 531's first
    1 pass a 4 where 531 passes a 5; a 4 is caught lower and wider, 0.15 s after the hand's own 5, and the hand
    missed it. Told what lands on the first beats, the transition passes 5s, a throw or two longer at most."""
    mask, values = 0b1011, [5, 3, 1]
    rules = dict(highest=5, promised=[2, 3, None, 2], before=[3, 4], tight=False, tight_beats=[True] * 5,
                 passes_in_a_row=False)
    arrivals = [4, 3, None, 4]

    def passed(throws, phase):
        """The throw each of the new pattern's 1s passes (what lands on it), over the beats the switch reaches."""
        lands = {beat: v for beat, v in enumerate(arrivals) if v}
        seq = throws + [values[(phase + j) % 3] for j in range(12)]
        lands.update({j + v: v for j, v in enumerate(seq) if v})
        return [lands[b] for b in range(len(throws), len(throws) + 8) if seq[b] == 1]

    def reaches(throws, phase):
        state = mask
        for v in throws:
            state = siteswap.throw(state, v)
        return state == siteswap.state(values, phase)

    shortest = siteswap.transition(mask, values, **rules)
    assert reaches(*shortest) and 4 in passed(*shortest)
    throws, phase = siteswap.transition(mask, values, arrivals=arrivals, **rules)
    assert reaches(throws, phase) and set(passed(throws, phase)) == {5}
    assert len(throws) <= len(shortest[0]) + siteswap.SPARE_THROWS
    # with nothing said of what lands, the shortest, as before
    assert siteswap.transition(mask, values, arrivals=(), **rules) == shortest
