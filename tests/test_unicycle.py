"""The unicycle (figures 11 and 12): the model, the paper's controller riding to targets, input checks.

Each ride is simulated once per session (about half a second of wall time each) and judged from its trace
arrays with this file's own reading of the issue's thresholds.
"""
import math

import mujoco
import numpy as np
import pytest

from active_motion.controllers import sim
from active_motion.controllers.errors import InputError
from active_motion.controllers.tasks import unicycle, unicycle_control, unicycle_model

STEM_LIMIT = math.radians(20.0)
PULL_LIMIT = -1.0        # N: the pressing force may never be below this
HOLD_ERROR = 0.05        # m, over the last 3 s of a position command
SPEED_ERROR = 0.1        # m/s, mean after the first 5 s of a speed command

RIDES = {
    # name: (settings, [(mode, target, start s, end s)])
    "to 5 m": (dict(seconds=15, target_x=5.0), [("x", 5.0, 0, 15)]),
    "1 m/s": (dict(seconds=15, target_speed=1.0), [("v", 1.0, 0, 15)]),
    "schedule": (dict(schedule="x=3:8,v=-0.5:8"), [("x", 3.0, 0, 8), ("v", -0.5, 8, 16)]),
    "behind": (dict(seconds=15, target_x=-2.5), [("x", -2.5, 0, 15)]),
    "to 7.3 m": (dict(seconds=15, target_x=7.3), [("x", 7.3, 0, 15)]),
    "0.5 m/s": (dict(seconds=15, target_speed=0.5), [("v", 0.5, 0, 15)]),
    "-0.8 m/s": (dict(seconds=15, target_speed=-0.8), [("v", -0.8, 0, 15)]),
}


@pytest.fixture(scope="session")
def rides():
    return {name: sim.simulate(unicycle.scenario(unicycle.Settings(**kw))) for name, (kw, _) in RIDES.items()}


def joint_actuators(model):
    """Names of the joints that joint actuators drive (trntype compared as ints)."""
    joint_kinds = {int(mujoco.mjtTrn.mjTRN_JOINT), int(mujoco.mjtTrn.mjTRN_JOINTINPARENT)}
    return {model.joint(int(model.actuator_trnid[a, 0])).name for a in range(model.nu)
            if int(model.actuator_trntype[a]) in joint_kinds}


def test_wheel_axle_is_unactuated_and_no_actuator_reaches_the_wheel():
    scn = unicycle.scenario(unicycle.Settings(seconds=1.0))
    m = scn.model
    assert m.joint("wheel_axle").type == mujoco.mjtJoint.mjJNT_HINGE
    assert "wheel_axle" not in joint_actuators(m)
    assert all(int(t) == int(mujoco.mjtTrn.mjTRN_JOINT) for t in m.actuator_trntype)
    assert sorted(m.actuator(a).name for a in range(m.nu)) == ["hip_l", "hip_r", "knee_l", "knee_r", "seat_pivot"]
    wheel_dofs = {m.joint(n).id for n in ("wheel_axle", "hub_x", "hub_z", "stem")}
    assert not wheel_dofs & {int(m.actuator_trnid[a, 0]) for a in range(m.nu)}


def test_leg_torques_are_capped_at_the_riders_strength():
    m = unicycle.scenario(unicycle.Settings(seconds=1.0)).model
    for side in unicycle_model.SIDES:
        lo, hi = m.actuator_ctrlrange[m.actuator(f"knee_{side}").id]
        assert (lo, hi) == pytest.approx((-210.0, 112.0))
        assert m.actuator_ctrllimited[m.actuator(f"hip_{side}").id]


def test_rolling_without_slipping_uses_the_absolute_wheel_angle(rides):
    arrays = rides["to 5 m"].trace.arrays()
    m = rides["to 5 m"].scenario.model
    q = arrays["qpos"]
    theta = q[:, m.joint("stem").qposadr[0]] + q[:, m.joint("wheel_axle").qposadr[0]]
    rolled = unicycle_model.WHEEL_RADIUS * theta
    assert np.abs(arrays["sig_x"] - rolled).max() < 2e-3
    assert np.abs(arrays["sig_x"]).max() > 4.0


