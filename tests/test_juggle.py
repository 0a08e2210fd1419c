"""The juggler: the model's contract, a cascade and a fountain that keep going, determinism, bad input."""
from dataclasses import replace

import mujoco
import numpy as np
import pytest

from active_motion.controllers import sim, tasks
from active_motion.controllers.errors import InputError
from active_motion.controllers.sim import simulate
from active_motion.controllers.tasks import juggle, juggle_hand as jh, juggle_model, juggle_patterns as jp
from active_motion.controllers.tasks import juggle_rehearsal as rehearsal
from active_motion.controllers.tasks.juggle_model import SEAT

from conftest import run_cli

G = 9.81


@pytest.fixture(scope="module")
def cascade():
    return simulate(juggle.scenario(juggle.Settings(seconds=20.0, pattern="cascade")))


@pytest.fixture(scope="module")
def fountain():
    return simulate(juggle.scenario(juggle.Settings(seconds=20.0, pattern="fountain")))


def bake(**settings):
    """The run the operator and the command line make (tasks.runner): the rehearsal's try that kept every
    ball is the bake, not simulated again as juggle.scenario's caller would."""
    return tasks.runner(juggle, juggle.Settings(**settings).resolved(), 200.0).run()


def kinds(result, kind):
    return [e for e in result.events if e["kind"] == kind]


def test_balls_are_free_unactuated_and_unconstrained():
    scn = juggle.scenario(juggle.Settings(seconds=1.0))
    m = scn.model
    balls = [b for b in range(m.nbody) if m.body(b).name.startswith("ball_")]
    assert len(balls) == 3
    for b in balls:
        assert m.body_jntnum[b] == 1 and m.jnt_type[m.body_jntadr[b]] == mujoco.mjtJoint.mjJNT_FREE
        joint = m.body_jntadr[b]
        assert all(m.actuator_trnid[a, 0] != joint for a in range(m.nu))
        assert m.body_mass[b] == pytest.approx(0.12)
    assert m.neq == 0


def test_the_juggler_has_eleven_links_and_hands_that_open_and_close():
    scn = juggle.scenario(juggle.Settings(seconds=1.0))
    m = scn.model
    bones = scn.rig.characters["Juggler"]
    assert len(bones) == 11 and len(set(bones)) == 11
    assert scn.rig.props == ["ball_0", "ball_1", "ball_2"]
    hinges = [m.joint(j).name for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE]
    assert len(hinges) == 14
    assert {"finger_left", "thumb_left", "finger_right", "thumb_right"} <= set(hinges)
    hand = sum(m.body_mass[m.body(f"{n}_left").id] for n in ("palm", "finger", "thumb"))
    assert hand == pytest.approx(0.006 * 75.0)


def _metrics(result):
    a = result.trace.arrays()
    t, bp, hp, holder = a["t"], a["sig_ball_pos"], a["sig_hand_pos"], a["sig_holder"]
    acc = (bp[2:] - 2 * bp[1:-1] + bp[:-2]) / np.diff(t).mean() ** 2
    far = np.linalg.norm(bp[1:-1, :, None] - hp[1:-1, None], axis=-1).min(axis=2) > 0.15
    air = (holder[:-2] < 0) & (holder[1:-1] < 0) & (holder[2:] < 0) & far
    ballistic = np.mean(np.linalg.norm(acc - [0, 0, -G], axis=-1)[air] < 1.0)
    return len(kinds(result, "catch")) / (t[-1] - t[0]), ballistic, bp[..., 2].min()


def _crossing(result):
    throws, catches = kinds(result, "throw"), kinds(result, "catch")
    pairs = []
    for e in throws:
        nxt = [c for c in catches if c["ball"] == e["ball"] and c["t"] > e["t"]]
        if nxt:
            pairs.append(e["hand"] != min(nxt, key=lambda c: c["t"])["hand"])
    return np.mean(pairs)


def test_a_cascade_keeps_going_without_drops(cascade):
    rate, ballistic, lowest = _metrics(cascade)
    assert not kinds(cascade, "drop") and not kinds(cascade, "collision")
    assert rate >= 1.5
    assert ballistic >= 0.98
    assert lowest > 0.7


def test_cascade_throws_cross_and_fountain_throws_do_not(cascade, fountain):
    assert _crossing(cascade) == 1.0
    assert _crossing(fountain) == 0.0
    assert not kinds(fountain, "drop")
    assert _metrics(fountain)[0] >= 1.5


def test_a_shower_keeps_going_one_hand_high_every_throw_crossing():
    shower = simulate(juggle.scenario(juggle.Settings(seconds=20.0, pattern="shower")))
    rate, ballistic, lowest = _metrics(shower)
    assert not kinds(shower, "drop") and not kinds(shower, "collision")
    assert rate >= 1.5 and ballistic >= 0.98 and lowest > 0.7
    assert _crossing(shower) == 1.0
    a = shower.trace.arrays()
    t, z = a["t"], a["sig_ball_pos"][..., 2]
    rise = {0: [], 1: []}
    for e in kinds(shower, "throw"):
        caught = [c["t"] for c in kinds(shower, "catch") if c["ball"] == e["ball"] and c["t"] > e["t"]]
        if caught:
            k0, k1 = np.searchsorted(t, [e["t"], min(caught)])
            rise[e["hand"]].append(z[k0:k1 + 1, e["ball"]].max() - z[k0, e["ball"]])
    high, low = sorted((np.median(rise[0]), np.median(rise[1])), reverse=True)
    assert high >= 2 * low and low > 0.0      # 5s high from one hand, 1s that hop from the other


@pytest.mark.parametrize("pattern, balls", [("423", 3), ("4", 4), ("552", 4), ("5", 5), ("53", 4), ("35", 4),
                                             ("5241", 3), ("534", 4), ("453", 4), ("633", 4),
                                             ("645", 5), ("73", 5), ("636", 5), ("450", 3),
                                             ("64", 5), ("62", 4)])
def test_siteswaps_with_holds_fast_fives_and_four_or_five_balls_keep_going(pattern, balls):
    """552's and the 5-ball cascade's 5s fall faster than the hand matches (juggle_patterns.MATCH_TOP); in 53
    and 5241 the hand that throws a 5 is high above the next, slower ball it catches (juggle_hand._from_above);
    35's first 5, thrown from rest, would carry the palm through the 3 at the top of its arc (avoid); 534 and
    453 throw their 5s from a release capped lower (juggle_hand.RELEASE_Z); 633's 6s are released far below
    where a steady push would end (juggle_hand._capped_scoop), and it starts on its 3s (REST_HIGHEST); 645's
    gentle grip opens early for its 6s (juggle_hand.HIGH_LEAD); 73's 7s push up from no lower than the bent
    arm reaches (juggle_ik.lowest); 636 has no start without a 6, and throws its first 6 from a catch
    (juggle_program.AIR_HIGHEST); 450's hands wait a beat at the catch point for the 4s they do not match in
    full (juggle_hand.Hand._meet_path); 64's and 62's 6s, two beats apart from one hand, take the wide path
    (juggle_patterns.wide_sixes)."""
    result = simulate(juggle.scenario(juggle.Settings(seconds=30.0, pattern=pattern)))
    assert result.trace.arrays()["sig_ball_pos"].shape[1] == balls
    assert not kinds(result, "drop") and not kinds(result, "collision")
    assert _metrics(result)[0] >= 1.5


