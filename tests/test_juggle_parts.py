"""The juggler's parts on their own: inverse kinematics against MuJoCo's forward kinematics, paths and the
throws' scatter."""
import mujoco
import numpy as np
import pytest

from active_motion.controllers import bodies
from active_motion.controllers.tasks import juggle_hand, juggle_ik as ik, juggle_model
from active_motion.controllers.tasks.juggle_model import ARM_JOINTS, SIDES
from active_motion.controllers.tasks.juggle_plan import G, Axes, Chain, Quintic
from active_motion.controllers.tasks.juggle_scatter import AIM_SPREAD, CLIP, TIME_SPREAD, Scatter


@pytest.fixture(scope="module")
def arm():
    spec, _, geo = juggle_model.build(bodies.adult(1.75, 75.0), 3)
    model = spec.compile()
    return model, mujoco.MjData(model), geo


def _palm(model, data, side, q):
    for name, value in zip(ARM_JOINTS, q):
        data.qpos[model.jnt_qposadr[model.joint(f"{name}_{SIDES[side]}").id]] = value
    mujoco.mj_kinematics(model, data)
    return data.site(f"palm_centre_{SIDES[side]}").xpos.copy()


@pytest.mark.parametrize("side", [0, 1])
def test_inverse_kinematics_puts_the_palm_on_its_target(arm, side):
    model, data, geo = arm
    sign = 1.0 if side == 0 else -1.0
    targets = np.array([[0.34, sign * y, z] for y in (0.08, 0.2, 0.3) for z in (1.0, 1.15, 1.3)])
    for target, q in zip(targets, ik.solve(geo, targets, side)):
        assert np.abs(_palm(model, data, side, q) - target).max() < 1e-6


def test_out_of_reach_the_joint_path_bends_smoothly(arm, monkeypatch):
    """A straight palm path from well inside reach to 10 cm past it: the elbow straightens without a kink
    (the planned joint acceleration stays finite), and the palm stops short of the target."""
    model, data, geo = arm
    s = np.linspace(0.0, 1.0, 1001)
    path = np.array([0.34, 0.15, 1.05]) + s[:, None] * np.array([0.0, -0.1, -0.45])
    q = ik.solve(geo, path, 0)
    soft = np.abs(np.diff(q[:, 3], 2)).max()
    monkeypatch.setattr(ik, "REACH_SOFT", 1e-9)     # the hard stop it replaced
    hard = np.abs(np.diff(ik.solve(geo, path, 0)[:, 3], 2)).max()
    assert soft < hard / 10
    assert q[:, 3].min() > ik.MIN_BEND - 1e-9
    last = _palm(model, data, 0, q[-1])
    assert np.linalg.norm(last - path[-1]) > 0.01


@pytest.mark.parametrize("side", [0, 1])
def test_the_lowest_bent_reach_is_where_the_palm_starts_to_fall_short(arm, side):
    """At ik.lowest the palm is still put on its target, the elbow bent; a little lower it falls short."""
    model, data, geo = arm
    sign = 1.0 if side == 0 else -1.0
    for x, y in ((0.34, 0.08), (0.3, 0.2), (0.38, 0.3)):
        z = ik.lowest(geo, x, sign * y, side)
        assert 0.8 < z < 1.1
        at, below = ik.solve(geo, [[x, sign * y, z], [x, sign * y, z - 0.02]], side)
        assert np.abs(_palm(model, data, side, at) - [x, sign * y, z]).max() < 1e-6
        assert at[3] > ik.MIN_BEND + 0.1
        assert np.linalg.norm(_palm(model, data, side, below) - [x, sign * y, z - 0.02]) > 1e-3