def _check_ride(arrays, stretches):
    t, x, xdot = arrays["t"], arrays["sig_x"], arrays["sig_xdot"]
    assert np.abs(arrays["sig_stem_angle"]).max() < STEM_LIMIT
    assert arrays["sig_pedal_force"][..., 1].min() >= PULL_LIMIT
    for mode, target, start, end in stretches:
        # a sample at a command's first instant comes before that control step: it belongs to the last
        first = t >= start if start == 0 else t > start + 1e-9
        inside = first & (t < end - 1e-9)
        if mode == "x":
            x0 = x[inside][0]
            tail = inside & (t >= t[inside][-1] - 3.0)
            assert np.abs(x[tail] - target).max() < HOLD_ERROR
            overshoot = max(0.0, np.max((x[inside] - target) * np.sign(target - x0)))
            assert overshoot <= 0.1 * max(abs(target - x0), 0.5)
            assert np.allclose(arrays["sig_x_desired"][inside], target)
            assert (arrays["sig_mode"][inside] == 0).all()
        else:
            late = inside & (t >= start + 5.0)
            assert np.mean(np.abs(xdot[late] - target)) < SPEED_ERROR
            assert np.isnan(arrays["sig_x_desired"][inside]).all()
            assert (arrays["sig_mode"][inside] == 1).all()


@pytest.mark.parametrize("name", list(RIDES))
def test_rides_meet_the_issues_thresholds(rides, name):
    _check_ride(rides[name].trace.arrays(), RIDES[name][1])


def test_the_schedule_switches_mode_once_through_the_state_machine(rides):
    result = rides["schedule"]
    changes = [e for e in result.events if e["kind"] == "state"]
    assert [(e["from"], e["to"]) for e in changes] == [("position", "velocity")]
    assert changes[0]["t"] == pytest.approx(8.0)
    assert result.meta["states"] == {"mode": ["position", "velocity"]}
    assert result.meta["params"]["schedule"] == "x=3:8,v=-0.5:8" and result.scenario.seconds == 16.0


def test_pedals_are_only_pushed_and_the_trace_reads_the_springs(rides):
    forces = rides["to 7.3 m"].trace.arrays()["sig_pedal_force"]
    assert forces.shape[1:] == (2, 2)
    assert forces[..., 1].min() >= PULL_LIMIT
    assert np.median(forces[..., 1]) > 100.0     # the preload keeps both feet pressing


def test_pedal_force_equals_the_contact_constraints_forces():
    """The sensor reading is the cradle contacts' own force (mj_contactForce), in the lower leg's frame."""
    scn = unicycle.scenario(unicycle.Settings(seconds=2.0, target_speed=1.0))
    runner, m, d = sim.Runner(scn), scn.model, scn.data
    feet = {m.geom(f"cradle_{s}{k}").id: i for i, s in enumerate(unicycle_model.SIDES) for k in (0, 1)}
    checked = 0
    while not runner.done:
        runner.advance(20)
        mujoco.mj_forward(m, d)        # contacts, sensors and frames of one and the same state
        total = np.zeros((2, 3))
        for i in range(d.ncon):
            con, f = d.contact[i], np.zeros(6)
            mujoco.mj_contactForce(m, d, i, f)
            on_geom2 = con.frame.reshape(3, 3).T @ f[:3]      # geom 1 pushes geom 2 along the normal
            if con.geom[1] in feet:
                total[feet[con.geom[1]]] += on_geom2
            elif con.geom[0] in feet:
                total[feet[con.geom[0]]] -= on_geom2
        for side, name in enumerate(unicycle_model.SIDES):
            r = d.xmat[m.body(f"shank_{name}").id].reshape(3, 3)
            local = r.T @ total[side]
            sensed = -d.sensordata[scn.controller.sensors].reshape(2, 2)[side]   # what the trace records
            assert sensed == pytest.approx(local[[0, 2]], abs=1e-6)
            assert local[2] > 0.0
        checked += 1
    assert checked > 10


def test_planned_pedal_forces_press_and_stay_inside_the_grip():
    c = unicycle_control
    arms = [(0.15, 0.0), (0.0, -0.15), (-0.12, 0.09), (0.1, 0.1), (-0.06, -0.137)]
    for arm_a, arm_b in arms:
        for along0 in (0.0, 150.0, 400.0):
            for across0 in (-500.0, -60.0, 0.0, 90.0, 700.0):
                along, across, made, short = c.pedal_force(along0, across0, arm_a, arm_b)
                assert along >= c.PRESS_MIN - 1e-9 and abs(across) <= c.GRIP * along + 1e-9
                wanted = along0 * arm_a + across0 * arm_b
                assert along * arm_a + across * arm_b + short == pytest.approx(wanted, abs=1e-9)
                assert made == (short == 0.0)