def test_a_tall_juggler_keeps_going_with_hands_placed_for_his_size():
    tall = juggle.scenario(juggle.Settings(seconds=20.0, pattern="cascade", height=1.85))
    base = juggle.scenario(juggle.Settings(seconds=1.0, pattern="cascade"))
    assert tall.controller.program.patterns[0].size == pytest.approx(1.85 / 1.75)
    high, low = (jp.catch_point(s.controller.program.patterns[0], 0, 3, 3) for s in (tall, base))
    assert high[2] > low[2] + 0.04 and high[0] > low[0]
    result = simulate(tall)
    assert not kinds(result, "drop") and _metrics(result)[0] >= 1.5


def test_a_heavy_jugglers_fingers_close_at_the_same_pace_and_keep_the_showers_passes():
    """Finger and thumb weigh the hand's share of the body; their grip's cap grows with their inertia, so
    a 110 kg juggler's close as fast as the 75 kg reference's (with the cap fixed, the shower dropped
    every ball within 3 s)."""
    def paddles(mass):
        m = juggle.scenario(juggle.Settings(seconds=1.0, pattern="shower", mass=mass)).model
        ids = [m.actuator(f"{part}_left").id for part in ("finger", "thumb")]
        inertia = [m.dof_armature[m.jnt_dofadr[m.actuator_trnid[a, 0]]] + m.body_mass[m.jnt_bodyid[
            m.actuator_trnid[a, 0]]] * juggle_model.FINGER_LENGTH ** 2 / 3 for a in ids]
        return m.actuator_forcerange[ids, 1], np.array(inertia)

    (cap, inertia), (heavy_cap, heavy_inertia) = paddles(75.0), paddles(110.0)
    assert np.allclose(cap, juggle_model.GRIP_TORQUE)
    assert np.allclose(heavy_cap / cap, heavy_inertia / inertia) and np.all(heavy_cap > 1.4 * cap)
    result = simulate(juggle.scenario(juggle.Settings(seconds=8.0, pattern="shower", mass=110.0)))
    assert not kinds(result, "drop") and not kinds(result, "collision")


def test_a_small_jugglers_dive_under_a_pass_moves_out_and_keeps_the_showers_passes(monkeypatch):
    """A 1.4 m juggler's hands are closer together than a 1.75 m one's, and the ball is as big: diving
    from its 5 to get under the pass's catch point, the right hand passed 7 cm from the pass coming across
    and its palm came down on it (the shower at its own timing dropped it at 1.1 s). The dive moves out, away
    from the pass, until the pass keeps jh.VIA_CLEAR from the seat, and the shower keeps every ball."""
    gaps = []
    dive_gap = jh._dive_gap

    def recorded(seg, est, t_from):
        found = dive_gap(seg, est, t_from)
        gaps.append(found[0])
        return found

    monkeypatch.setattr(jh, "_dive_gap", recorded)
    s = juggle.Settings(seconds=6.0, pattern="shower", height=1.4).resolved()
    result = simulate(juggle._build(s, [(jp.resolve("shower"), s.seconds)]))
    assert min(gaps) < 0.075 < jh.VIA_CLEAR   # as planned, the dive passed a pass this close
    assert not kinds(result, "drop") and not kinds(result, "collision") and len(kinds(result, "catch")) >= 20


def test_a_small_jugglers_passing_hand_gets_across_before_its_own_pass_and_keeps_the_showers_balls(monkeypatch):
    """A 1.2 m juggler's passing hand, on its way in and up to the falling 5 just after its pass, struck that
    pass with its finger 0.15 s after the throw (the shower at its own timing dropped it at 1.5 s). Where
    the meet would close in on the pass, the hand gets across to under the catch point first, and the
    shower keeps every ball."""
    moved = []
    clear = jh.Hand._clear_own_pass

    def recorded(hand, *args):
        seg = clear(hand, *args)
        moved.append(seg is not hand.seg)
        return seg

    monkeypatch.setattr(jh.Hand, "_clear_own_pass", recorded)
    s = juggle.Settings(seconds=8.0, pattern="shower", height=1.2, mass=23.0).resolved()
    result = simulate(juggle._build(s, [(jp.resolve("shower"), s.seconds)]))
    assert sum(moved) >= 5
    assert not kinds(result, "drop") and not kinds(result, "collision") and len(kinds(result, "catch")) >= 30


def test_a_small_jugglers_meet_stays_in_the_arms_range_and_keeps_the_fountains_balls(monkeypatch):
    """Matching a 4's fall in full, a 1.4 m juggler's hand rose above its shoulder to meet it, the wrist far
    past its range; the palm tipped and the finger struck the ball (a fountain 20 ms slower than its own
    dropped one at 1.7 s). Such a meet matches less of the fall until the arm keeps within jh.REACH_SLACK
    of its range, and the fountain keeps every ball."""
    reach = []
    plan_meet = jh.Hand._plan_meet

    def recorded(hand, *args):
        plan_meet(hand, *args)
        reach.append(hand.ctrl.overreach[hand.side])

    monkeypatch.setattr(jh.Hand, "_plan_meet", recorded)
    s = juggle.Settings(seconds=10.0, pattern="fountain", height=1.4, mass=33.0).resolved()
    result = simulate(juggle._build(s, [(rehearsal.shifted(jp.resolve("fountain"), 0.02), s.seconds)]))
    assert sum(r > jh.REACH_SLACK for r in reach) >= 3     # meets planned past the range, and planned again
    assert not kinds(result, "drop") and not kinds(result, "collision") and len(kinds(result, "catch")) >= 25


def test_a_dwell_too_short_for_the_gentle_grip_takes_the_ball_quickly_and_keeps_it():
    """The gentle grip needs jh.GENTLE_DWELL to close and open again; in a shorter dwell the fingers snap
    shut (with the gentle grip this cascade rolled a ball to the cup's lip and dropped all three by 3 s)."""
    assert 0.16 < jh.GENTLE_DWELL < min(jp.resolve(name).dwell for name in ("cascade", "fountain", "3", "4"))
    scn = juggle.scenario(juggle.Settings(seconds=10.0, pattern="cascade", dwell=0.16, flight=0.6))
    assert all(h.grip() is jh.GRIPS["quick"] for h in scn.controller.hands)
    result = simulate(scn)
    assert not kinds(result, "drop") and not kinds(result, "collision")
    assert juggle.scenario(juggle.Settings(seconds=1.0)).controller.hands[0].grip() is jh.GRIPS["gentle"]


def test_a_pattern_left_at_its_own_timing_juggles_at_the_first_tempo_its_rehearsal_kept():
    """744 drops its balls within 4 s at its default tempo (beat and dwell 0.26 s), and keeps them 20 ms
    faster: the rehearsal finds that, and the bake juggles there."""
    scn = juggle.scenario(juggle.Settings(seconds=20.0, pattern="744"))
    tried = scn.extra_meta["rehearsal"]
    assert tried[0]["beat"] == pytest.approx(0.26) and tried[0]["first_miss"] is not None
    assert tried[-1]["first_miss"] is None and len(tried) >= 2
    chosen = scn.controller.program.patterns[0]
    assert (chosen.beat, chosen.dwell) == (pytest.approx(tried[-1]["beat"]), pytest.approx(tried[-1]["dwell"]))
    result = simulate(scn)
    assert not kinds(result, "drop") and not kinds(result, "collision")
    assert result.meta["pattern_timing"][0]["beat"] == pytest.approx(chosen.beat)


