"""The seesaw (issue 4): the model, the riders' machines, steady bouncing set by the knee extension, input."""
import json
import math

import mujoco
import numpy as np
import pytest

from active_motion.controllers import sim
from active_motion.controllers.errors import InputError
from active_motion.controllers.tasks import seesaw, seesaw_model

SECONDS = 60.0
SETTLE = 10.0                  # s: the bounce is judged after it has settled
BAND = math.radians(1.0)       # a half-cycle starts when the plank leaves this band on the other side
EXTENSIONS = (0.25, 0.5, 0.9)
ORDER = ("flight", "compression", "extension")
SLIP = 0.002                   # m: a planted sole may slide this much beyond its rolling


def run(**settings):
    """The trace arrays of a 60 s seesaw run (defaults for what is not given)."""
    return sim.simulate(seesaw.scenario(seesaw.Settings(seconds=SECONDS, **settings))).trace.arrays()


@pytest.fixture(scope="module")
def by_extension():
    return {e: run(extension=e) for e in EXTENSIONS}


def half_cycle_peaks(t, angle):
    """|peak| of each whole half-cycle after SETTLE; a half-cycle runs from one band crossing to the next."""
    t, angle = t[t >= SETTLE], angle[t >= SETTLE]
    side = np.where(angle > BAND, 1, np.where(angle < -BAND, -1, 0))
    starts, last = [], 0
    for k in np.flatnonzero(side):
        if side[k] != last:
            starts.append(k)
            last = side[k]
    return np.array([np.abs(angle[a:b]).max() for a, b in zip(starts[:-1], starts[1:])])


def touchdowns(t, contact):
    """The riders (0 left, 1 right) in the order their feet touched down after SETTLE."""
    c = contact > 0.5
    seq = [(t[k], side) for side in (0, 1) for k in np.flatnonzero(~c[:-1, side] & c[1:, side]) + 1 if t[k] >= SETTLE]
    return [side for _, side in sorted(seq)]


def bounce(a):
    """(half-cycles, median peak rad, spread, fraction of touchdowns that alternate, touchdowns)."""
    peaks = half_cycle_peaks(a["t"], a["sig_plank_angle"])
    med = float(np.median(peaks))
    spread = float((np.percentile(peaks, 95) - np.percentile(peaks, 5)) / med)
    seq = touchdowns(a["t"], a["sig_contact"])
    alternate = float(np.mean([x != y for x, y in zip(seq, seq[1:])]))
    return len(peaks), med, spread, alternate, len(seq)


def assert_steady(a):
    n, med, spread, alternate, touches = bounce(a)
    assert n >= 10, f"{n} half-cycles after {SETTLE} s"
    assert med >= math.radians(5), f"median peak {math.degrees(med):.1f} deg"
    assert spread <= 0.3, f"peak spread {spread:.0%}"
    assert touches >= 10 and alternate >= 0.95, f"{touches} touchdowns, {alternate:.0%} alternate"


def state_changes(states):
    """The state indices a machine went through, one entry per change."""
    return [int(states[0])] + [int(states[k]) for k in np.flatnonzero(np.diff(states)) + 1]


def assert_figure_7_order(a):
    for machine in ("rider_left", "rider_right"):
        seq = state_changes(a[f"state_{machine}"])
        steps = {(ORDER[x], ORDER[y]) for x, y in zip(seq, seq[1:])}
        assert steps <= {("flight", "compression"), ("compression", "extension"), ("extension", "flight")}, steps
        assert len(seq) > 30, f"{machine} changed state only {len(seq) - 1} times"