def test_leg_torques_are_the_jacobian_transpose():
    """tau = J^T F: the hip and knee torques do the same work as F on the foot, for any small motion."""
    scn = unicycle.scenario(unicycle.Settings(seconds=1.0))
    m, d, ctrl = scn.model, scn.data, scn.controller
    leg = ctrl.legs[0]
    no_mass = (0.0, 0.0)
    fx, fz = 40.0, -150.0
    hip, knee = unicycle_control.leg_torques(no_mass, fx, fz, ctrl._frames(leg))
    jac = np.zeros((3, m.nv))
    mujoco.mj_jacSite(m, d, jac, None, m.site("sole_l").id)
    dofs = [m.joint("hip_l").dofadr[0], m.joint("knee_l").dofadr[0]]
    expected = jac[[0, 2]][:, dofs].T @ np.array([fx, fz])
    assert (hip, knee) == pytest.approx(tuple(expected), rel=1e-6, abs=1e-6)


def test_hub_drive_puts_a_motor_at_the_wheel_and_rides():
    result = sim.simulate(unicycle.scenario(unicycle.Settings(seconds=6.0, target_x=2.0, drive="hub")))
    m = result.scenario.model
    assert "wheel_axle" in joint_actuators(m) and m.actuator("hub_motor").id >= 0
    arrays = result.trace.arrays()
    assert np.abs(arrays["sig_stem_angle"]).max() < STEM_LIMIT
    assert abs(arrays["sig_x"][-1] - 2.0) < 0.1
    assert np.abs(arrays["act_force"][:, m.actuator("hub_motor").id]).max() > 1.0
    assert not arrays["sig_pedal_force"].any()


def test_defaults_ride_to_five_metres_in_fifteen_seconds():
    s = unicycle.Settings().resolved()
    assert (s.seconds, s.target_x, s.target_speed, s.schedule, s.drive) == (15.0, 5.0, None, None, "legs")
    assert unicycle.parse_schedule("x=3:8, v=-0.5:8") == [("x", 3.0, 8.0), ("v", -0.5, 8.0)]


@pytest.mark.parametrize("kw, option", [
    (dict(target_x=5.0, target_speed=1.0), "--target-speed"),
    (dict(target_x=5.0, schedule="v=1:5"), "--schedule"),
    (dict(target_speed=3.5), "--target-speed"),
    (dict(target_speed=-4.0), "--target-speed"),
    (dict(target_speed=float("nan")), "--target-speed"),
    (dict(target_x=float("inf")), "--target-x"),
    (dict(schedule="x=3"), "--schedule"),
    (dict(schedule="x:3,v=1:2"), "--schedule"),
    (dict(schedule="y=3:8"), "--schedule"),
    (dict(schedule="x=3:0"), "--schedule"),
    (dict(schedule="x=3:8,,v=1:2"), "--schedule"),
    (dict(schedule="v=abc:2"), "--schedule"),
    (dict(schedule="v=5:2"), "--schedule"),
    (dict(schedule=""), "--schedule"),
    (dict(max_speed=0.0), "--max-speed"),
    (dict(max_speed=-1.0), "--max-speed"),
    (dict(max_speed=10.0), "--max-speed"),
    (dict(max_speed=float("nan")), "--max-speed"),
    (dict(drive="motor"), "--drive"),
    (dict(height=3.0), "--height"),
    (dict(mass=5.0), "--mass"),
    (dict(seconds=-1.0), "--seconds"),
])
def test_bad_input_is_refused(kw, option):
    with pytest.raises(InputError) as err:
        unicycle.scenario(unicycle.Settings(**kw))
    assert err.value.option == option


def test_cli_refuses_bad_input_with_exit_2_and_writes_nothing(tmp_path):
    from conftest import run_cli

    trace = tmp_path / "u.npz"
    done = run_cli("bake", "unicycle", "--target-x", "5", "--target-speed", "1", "--trace", trace)
    assert done.returncode == 2 and "error:" in done.stderr and "--target-speed" in done.stderr
    assert not trace.exists()