def test_a_try_that_drops_a_ball_late_in_the_clip_is_not_the_bake():
    """Each try covers the whole clip: 5357 at its own tempo with the feed-forward ahead keeps every ball
    for 10 s and drops one at 10.8 s (a rehearsal of the first 10 s would have taken it); the rehearsal
    goes on, and 20 ms faster keeps every ball to the end of the 12 s clip, the bake kept from the
    rehearsal. (1227 was the example here until the hand that threw a pass kept clear of it: now its
    own tempo keeps every ball.)"""
    result = tasks.runner(juggle, juggle.Settings(seconds=12.0, pattern="5357").resolved(), 200.0).run()
    tried = result.meta["rehearsal"]
    assert [q["first_miss"] is None for q in tried] == [False, False, False, False, True]
    assert 10.0 < tried[3]["first_miss"] < 12.0
    assert result.meta["pattern_timing"][0]["beat"] == pytest.approx(tried[-1]["beat"])
    assert not kinds(result, "drop") and not kinds(result, "collision")
    assert result.trace.count == 12 * 200 + 1


def test_where_no_tempo_keeps_every_ball_the_rehearsal_tries_them_with_the_feed_forward_ahead():
    """7441 drops a ball within 3 s at each of its three tempos with the feed-forward formed at the tick's
    start; with it formed ahead, at the tick's end, the fastest keeps every ball, and the bake juggles
    there, and says so."""
    scn = juggle.scenario(juggle.Settings(seconds=20.0, pattern="7441"))
    tried = scn.extra_meta["rehearsal"]
    start, ahead = [q for q in tried if "feed_forward" not in q], [q for q in tried if "feed_forward" in q]
    assert len(start) == 3 and all(q["first_miss"] is not None for q in start)
    assert tried[len(start):] == ahead and ahead[-1]["first_miss"] is None
    assert scn.extra_meta["feed_forward"] == "ahead" and scn.controller.ahead
    result = simulate(scn)
    assert not kinds(result, "drop") and not kinds(result, "collision")
    summary, _ = juggle.outcome(result.events, result.meta)
    assert "with the feed-forward ahead" in summary


def test_where_neither_feed_forward_keeps_every_ball_the_rehearsal_tries_40_ms_slower():
    """17 at --variation 1 (seed 4) drops a ball within 9 s at each of its four tempos with either
    feed-forward; 40 ms slower it drops one with the feed-forward of the tick's start and keeps every ball
    with it ahead, and that try is the bake."""
    settings = juggle.Settings(seconds=10.0, pattern="17", variation=1.0, seed=4).resolved()
    result = tasks.runner(juggle, settings, 200.0).run()
    tried = result.meta["rehearsal"]
    assert len(tried) == 10 and all(q["first_miss"] < 9.0 for q in tried[:-1])
    assert sum(q.get("feed_forward") == "ahead" for q in tried[:8]) == 4
    own, slower, last = tried[0], tried[8], tried[-1]
    for q in (slower, last):
        assert (q["beat"], q["dwell"]) == (pytest.approx(own["beat"] + 0.04), pytest.approx(own["dwell"] + 0.04))
    assert "feed_forward" not in slower and last["feed_forward"] == "ahead" and last["first_miss"] is None
    assert result.meta["feed_forward"] == "ahead"
    assert result.meta["pattern_timing"][0]["beat"] == pytest.approx(last["beat"])
    assert not kinds(result, "drop") and not kinds(result, "collision")


def test_the_feed_forward_ahead_follows_a_fast_push_closer():
    """At the tick's end the torque is formed for the state the arm reaches there: at the release of 441's
    4s the palm is nearer its planned velocity than with the torque of the tick's start (across, 0.084 m/s
    off on average, ahead 0.044)."""
    s = juggle.Settings(seconds=4.0, pattern="441").resolved()
    errors = {}
    for ahead in (False, True):
        scn = juggle._build(s, [(jp.resolve("441"), s.seconds)], ahead=ahead)
        assert scn.controller.ahead is ahead and scn.extra_meta["feed_forward"] == ("ahead" if ahead else "start")
        errors[ahead] = _release_errors(scn, 4)
    assert len(errors[True]) >= 8 and np.mean(errors[True]) < 0.7 * np.mean(errors[False])


def _release_errors(scn, value):
    """Run `scn`, keeping every ball, and return for each throw of `value` how far (m/s) the palm's velocity
    across at the release is from the planned release velocity."""
    ctrl, thrown, off = scn.controller, scn.controller.thrown, []

    def log(side, ball, slot, release, t):
        if slot.value == value:
            v = np.zeros(6)
            mujoco.mj_objectVelocity(scn.model, scn.data, mujoco.mjtObj.mjOBJ_SITE, ctrl.seat[side], v, 0)
            off.append(np.linalg.norm(v[3:5] - release[1][:2]))
        return thrown(side, ball, slot, release, t)
    ctrl.thrown = log
    result = simulate(scn)
    assert not kinds(result, "drop") and not kinds(result, "collision")
    return off


def test_a_default_timing_that_keeps_its_balls_stays_and_a_timing_given_is_kept():
    """Only a default timing's tempo is rehearsed; at a timing the user gave, a dwell and flight, only the
    juggler's ways are (juggle_rehearsal.WAYS), at that timing; a schedule that keeps every ball in the
    first way at its patterns' timings juggles there."""
    own = juggle.scenario(juggle.Settings(seconds=12.0, pattern="cascade"))
    assert own.extra_meta["rehearsal"] == [{"beat": 0.26, "dwell": 0.26, "first_miss": None}]
    assert own.controller.program.patterns[0].beat == jp.resolve("cascade").beat
    users = juggle.scenario(juggle.Settings(seconds=12.0, pattern="744", dwell=0.26, flight=1.04))
    tried = users.extra_meta["rehearsal"]   # 744 drops a ball at this timing in every way
    assert len(tried) == len(rehearsal.WAYS) == 4 and all(q["first_miss"] is not None for q in tried)
    assert all(q["beat"] == pytest.approx(0.26) and q["dwell"] == 0.26 for q in tried)
    assert users.controller.program.patterns[0].dwell == 0.26
    schedule = juggle.scenario(juggle.Settings(seconds=12.0, schedule="cascade:6,shower:6"))
    assert schedule.extra_meta["rehearsal"] == [{"first_miss": None}]
    for name in ("cascade", "shower", "7531", "441"):
        options = rehearsal.tempos(jp.resolve(name))
        assert options[0] == jp.resolve(name)
        for q in options:
            jp.check_timing(q, "--pattern")


def test_a_schedule_at_its_patterns_own_timings_is_rehearsed_at_tempos_after_its_ways():
    """A 1.35 m juggler drops a ball in the fountain 2.6 s after its switch from the shower, in each of the
    juggler's ways at the patterns' own timings; every pattern's beat and dwell 20 ms longer, with the
    feed-forward ahead, keeps every ball: the bake juggles that, and says so. Given a dwell of the user's, a
    schedule is tried in the ways alone. (The example was the shower into the cascade until the meet kept
    within the arm's range, Hand's REACH_SLACK: that one now keeps every ball 20 ms longer in the first
    way.)"""
    result = bake(seconds=8.0, schedule="shower:3,fountain:5", height=1.35)
    tried = result.meta["rehearsal"]
    assert len(tried) > 4 and all("tempo" not in q and q["first_miss"] is not None for q in tried[:4])
    assert tried[-1] == {"tempo": 0.02, "first_miss": None, "feed_forward": "ahead"}
    timing = {p["name"]: p for p in result.meta["pattern_timing"]}
    for name in ("fountain", "shower"):
        own = jp.resolve(name)
        assert (timing[name]["beat"], timing[name]["dwell"]) == pytest.approx((own.beat + 0.02, own.dwell + 0.02))
    assert not kinds(result, "drop") and not kinds(result, "collision") and kinds(result, "transition")
    summary, _ = juggle.outcome(result.events, result.meta)
    assert "with every pattern's beat and dwell 20 ms longer and the feed-forward ahead (the first try" in summary
    patterns = [p for p, _ in juggle.parse_schedule("shower:3,fountain:5", 0.2)]
    assert [step for step, _ in rehearsal._schedule_options(patterns, own_timing=False)] == [0.0] * 4


