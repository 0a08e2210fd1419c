"""The swing: figure 5's behaviour, the figure 4 machine, limits of the body."""
import numpy as np
import pytest

from active_motion.controllers import bodies, limits
from active_motion.controllers.errors import InputError
from active_motion.controllers.sim import simulate
from active_motion.controllers.tasks import swing


def peaks(t, x, band=np.radians(1.0)):
    """(time, |peak|) per half-cycle, a half-cycle starting when x crosses the band on the other side."""
    side, starts = 0, []
    for k, v in enumerate(x):
        s = 1 if v > band else (-1 if v < -band else 0)
        if s and s != side:
            side, starts = s, starts + [k]
    return [(t[a + np.argmax(np.abs(x[a:b]))], np.abs(x[a:b]).max()) for a, b in zip(starts, starts[1:])]


def test_pumping_grows_coasting_does_not(swing_40s):
    a = swing_40s.trace.arrays()
    p = peaks(a["t"], a["sig_swing_angle"])
    first = [v for t, v in p if t <= 20]
    coast = [v for t, v in p if 20 < t <= 30]
    assert max(first[-2:]) >= np.radians(25)
    gains = [first[k] - first[k - 2] for k in range(2, len(first))]
    assert np.mean(np.array(gains) > 0) >= 0.8
    same_side = [coast[k] - coast[k - 2] for k in range(2, len(coast))]
    assert max(same_side) <= np.radians(0.5)
    assert coast[-1] >= 0.6 * first[-1]


def test_knee_follows_its_set_point(swing_40s):
    a = swing_40s.trace.arrays()
    pump = a["sig_command"] > 0.5
    assert np.corrcoef(a["sig_knee"][pump], a["sig_knee_desired"][pump])[0, 1] >= 0.8


def test_pump_states_cycle_in_the_order_of_figure_4(swing_40s):
    events = [e for e in swing_40s.events if e["kind"] == "state"]
    order = ["behind_forward", "ahead_forward", "ahead_backward", "behind_backward"]
    for e in events:
        if e["from"] in order and e["to"] in order:
            assert order.index(e["to"]) == (order.index(e["from"]) + 1) % 4
    assert {"coast"} <= {e["to"] for e in events}


def test_joints_stay_in_range_and_torques_in_strength(swing_40s):
    scn = swing_40s.scenario
    m, a = scn.model, swing_40s.trace.arrays()
    for j in range(m.njnt):
        if m.jnt_limited[j]:
            q = a["qpos"][:, m.jnt_qposadr[j]]
            lo, hi = m.jnt_range[j]
            assert q.min() >= lo - np.radians(3) and q.max() <= hi + np.radians(3), m.joint(j).name
    lo, hi = m.actuator_forcerange[:, 0], m.actuator_forcerange[:, 1]
    assert (a["act_force"] >= lo - 1e-9).all() and (a["act_force"] <= hi + 1e-9).all()
    strongest = max(max(limits.strength(j, bodies.child(), 2)) for j in ("hip", "knee", "shoulder", "waist"))
    assert np.abs(m.actuator_forcerange).max() <= strongest + 1e-9


def test_swing_pivot_is_passive(swing_40s):
    m = swing_40s.scenario.model
    driven = {m.actuator(i).trnid[0] for i in range(m.nu)}
    for name in ("swing_pivot", "rope_pivot", "seat_pivot"):
        assert m.joint(name).id not in driven


@pytest.mark.parametrize("bad", [dict(schedule="jump:10"), dict(schedule="pump:-1"), dict(schedule="pump"),
                                 dict(start_angle=85.0), dict(seconds=0.0), dict(seconds=float("nan")),
                                 dict(height=3.0), dict(variation=2.0)])
def test_bad_settings_are_refused(bad):
    with pytest.raises(InputError):
        swing.Settings(**bad).resolved()


@pytest.mark.parametrize("start", [5.0, -10.0])
def test_other_start_angles_pump_too(start):
    result = simulate(swing.scenario(swing.Settings(schedule="pump:20", start_angle=start)))
    a = result.trace.arrays()
    p = peaks(a["t"], a["sig_swing_angle"])
    assert max(v for _, v in p[-2:]) >= max(np.radians(25), 2 * np.radians(abs(start)))


def test_other_bodies_pump_too():
    """The paper's discussion: an adult pumps differently from the child; the same controller still pumps."""
    result = simulate(swing.scenario(swing.Settings(schedule="pump:20", height=1.75, mass=70.0)))
    a = result.trace.arrays()
    p = peaks(a["t"], a["sig_swing_angle"])
    assert max(v for _, v in p[-2:]) >= np.radians(25)


@pytest.mark.parametrize("height,mass", [(0.95, 14.0), (2.0, 90.0)])
def test_small_and_tall_bodies_hold_the_rope(height, mass):
    scn = swing.scenario(swing.Settings(seconds=1.0, height=height, mass=mass))
    assert np.linalg.norm(scn.data.site("palm").xpos - scn.data.site("rope_grip").xpos) < 1e-3