def test_model_compiles_with_an_unactuated_plank_pivot():
    scn = seesaw.scenario(seesaw.Settings(seconds=1.0))
    m = scn.model
    pivot = m.joint("plank_pivot")
    assert m.jnt_type[pivot.id] == mujoco.mjtJoint.mjJNT_HINGE
    assert abs(m.jnt_axis[pivot.id] @ [0, 1, 0]) == pytest.approx(1.0)
    assert m.body(m.jnt_bodyid[pivot.id]).name == "plank"
    acted = {m.actuator_trnid[i, 0] for i in range(m.nu)}
    assert pivot.id not in acted
    names = [m.body(i).name for i in range(1, m.nbody)]
    assert len(names) == len(set(names))
    rig = scn.rig
    assert set(rig.characters) == {"Seesaw Rider L", "Seesaw Rider R"}
    assert all(b.startswith("L_") for b in rig.characters["Seesaw Rider L"])
    assert all(b.startswith("R_") for b in rig.characters["Seesaw Rider R"])
    assert "plank" in rig.props
    for prefix in ("L", "R"):
        for joint in ("hip", "knee", "ankle"):
            assert m.actuator(f"{prefix}_{joint}").trnid[0] == m.joint(f"{prefix}_{joint}").id


def test_pivot_height_and_plank_length_follow_the_sheet():
    scn = seesaw.scenario(seesaw.Settings(seconds=1.0))
    assert scn.model.body("plank").pos[2] == pytest.approx(seesaw_model.PIVOT_HEIGHT)
    assert 2 * seesaw_model.PLANK_HALF[0] == pytest.approx(3.05)


@pytest.mark.parametrize("extension", EXTENSIONS)
def test_bounces_steadily(by_extension, extension):
    assert_steady(by_extension[extension])


@pytest.mark.parametrize("extension", EXTENSIONS)
def test_each_rider_follows_flight_compression_extension(by_extension, extension):
    assert_figure_7_order(by_extension[extension])


def test_knee_extension_sets_the_height(by_extension):
    low, mid, high = (bounce(by_extension[e])[1] for e in EXTENSIONS)
    assert low < mid < high
    assert high >= 1.3 * low, f"{[round(math.degrees(x), 1) for x in (low, mid, high)]} deg"


def test_contact_signal_is_the_machine_on_the_ground(by_extension):
    """The foot is on the ground in compression and extension, off it in flight (all but a few samples)."""
    a = by_extension[0.5]
    for side, machine in enumerate(("rider_left", "rider_right")):
        stance = a[f"state_{machine}"] != ORDER.index("flight")
        agree = np.mean(stance == (a["sig_contact"][:, side] > 0.5))
        assert agree >= 0.97, f"{machine}: contact and state agree on {agree:.1%} of samples"


def rotate(q, v):
    """Vector `v` turned by the unit quaternions `q` (N, 4), MuJoCo's (w, x, y, z)."""
    w, u = q[:, :1], q[:, 1:]
    t = 2 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def stances(contact):
    """(first, end) sample of each run of contact."""
    edges = np.flatnonzero(np.diff(np.r_[0, contact.astype(int), 0]))
    return list(zip(edges[::2], edges[1::2]))


def test_a_planted_sole_stays_where_it_touched_down(by_extension):
    """The tangential springs hold the touchdown point: the sole moves no more than its sphere rolls."""
    a = by_extension[0.9]
    m = seesaw.scenario(seesaw.Settings(seconds=1.0)).model
    for side, prefix in enumerate(("L", "R")):
        foot, sole = m.body(f"{prefix}_foot").id, m.geom(f"{prefix}_sole")
        centre = a["xpos"][:, foot] + rotate(a["xquat"][:, foot], sole.pos)
        toe = rotate(a["xquat"][:, foot], np.array([1.0, 0.0, 0.0]))
        pitch = np.unwrap(np.arctan2(toe[:, 2], np.abs(toe[:, 0])))
        for first, end in stances(a["sig_contact"][:, side] > 0.5)[1:-1]:
            slip = np.ptp(centre[first:end, 0])
            rolling = sole.size[0] * np.ptp(pitch[first:end])
            assert slip <= rolling + SLIP, f"{prefix} at {a['t'][first]:.2f}s: {slip * 1000:.1f} mm"