def test_a_timing_given_is_juggled_in_the_first_way_that_keeps_every_ball_at_it():
    """5124 at its own timing given as the user's (dwell 0.18 s, flight 0.63 s) drops a ball at 1.2 s with
    the feed-forward at the tick's start, and keeps them all with it ahead: the bake juggles that way, at the
    user's beat and dwell, and says so."""
    result = bake(seconds=4.0, pattern="5124", dwell=0.18, flight=0.63)
    first, second = result.meta["rehearsal"]
    assert first["first_miss"] == pytest.approx(1.21, abs=0.05) and "feed_forward" not in first
    assert second["first_miss"] is None and second["feed_forward"] == "ahead"
    assert result.meta["feed_forward"] == "ahead" and result.meta["avoidance"] == "push"
    timing = result.meta["pattern_timing"][0]
    assert timing["beat"] == pytest.approx(0.27) and timing["dwell"] == 0.18 == first["dwell"] == second["dwell"]
    assert not kinds(result, "drop") and not kinds(result, "collision")
    summary, warnings = juggle.outcome(result.events, result.meta)
    assert summary.endswith(" no drop, with the feed-forward ahead (the first try lost a ball at "
                            f"{first['first_miss']:.2f} s in rehearsal)") and not warnings


def test_where_no_tempo_keeps_every_ball_the_rehearsal_moves_the_dwell_alone():
    """714 drops a ball within 3.9 s at every tempo of the first four rounds and keeps them all with its dwell
    20 ms longer at its own beat (juggle_rehearsal.dwells), with the feed-forward ahead: the fifth round."""
    result = bake(seconds=4.0, pattern="714")
    tried = result.meta["rehearsal"]
    own, kept = tried[0], tried[-1]
    assert all(q["first_miss"] < 3.9 for q in tried[:-1]) and kept["first_miss"] is None
    assert len({(q["beat"], q["dwell"]) for q in tried[:-1]}) > 1     # the tempos were tried first
    assert kept["beat"] == own["beat"] and kept["dwell"] == pytest.approx(own["dwell"] + 0.02)
    assert kept["feed_forward"] == "ahead" and "avoidance" not in kept
    timing = result.meta["pattern_timing"][0]
    assert (timing["beat"], timing["dwell"]) == (kept["beat"], kept["dwell"])
    assert not kinds(result, "drop") and not kinds(result, "collision")
    summary, _ = juggle.outcome(result.events, result.meta)
    assert summary.endswith(f", at a dwell of {kept['dwell']:.2f} s with the feed-forward ahead (its own dwell of "
                            f"{own['dwell']:.2f} s lost a ball at {own['first_miss']:.2f} s in rehearsal)")


def test_a_rehearsal_runs_in_steps_with_its_progress_and_picks_the_same_tempo():
    """The operator and the command line run the rehearsal in steps (staged.Staged), so the status bar and
    stderr show it and Esc stops it: each try covers the clip, stops at its first miss, and the one that
    kept every ball is kept as the bake, which is the one juggle.scenario makes in one go, bit for bit."""
    from active_motion.controllers.staged import Staged

    s = juggle.Settings(seconds=5.0, pattern="744").resolved()   # its default tempo drops a ball at 3.2 s
    whole = simulate(juggle.scenario(s))
    staged = tasks.runner(juggle, s, 200.0)
    assert isinstance(staged, Staged)
    seen = []
    while not staged.done:
        staged.advance(50)
        seen.append((staged.stage, staged.fraction))
    stages = list(dict.fromkeys(stage for stage, _ in seen))
    # three tempos at the feed-forward of the tick's start, then the same three ahead (its timing refuses the
    # third round's 40 ms slower), then those six with collision avoidance early, then the dwell alone 20 and
    # 40 ms shorter and longer in each of the four ways: 28 tries at most (20 ms faster drops a ball at 3.9 s,
    # 40 ms faster keeps them)
    assert stages == ["rehearsing tempo 1 of 28", "rehearsing tempo 2 of 28", "rehearsing tempo 3 of 28", "simulating"]
    # the first try's progress is of the clip; it stops soon after its miss at 3.18 s (0.64 of the clip: a
    # drop is seen as the ball nears the floor), not at the clip's end
    first = [f for stage, f in seen if stage == "rehearsing tempo 1 of 28"]
    assert 0.0 < first[0] < 0.5 < first[-1] < 0.8
    assert seen.index(("simulating", 1.0)) == len(seen) - 1   # the third try was the bake: nothing run again
    steps = staged.result()
    assert steps.meta["rehearsal"] == whole.meta["rehearsal"] and len(whole.meta["rehearsal"]) == 3
    a, b = whole.trace.arrays(), steps.trace.arrays()
    assert all(np.array_equal(a[k], b[k]) for k in a) and steps.events == whole.events
    users = tasks.runner(juggle, juggle.Settings(seconds=1.0, pattern="744", dwell=0.26, flight=1.04).resolved())
    assert users.stage == "rehearsing try 1 of 4"   # the user's timing: only the ways are tried


def test_the_command_line_shows_the_rehearsal_before_the_simulation(tmp_path):
    r = run_cli("bake", "juggle", "--seconds", "1", "--trace", tmp_path / "t.npz")
    assert r.returncode == 0, r.stderr
    lines = r.stderr.splitlines()
    rehearsing = [k for k, line in enumerate(lines) if line.startswith("rehearsing tempo 1 of 36: ")]
    simulating = [k for k, line in enumerate(lines) if line.startswith("simulating: ")]
    assert rehearsing and simulating and max(rehearsing) < min(simulating)


@pytest.mark.parametrize("schedule", ["441:6,cascade:6", "441:6,shower:6", "cascade:6,441:6", "cascade:6,531:6",
                                      "531:6,5241:6", "fountain:6,531:6", "423:6,531:6"])
def test_a_schedule_into_or_out_of_passes_switches_and_keeps_its_balls(schedule):
    """Passes are timed at the beats they fall between (juggle_program.Program._tight_beats). Out of 441, its
    promised pass judged at the new pattern's beat fitted no transition, and the juggler went on with 441 with
    no word of it; into 441 and 531 from the cascade, a pass came 0.19 s after its hand's throw, and the hand
    missed it (a ball dropped 0.8 s after the switch). From 531 into 5241 a ball was passed and passed straight
    back, held 0.09 s between (siteswap.transition's passes_in_a_row). Into 531 from the fountain and from 423,
    531's first 1 passed a 4 where 531 passes a 5, caught lower and wider 0.15 s after its hand's 5, and a ball
    dropped 1.3 s after the switch (siteswap.transition's arrivals)."""
    result = bake(schedule=schedule)
    switches = kinds(result, "transition")
    assert len(switches) == 1 and 6.0 <= switches[0]["t"] <= 9.0
    assert switches[0]["to"] == schedule.split(",")[1].split(":")[0]
    assert not kinds(result, "drop") and not kinds(result, "collision")