def test_axes_take_across_from_one_path_and_height_from_the_other():
    a = Quintic(0.0, 0.2, np.zeros(3), np.zeros(3), np.zeros(3), np.array([0.1, 0.2, 0.3]), np.ones(3), np.zeros(3))
    b = Chain(Quintic(0.0, 0.1, np.zeros(3), np.zeros(3), np.zeros(3), np.array([1.0, 1.0, 1.0]), np.zeros(3),
                      np.zeros(3)),
              Quintic(0.1, 0.25, np.array([1.0, 1.0, 1.0]), np.zeros(3), np.zeros(3), np.array([2.0, 2.0, 0.5]),
                      np.zeros(3), G))
    both = Axes(a, b)
    assert (both.t0, both.t1) == (0.0, 0.25)
    ts = np.linspace(0.0, 0.25, 11)
    got = both.poly(ts)
    assert np.array_equal(got[:, :2], a.poly(ts)[:, :2]) and np.array_equal(got[:, 2], b.poly(ts)[:, 2])
    for t in ts:
        for order, (x, y) in enumerate(zip(both.state(t), zip(a.state(t), b.state(t)))):
            assert np.array_equal(x[:2], y[0][:2]) and x[2] == y[1][2]
            assert np.array_equal(both.at(t, order), x)


def test_a_capped_release_is_pushed_harder_from_the_bottom_both_phases_reach():
    dwell, down, up = 0.26, 3.8, 7.6          # a 4 caught, a 7 thrown (744)
    t_dec, z, push = juggle_hand._capped_scoop(dwell, 1.17, 1.35, down, up)
    assert z == pytest.approx(1.17 - 0.5 * down * t_dec)             # the fall, stopped steadily
    assert z + 0.5 * up * (dwell - t_dec) == pytest.approx(1.35)     # the push, steady up to the release
    assert push == pytest.approx(up / (dwell - t_dec)) and push > (down + up) / dwell
    # a release where one steady push ends: the steady push's own split
    t_steady, fall, rise = juggle_hand._scoop(dwell, np.array([0.0, 0.0, -down]), np.array([0.0, 0.0, up]))
    assert juggle_hand._capped_scoop(dwell, 1.17, 1.17 - fall + rise, down, up)[0] == pytest.approx(t_steady)


def test_a_long_wait_for_a_fast_ball_waits_at_the_catch_point_then_meets_it():
    """450's right hand, rising from its 4 with a beat to wait, meets the next 4 (falling faster than the
    hand matches, so not in full): at the catch point first, at rest, then the meet of MEET_LONG, instead
    of one quintic that climbs far above the catch to come down at the ball's speed."""
    t0, t_c = 0.35, 1.08
    p0, v0, a0 = np.array([0.34, -0.16, 1.30]), np.array([0.0, -0.2, 3.0]), np.array([0.0, 0.0, -15.0])
    point, vel = np.array([0.30, -0.32, 1.23]), np.array([0.0, 0.0, -3.7])
    path = juggle_hand.Hand._meet_path(t0, t_c, p0, v0, a0, point, vel, pass_=False, full=False)
    start = t_c - juggle_hand.MEET_LONG
    p, v, _ = path.state(start)
    assert p == pytest.approx(point) and v == pytest.approx(np.zeros(3), abs=1e-9)
    p, v, a = path.state(t_c - 1e-9)
    assert p == pytest.approx(point, abs=1e-6) and v == pytest.approx(vel, abs=1e-5)
    assert a == pytest.approx(G, abs=1e-3)
    ts = np.linspace(t0, t_c, 200)
    one = Quintic(t0, t_c, p0, v0, a0, point, vel, G)
    assert one.at(ts)[:, 2].max() > point[2] + 0.4            # the one quintic climbs into the ball's path
    assert path.at(ts)[:, 2].max() < one.at(ts)[:, 2].max() - 0.2


def test_scatter_draws_once_per_throw_within_its_bounds_and_nothing_at_zero():
    assert Scatter(np.random.default_rng(0), 0.0)(3) is None
    scatter = Scatter(np.random.default_rng(0), 1.0)
    draws = [scatter(k) for k in range(200)]
    assert scatter(199) is draws[199]                  # a beat asking again gets its own draw back
    aims = np.array([d[0] for d in draws])
    stretch = np.array([d[1] for d in draws])
    assert (aims[:, 2] == 0).all() and np.abs(aims[:, :2]).max() <= CLIP * AIM_SPREAD + 1e-12
    assert np.abs(stretch - 1).max() <= CLIP * TIME_SPREAD + 1e-12
    assert np.std(aims[:, :2]) > 0.5 * AIM_SPREAD     # a spread, not a constant
    again = Scatter(np.random.default_rng(0), 1.0)
    assert all(np.array_equal(again(k)[0], draws[k][0]) for k in range(200))
    assert len(scatter.drawn) <= 65                      # old beats are forgotten