def test_riders_pushing_differently_bounce_steadily():
    a = run(extension_left=0.3, extension_right=0.8)
    assert_steady(a)
    assert_figure_7_order(a)


def test_riders_of_different_sizes_bounce_steadily():
    a = run(height_left=1.15, mass_left=21.0, height_right=1.40, mass_right=33.0)
    assert_steady(a)
    assert_figure_7_order(a)


def test_a_heavier_rider_sits_nearer_the_pivot():
    scn = seesaw.scenario(seesaw.Settings(seconds=1.0, height_right=1.40, mass_right=33.0))
    left, right = (abs(scn.model.body(f"{p}_pelvis").pos[0]) for p in ("L", "R"))
    assert right < left == pytest.approx(seesaw_model.SEAT)


def test_params_record_every_resolved_setting():
    scn = seesaw.scenario(seesaw.Settings(seconds=2.0, extension=0.4, extension_right=0.7))
    meta = sim.Runner(scn).run().meta
    assert meta["params"] == {"seconds": 2.0, "extension": 0.4, "extension_left": 0.4, "extension_right": 0.7,
                              "height_left": 1.28, "mass_left": 25.8, "height_right": 1.28, "mass_right": 25.8,
                              "variation": 0.0}
    assert meta["states"] == {"rider_left": list(ORDER), "rider_right": list(ORDER)}
    json.dumps(meta)


@pytest.mark.parametrize("bad, option", [
    ({"extension": 1.5}, "--extension"),
    ({"extension": -0.1}, "--extension"),
    ({"extension": float("nan")}, "--extension"),
    ({"extension_left": 2.0}, "--extension-left"),
    ({"extension_right": -1.0}, "--extension-right"),
    ({"height_left": 3.0}, "--height-left"),
    ({"height_right": 0.5}, "--height-right"),
    ({"mass_left": 5.0}, "--mass-left"),
    ({"mass_right": 400.0}, "--mass-right"),
    ({"height_right": 1.0, "mass_right": 100.0}, "--mass-right"),
    ({"seconds": 0.0}, "--seconds"),
    ({"seconds": -1.0}, "--seconds"),
    ({"seconds": 4000.0}, "--seconds"),
])
def test_bad_input_is_refused(bad, option):
    with pytest.raises(InputError) as e:
        seesaw.scenario(seesaw.Settings(**{"seconds": 1.0, **bad}))
    assert e.value.option == option


def test_riders_that_cannot_balance_are_refused():
    with pytest.raises(InputError) as e:
        seesaw.scenario(seesaw.Settings(seconds=1.0, height_left=1.1, mass_left=20.0, height_right=1.8,
                                        mass_right=100.0))
    assert e.value.option == "--mass-right"


def test_same_seed_same_trace():
    scenario = lambda: seesaw.scenario(seesaw.Settings(seconds=5.0, seed=3, extension=0.6))
    first, second = (sim.simulate(scenario()).trace.arrays() for _ in range(2))
    for key in first:
        assert np.array_equal(first[key], second[key]), key


def test_variation_makes_bounces_differ_but_stay_steady():
    """The paper's discussion: perfectly repeated motion looks robot-like; seeded variation of each push."""
    plain = sim.simulate(seesaw.scenario(seesaw.Settings(seconds=30.0))).trace.arrays()
    varied = sim.simulate(seesaw.scenario(seesaw.Settings(seconds=30.0, variation=1.0, seed=5))).trace.arrays()
    assert not np.array_equal(plain["sig_plank_angle"], varied["sig_plank_angle"])
    late = varied["t"] > 10
    assert np.abs(varied["sig_plank_angle"][late]).max() > np.radians(5)
    again = sim.simulate(seesaw.scenario(seesaw.Settings(seconds=30.0, variation=1.0, seed=5))).trace.arrays()
    assert np.array_equal(varied["sig_plank_angle"], again["sig_plank_angle"])