def test_siteswap_441_keeps_going_with_its_passes():
    result = simulate(juggle.scenario(juggle.Settings(seconds=40.0, pattern="441")))
    assert not kinds(result, "drop") and not kinds(result, "collision")
    assert _metrics(result)[0] >= 1.5
    assert _crossing(result) == pytest.approx(1 / 3, abs=0.03)     # only the 1s change hands


def test_hand_states_follow_the_papers_cycle(cascade):
    names = cascade.meta["states"]["hand_right"]
    assert names == ["meet", "decelerate", "accelerate", "follow"]
    s = cascade.trace.arrays()["state_hand_right"]
    changes = s[1:][s[1:] != s[:-1]]
    prev = s[0]
    for cur in changes:
        assert cur == (prev + 1) % 4
        prev = cur


def test_catches_meet_the_ball_gently(cascade):
    a = cascade.trace.arrays()
    t = a["t"]
    rel = []
    for e in kinds(cascade, "catch"):
        k = int(np.searchsorted(t, e["t"]))
        hand_v = (a["sig_hand_pos"][k + 1, e["hand"]] - a["sig_hand_pos"][k - 1, e["hand"]]) / (t[k + 1] - t[k - 1])
        rel.append(np.linalg.norm(a["sig_ball_vel"][k - 2, e["ball"]] - hand_v))
    assert np.median(rel) < 0.6


def test_same_seed_same_trace():
    runs = [simulate(juggle.scenario(juggle.Settings(seconds=2.0, seed=3))).trace.arrays() for _ in range(2)]
    for key in runs[0]:
        assert np.array_equal(runs[0][key], runs[1][key]), key


def test_the_motion_does_not_depend_on_how_often_it_is_recorded():
    """The hands read the palms' sites; at a tick without a trace sample those held the previous physics
    step's frames, so at --trace-rate 50 the juggle went another way (4 cm off within 1 s)."""
    runs = {rate: simulate(juggle.scenario(juggle.Settings(seconds=1.0)), trace_rate=rate) for rate in (200.0, 50.0)}
    every = runs[200.0].trace.arrays()["qpos"][::4]
    sparse = runs[50.0].trace.arrays()["qpos"]
    assert len(sparse) == len(every) and np.array_equal(sparse, every)
    assert runs[200.0].events == runs[50.0].events


def test_a_bake_reports_its_catches_and_warns_of_drops_and_collisions():
    events = [{"t": 0.3, "kind": "throw", "ball": 0, "hand": 1}, {"t": 0.8, "kind": "catch", "ball": 0, "hand": 0},
              {"t": 1.2, "kind": "collision", "balls": [0, 1]}, {"t": 2.5, "kind": "drop", "ball": 1},
              {"t": 2.25, "kind": "drop", "ball": 2}]
    summary, warnings = juggle.outcome(events)
    assert summary == "1 catch, 2 drops"
    assert warnings == ["2 balls dropped, the first at 2.25 s", "1 ball-ball collision in the air, the first at 1.20 s"]
    assert juggle.outcome(events[:2]) == ("1 catch, no drop", [])
    # a tempo the rehearsal moved is said: the bake is not at the beat the pattern's own timing gives
    own = {"beat": 0.26, "dwell": 0.26, "first_miss": None}
    assert juggle.outcome(events[:2], {"rehearsal": [own]}) == ("1 catch, no drop", [])
    moved = [dict(own, first_miss=3.18), {"beat": 0.24, "dwell": 0.24, "first_miss": None}]
    summary, _ = juggle.outcome(events[:2], {"rehearsal": moved})
    assert summary == "1 catch, no drop, at a beat of 0.24 s (its own 0.26 s lost a ball at 3.18 s in rehearsal)"
    none = [dict(own, first_miss=1.2), {"beat": 0.24, "dwell": 0.24, "first_miss": 2.5}]
    summary, warnings = juggle.outcome(events, {"rehearsal": none})
    assert summary.endswith(", at a beat of 0.24 s, the tempo that kept every ball longest in rehearsal (2.50 s; "
                            "none of the 2 tried kept them all)") and len(warnings) == 2
    # a dwell moved alone (the rehearsal's fifth round) is said as the dwell
    shorter = [dict(own, first_miss=1.2), {"beat": 0.26, "dwell": 0.24, "first_miss": None}]
    summary, _ = juggle.outcome(events[:2], {"rehearsal": shorter})
    assert summary == ("1 catch, no drop, at a dwell of 0.24 s (its own dwell of 0.26 s lost a ball at 1.20 s in "
                       "rehearsal)")
    # at a timing the user gave, the rehearsal's tries keep it (juggle_rehearsal.WAYS): only the way is said
    ways = [{"first_miss": 1.2}, {"first_miss": None, "feed_forward": "ahead"}]
    summary, _ = juggle.outcome(events[:2], {"rehearsal": ways})
    assert summary == "1 catch, no drop, with the feed-forward ahead (the first try lost a ball at 1.20 s in rehearsal)"
    ways = [dict(own, first_miss=2.5), dict(own, first_miss=1.2, avoidance="carry")]
    summary, _ = juggle.outcome(events, {"rehearsal": ways})
    assert summary.endswith(", as the first try, which kept every ball longest in rehearsal (2.50 s; none of the 2 "
                            "tried kept them all)")


def test_the_command_line_warns_when_the_juggler_drops_a_ball(tmp_path):
    # a cascade this low and fast is one the juggler cannot keep: its first throws strike the ball already
    # in the air (the drop at 0.8 s is what is reported, not what is tested for)
    r = run_cli("bake", "juggle", "--seconds", "2", "--dwell", "0.26", "--flight", "0.4")
    assert r.returncode == 0, r.stderr
    done = [line for line in r.stderr.splitlines() if line.startswith("done: juggle")]
    warned = [line for line in r.stderr.splitlines() if line.startswith("warning: ")]
    assert len(done) == 1 and " catches, " in done[0] and " drop" in done[0]
    assert ("no drop" in done[0]) == (not warned)
    assert warned, "this timing was picked because it drops a ball; pick another if the juggler now keeps it"
    assert "dropped, the first at" in warned[0]


def _catch_spread(result):
    """The standard deviation (m) of where each hand catches, across and in depth, after the start."""
    a = result.trace.arrays()
    spread = []
    for hand in (0, 1):
        at = [a["sig_ball_pos"][np.searchsorted(a["t"], e["t"]), e["ball"], :2]
              for e in kinds(result, "catch") if e["hand"] == hand and e["t"] > 3.0]
        spread.append(np.std(at, axis=0))
    return np.array(spread)


def test_variation_scatters_every_throw_and_the_feedback_laws_keep_the_balls(cascade):
    """The paper's Discussion: exactly repeated motion looks robot-like. --variation scatters each throw's aim
    and height (seeded); the catching hand, phase correction and collision avoidance absorb it."""
    varied = simulate(juggle.scenario(juggle.Settings(seconds=20.0, pattern="cascade", variation=1.0, seed=5)))
    assert not kinds(varied, "drop") and not kinds(varied, "collision")
    rate, ballistic, _ = _metrics(varied)
    assert rate >= 1.5 and ballistic >= 0.98
    plain, scattered = _catch_spread(cascade), _catch_spread(varied)
    assert (scattered > 0.005).all() and (scattered > 3 * plain).all(), (plain, scattered)
    again = simulate(juggle.scenario(juggle.Settings(seconds=20.0, pattern="cascade", variation=1.0, seed=5)))
    other = simulate(juggle.scenario(juggle.Settings(seconds=20.0, pattern="cascade", variation=1.0, seed=6)))
    assert np.array_equal(varied.trace.arrays()["qpos"], again.trace.arrays()["qpos"])
    assert not np.array_equal(varied.trace.arrays()["qpos"], other.trace.arrays()["qpos"])


def test_a_small_scatter_does_not_turn_collision_avoidance_the_other_way():
    """423's first 4 clears the arriving 3 by neither shift; forward it passes 1.8 cm clear, back it strikes
    it. Their predicted clearances differ by less than the paths' accuracy (juggle_control.AVOID_TIE), so a
    3 mm scatter must not flip the choice: it did, and every tempo of the rehearsal dropped within 2 s."""
    for variation in (0.0, 0.3, 1.0):
        s = juggle.Settings(seconds=3.0, pattern="423", dwell=0.24, flight=0.48, variation=variation, seed=1)
        result = simulate(juggle.scenario(s))
        assert not kinds(result, "drop") and not kinds(result, "collision"), variation


@pytest.mark.parametrize("settings, option", [
    (dict(pattern="432"), "--pattern"),
    (dict(schedule="cascade:5,juggle:5"), "--schedule"),
    (dict(pattern="cascade", dwell=0.9, flight=0.3), "--dwell"),
    (dict(pattern="cascade", schedule="cascade:5"), "--schedule"),
    (dict(schedule="cascade:5,4:5"), "--schedule"),
    (dict(pattern="cascade", variation=1.5), "--variation"),
    (dict(pattern="cascade", variation=float("nan")), "--variation"),
])
def test_bad_settings_are_refused(settings, option):
    with pytest.raises(InputError) as e:
        juggle.Settings(**settings).resolved()
    assert e.value.option == option


def test_cli_refuses_an_invalid_siteswap_and_writes_nothing(tmp_path):
    out = tmp_path / "t.npz"
    r = run_cli("bake", "juggle", "--pattern", "432", "--seconds", "1", "--trace", out)
    assert r.returncode == 2 and "error:" in r.stderr and "432" in r.stderr
    assert not out.exists()


def test_the_issue_schedule_keeps_every_ball_through_three_transitions():
    plan = "cascade:15,shower:15,fountain:15,cascade:15"
    result = bake(schedule=plan)
    assert not kinds(result, "drop") and not kinds(result, "collision")
    moves = kinds(result, "transition")
    assert [(e["from"], e["to"]) for e in moves] == [("cascade", "shower"), ("shower", "fountain"),
                                                     ("fountain", "cascade")]
    for e, switch in zip(moves, (15.0, 30.0, 45.0)):
        assert switch <= e["t"] <= switch + 3.0


def test_schedule_switches_patterns_with_a_transition_event():
    scn = juggle.scenario(juggle.Settings(schedule="cascade:3,fountain:4"))
    result = simulate(scn)
    moves = kinds(result, "transition")
    assert [(e["from"], e["to"]) for e in moves] == [("cascade", "fountain")]
    assert 3.0 <= moves[0]["t"] <= 6.0
    assert result.meta["patterns"] == ["cascade", "fountain"]
    pattern = result.trace.arrays()["sig_pattern"]
    assert pattern[0] == 0 and pattern[-1] == 1


def test_a_ball_caught_after_its_throw_time_is_thrown_late_not_blown_up():
    # 71's passes arrive late in the hand that throws the 7 at once: the hand throws as soon as it can
    # (it planned a carry that ended before it began, and the servos ran off to 1e48 N m)
    result = simulate(juggle.scenario(juggle.Settings(seconds=4.0, pattern="71")))
    q = result.trace.arrays()["qpos"]
    assert np.isfinite(q).all() and np.abs(q).max() < 100
    assert kinds(result, "throw") and kinds(result, "catch")


def _nearest_sample_error_deg(result, frame_times, every=5):
    """The contract's bake check without Blender: each 5th frame's orientation against the trace's
    nearest sample (the bake samples the frame times exactly; the check reads the 200 Hz trace)."""
    t = result.trace.t[:result.trace.count]
    q = result.trace.xquat[:result.trace.count]
    worst = 0.0
    for f in range(0, len(frame_times), every):
        k = int(np.clip(np.searchsorted(t, frame_times[f]), 1, len(t) - 1))
        near = k if frame_times[f] - t[k - 1] > 0.5 * (t[k] - t[k - 1]) else k - 1
        dots = np.abs(np.einsum("bi,bi->b", q[near, 1:], result.frames.xquat[f, 1:]))
        worst = max(worst, float(np.degrees(2 * np.arccos(np.clip(dots, 0, 1))).max()))
    return worst


def test_a_cascade_bake_stays_within_a_degree_of_the_trace_samples():
    """Every body turns under 600 deg/s: finger and thumb close gently, the forearm matches a 2.6 m/s fall."""
    frames = np.arange(0, 20 * 24 + 1) / 24
    result = simulate(juggle.scenario(juggle.Settings(seconds=20.0, pattern="cascade")), 200.0, frames)
    assert not kinds(result, "drop")
    assert _nearest_sample_error_deg(result, frames) < 1.0


def test_fingers_take_a_ball_gently_where_the_hand_matches_its_fall_and_quickly_where_it_does_not():
    from active_motion.controllers.tasks.juggle_hand import GRIPS
    for pattern, grip in (("cascade", "gentle"), ("fountain", "gentle"), ("shower", "quick"), ("441", "quick")):
        scn = juggle.scenario(juggle.Settings(seconds=1.0, pattern=pattern))
        hands = scn.controller.hands
        assert {h.grip() for h in hands} == {GRIPS[grip]}, pattern
    # and after a switch, the new pattern's grip
    scn = juggle.scenario(juggle.Settings(seconds=8.0, schedule="cascade:3,shower:5"))
    result = simulate(scn)
    assert kinds(result, "transition") and not kinds(result, "drop")
    assert {h.grip() for h in scn.controller.hands} == {GRIPS["quick"]}


def test_a_hand_that_catches_nothing_waits_instead_of_searching_forever():
    """In 60 every ball stays in the right hand (a one-handed column): the left has nothing to meet."""
    result = simulate(juggle.scenario(juggle.Settings(seconds=2.0, pattern="60")))
    assert [e for e in kinds(result, "throw") if e["hand"] == 0] == []
    assert [e for e in kinds(result, "catch") if e["hand"] == 0] == []
    assert kinds(result, "throw")


def test_an_empty_hand_has_no_throw_to_clear():
    """A hand whose ball dropped on its way still comes to its throw (672 did, 24 s in): collision avoidance
    has nothing to move then, where it used to fail on the missing ball."""
    ctrl = juggle.scenario(juggle.Settings(seconds=1.0)).controller
    hand = ctrl.hands[1]                  # the right hand holds beat 0's ball at the start
    slot = ctrl.program.slot(hand.k)
    release = ctrl.release_state(1, slot)
    free = next(b for b in range(ctrl.nb) if ctrl.rec.holder[b] < 0)
    # a ball planned right along the new throw's flight
    ctrl.planned[free] = (hand.t_release, release[0] + np.array([0.0, 0.0, SEAT]), release[1])
    assert ctrl.avoid(1, slot, release) != 0.0
    hand.ball = None
    assert ctrl.avoid(1, slot, release) == 0.0


def test_collision_avoidance_finds_the_closest_approach_between_samples():
    """Under one gravity two balls' separation changes linearly, so the closest approach is exact. A 4 rising
    into a 5 falling head on (531 into 441) closes at 7 m/s: 30 samples over the flight passed it by."""
    from active_motion.controllers.tasks.juggle_control import BALL_RADIUS, CLEAR, closest_approach
    from active_motion.controllers.tasks.juggle_plan import flight
    dt, end = 0.001, 0.9
    rising = (np.array([0.34, 0.15, 1.3]), np.array([0.0, 0.2, 4.3]))
    falling = (np.array([0.3, 0.25, 1.87]), np.array([0.0, -0.3, -3.0]))

    def gaps(taus):
        return np.linalg.norm(flight(*rising, taus, dt) - flight(*falling, taus, dt), axis=1)

    unit = np.array([0.0, 1.0])
    offset = flight(*rising, unit, dt) - flight(*falling, unit, dt)
    nearest = closest_approach(offset[0], offset[1] - offset[0], end)
    assert nearest == pytest.approx(gaps(np.linspace(0.0, end, 900001)).min(), abs=1e-6)
    assert nearest < 2 * BALL_RADIUS + CLEAR < gaps(np.linspace(0.0, end, 30)).min()   # what 30 samples miss
    # clipped to the interval: before the closest approach, the nearest is at its end
    assert closest_approach(offset[0], offset[1] - offset[0], 0.05) == pytest.approx(gaps(np.array([0.05]))[0])


def test_a_switch_keeps_every_ball_where_a_throw_would_meet_a_ball_in_the_air_head_on():
    """531 into 441: the first 4 after the switch met the falling 5 head on, between the samples of the
    prediction collision avoidance used to make (juggle_control.closest_approach)."""
    result = bake(schedule="531:4,441:4")
    assert len(kinds(result, "transition")) == 1
    assert not kinds(result, "drop") and not kinds(result, "collision")


def test_collision_avoidance_finds_a_ball_that_would_cross_between_two_samples():
    """663's first 6, thrown at 0.51 s, rose into a falling 3 70 ms later, between two of the 30 points of its
    flight (45 ms apart) where a steady pattern's avoidance looked for the others, and struck it. Each pair's
    exact closest approach, at every throw, moves that throw instead (juggle_control._ball_gap)."""
    result = bake(seconds=1.5, pattern="663", dwell=0.26, flight=1.04)
    first = kinds(result, "throw")[0]
    assert first["t"] == pytest.approx(0.51)
    assert [e for e in kinds(result, "avoid") if e["ball"] == first["ball"] and e["t"] == pytest.approx(first["t"])]
    assert not kinds(result, "collision") and not kinds(result, "drop")


def test_collision_avoidance_as_the_carry_is_planned_gives_the_move_the_whole_carry():
    """615's first 6 (its default tempo, beat 0.27 s) clears a ball in the air only three radii forward.
    Moved at its push, it leaves 0.36 m/s off its line along x; moved as its carry is planned (the
    rehearsal's fourth round, juggle_hand.Hand._avoid_early), 0.11 m/s."""
    s = juggle.Settings(seconds=0.6, pattern="615").resolved()
    off = {}
    for early in (False, True):
        scn = juggle._build(s, [(jp.resolve("615"), s.seconds)], avoid_early=early)
        assert scn.controller.avoid_early is early and scn.extra_meta["avoidance"] == ("carry" if early else "push")
        off[early] = _first_release_off(scn, 6)
    assert abs(off[True][0]) < 0.15 and abs(off[False][0]) > 0.3
    assert np.linalg.norm(off[True]) < 0.5 * np.linalg.norm(off[False])


def test_a_hand_resting_its_ball_moves_it_while_it_waits_where_avoidance_moves_the_throw():
    """37's first 7, thrown from rest by the left hand at 0.56 s, clears a ball in the air only three radii
    forward. Moved at its push (about 0.12 s) it left 0.32 m/s off its line along x, came down 25 cm in
    front of the catching hand, and every ball was dropped within 3 s. The resting hand looks while it
    waits (juggle_hand.Hand._look_while_resting) and carries the ball to the moved push's bottom, so the
    push stays straight."""
    s = juggle.Settings(seconds=1.0, pattern="37").resolved()
    scn = juggle._build(s, [(jp.resolve("37"), s.seconds)])
    left, moved = scn.controller.hands[0], []
    look = left._look_while_resting

    def logged(t):
        look(t)
        moved.append((t, left.rest_shift))
    left._look_while_resting = logged
    off = _first_release_off(scn, 7)
    assert any(t < 0.4 and shift == pytest.approx(3 * juggle.BALL_RADIUS) for t, shift in moved)
    assert abs(off[0]) < 0.1
    avoided = [e for e in kinds(simulate(juggle._build(s, [(jp.resolve("37"), s.seconds)])), "avoid")
               if e["t"] == pytest.approx(0.56)]
    assert len(avoided) == 1     # logged once, however often the hand looked


def test_37_keeps_every_ball_with_its_throws_from_rest_moved_while_the_hand_waits():
    """With every 7 moved at its push, no try of 37's rehearsal kept its balls past 2.74 s (the first 7 came
    down at 2.1 s). Now one does (its fifth round's, at a dwell 40 ms longer, over 30 s too)."""
    result = bake(seconds=4.0, pattern="37")
    assert result.meta["rehearsal"][-1]["first_miss"] is None
    assert not kinds(result, "drop") and not kinds(result, "collision")


def test_a_hand_reads_a_balls_flight_only_once_it_flies_to_that_hands_catch():
    """A ball's flight tells a hand where to meet it only for the catch it was thrown to: each ball in the
    air at the start flies to its own beat, and a hand waiting for it on a later beat aims at that beat's
    nominal catch until the ball is thrown there."""
    scn = juggle.scenario(juggle.Settings(seconds=1.0, pattern="0156"))
    ctrl, prog = scn.controller, scn.controller.program
    assert ctrl.bound
    for ball, beat in ctrl.bound.items():
        assert ctrl.predict(ball, prog.slot(beat)) is not None
        assert ctrl.predict(ball, prog.slot(beat + 2)) is None


def test_a_pass_committed_while_its_ball_comes_down_is_met_where_the_pass_goes():
    """In 0156 the left hand catches its 6 and passes it on as a 1 to the right hand, idle since its 0. The
    right hand learns the ball is coming the tick the left hand's catch commits the pass, before the ball is
    seen seated; it read the ball's flight then, the 6 still falling into the left hand, met it there, gave
    it up as missed, and the pass landed at 7.8 s on a hand that no longer waited for it (dropped at 9.03 s;
    0156's beat, its dwell 20 ms longer, the first way). The flight is read only once the ball flies there."""
    s = juggle.Settings(seconds=10.0, pattern="0156").resolved()
    result = simulate(juggle._build(s, [(replace(jp.resolve("0156"), dwell=0.2), s.seconds)]))
    assert not kinds(result, "drop") and not kinds(result, "collision")
    passes = [e for e in kinds(result, "throw") if 7.5 < e["t"] < 7.6]
    assert passes and any(c["ball"] == passes[0]["ball"] and c["hand"] != passes[0]["hand"]
                          and c["t"] < passes[0]["t"] + 0.4 for c in kinds(result, "catch"))


def _first_release_off(scn, value):
    """Run `scn`; the first throw of `value`'s velocity 40 ms after its release, gravity's part taken out,
    less the velocity planned for it (m/s, x y z)."""
    ctrl, thrown, first = scn.controller, scn.controller.thrown, []

    def log(side, ball, slot, release, t):
        if slot.value == value and not first:
            first.append((ball, t, np.array(release[1])))
        return thrown(side, ball, slot, release, t)
    ctrl.thrown = log
    a = simulate(scn).trace.arrays()
    ball, t, planned = first[0]
    k = int(np.searchsorted(a["t"], t + 0.04 - 1e-9))
    return a["sig_ball_vel"][k, ball] + np.array([0.0, 0.0, G * (a["t"][k] - t)]) - planned


def test_where_no_try_keeps_every_ball_the_rehearsal_tries_them_with_collision_avoidance_early():
    """615 (10 s) drops a ball at each tempo with either feed-forward; with collision avoidance as each
    carry is planned, at its default tempo with the feed-forward ahead it keeps every ball, and the bake
    juggles there, and says so."""
    result = tasks.runner(juggle, juggle.Settings(seconds=10.0, pattern="615").resolved(), 200.0).run()
    tried = result.meta["rehearsal"]
    plain = [q for q in tried if "avoidance" not in q]
    assert len(plain) == 8 and all(q["first_miss"] is not None for q in plain)
    assert tried[:8] == plain and all(q["avoidance"] == "carry" for q in tried[8:])
    assert tried[-1]["first_miss"] is None and tried[-1]["feed_forward"] == "ahead"
    assert result.meta["avoidance"] == "carry" and result.meta["feed_forward"] == "ahead"
    assert not kinds(result, "drop") and not kinds(result, "collision")
    summary, _ = juggle.outcome(result.events, result.meta)
    assert "with the feed-forward ahead and collision avoidance as the carry is planned" in summary


def test_just_after_a_switch_collision_avoidance_reads_the_balls_where_they_fly():
    """For SWITCH_SETTLE after a switch the balls in the air are predicted from their fitted flights, not
    their plans: out of 441 into the fountain a plan was 5 cm off, and a 4 predicted clear struck a 4."""
    from active_motion.controllers.tasks.juggle_control import FIT_SAMPLES, SWITCH_SETTLE
    from active_motion.controllers.tasks.juggle_plan import flight
    ctrl = juggle.scenario(juggle.Settings(seconds=1.0)).controller
    hand = ctrl.hands[1]
    slot = ctrl.program.slot(hand.k)
    release = ctrl.release_state(1, slot)
    free = next(b for b in range(ctrl.nb) if ctrl.rec.holder[b] < 0)
    lift = np.array([0.0, 0.0, SEAT])
    # planned 1 m to the side, seen flying right along the new throw's flight
    ctrl.planned[free] = (hand.t_release, release[0] + lift + np.array([0.0, 1.0, 0.0]), release[1])
    ctrl.released[free] = -1.0
    now = ctrl.rec.now
    taus = now - hand.t_release - ctrl.dt * np.arange(FIT_SAMPLES)[::-1]
    ctrl.hist[:, free] = flight(release[0] + lift, release[1], taus, ctrl.step_dt)
    ctrl.samples = FIT_SAMPLES
    assert ctrl.avoid(1, slot, release) == 0.0               # in a steady pattern, by the plans
    ctrl.program.transitions.append((now, 0, 0))
    assert ctrl.avoid(1, slot, release) != 0.0               # just after a switch, by the flights seen
    ctrl.rec.now = now + SWITCH_SETTLE + 0.01
    assert ctrl.avoid(1, slot, release) == 0.0
    result = bake(schedule="441:6,fountain:6")
    assert len(kinds(result, "transition")) == 1
    assert not kinds(result, "drop") and not kinds(result, "collision")

def test_a_gentle_grip_opens_early_for_a_high_throw():
    """The gentle grip's fingers open slowly (350 deg/s): for a 6 or 7 they start HIGH_LEAD before the release;
    the quick grip's snap open, and keep their own lead."""
    gentle = juggle.scenario(juggle.Settings(seconds=1.0, pattern="645")).controller.hands[1]
    quick = juggle.scenario(juggle.Settings(seconds=1.0, pattern="612")).controller.hands[1]
    for hand, grip in ((gentle, jh.GRIPS["gentle"]), (quick, jh.GRIPS["quick"])):
        assert hand.grip() == grip
        hand.value = 4
        assert hand._open_lead() == grip.lead
        hand.value = 6
        assert hand._open_lead() == (jh.HIGH_LEAD if grip is jh.GRIPS["gentle"] else grip.lead)


def test_the_balls_in_the_air_at_the_start_are_placed_clear_of_each_other():
    """In 2675 a 7 in the air at the start came down through the top of a 6, 2.4 cm from it with any release
    shift aimed back at its catch: its whole flight moves along x instead (juggle.START_MOVES), its catch too."""
    scn = juggle.scenario(juggle.Settings(seconds=1.0, pattern="2675"))
    ctrl = scn.controller
    flights = [(*ctrl.planned[b], ctrl.rec.catch_due[b]) for b in sorted(ctrl.planned)]
    assert len(flights) >= 3
    gaps = [juggle._gap(a, b, scn.model.opt.timestep) for i, a in enumerate(flights) for b in flights[:i]]
    assert min(gaps) >= 2 * juggle.BALL_RADIUS + juggle.CLEAR
    lands = [a[1] + a[2] * (a[3] - a[0]) for a in flights]
    assert max(abs(x - jp.X_HANDS) for x, _, _ in lands) > 2 * juggle.BALL_RADIUS - 1e-6    # a moved catch
    result = simulate(scn)
    assert not kinds(result, "collision") and not kinds(result, "drop")


def test_a_short_carry_turns_up_within_the_bent_arms_reach():
    """In 741 the right hand throws a 7 0.16 s after it catches a 1. The steady scoop turned up 8 cm under
    where the bent arm reaches (juggle_ik.lowest); there the wrist fell short of its target, the palm swung
    4 cm back toward the shoulder in 30 ms, and the ball rolled out of the cup and left 4.6 m/s too slow.
    Turning up no more than juggle_hand.REACH_DIP under it, the palm keeps to its path and the 7 leaves near
    its planned velocity."""
    s = juggle.Settings(seconds=1.0, pattern="741").resolved()
    scn = juggle._build(s, [(jp.resolve("741"), s.seconds)])
    ctrl, thrown, sevens = scn.controller, scn.controller.thrown, []

    def log(side, ball, slot, release, t):
        if slot.value == 7:
            sevens.append((t, ball, release[1].copy()))
        return thrown(side, ball, slot, release, t)
    ctrl.thrown = log
    runner, d = sim.Runner(scn, 200.0), scn.data
    while not runner.done and not (sevens and d.time >= sevens[0][0] + 0.05):
        runner.advance(1)
    assert sevens, "741 threw no 7 in its first second"
    t_release, ball, planned = sevens[0]
    assert ctrl.rec.holder[ball] == -1
    flying = d.qvel[ctrl.ball_dof[3 * ball:3 * ball + 3]] + np.array([0.0, 0.0, G]) * (d.time - t_release)
    assert np.linalg.norm(flying - planned) < 1.0
