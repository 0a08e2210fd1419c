"""The bpy-free core: models compile and step, gains, state machines, the runner, determinism."""
import math

import mujoco
import numpy as np
import pytest

from active_motion.controllers import bodies, fsm, limits, servo, sim, tasks
from active_motion.controllers.errors import InputError, SimulationError


def test_gains_follow_the_natural_frequency_rule():
    kp, kv = servo.gains(0.5, 10.0, 0.7)
    assert kp == pytest.approx(0.5 * 100.0)
    assert kv == pytest.approx(2 * 0.7 * math.sqrt(kp * 0.5))
    with pytest.raises(ValueError):
        servo.gains(0.0, 10.0)


def test_swing_actuators_carry_the_derived_gains():
    from active_motion.controllers.build import chain_inertia
    from active_motion.controllers.tasks import swing_model

    child = bodies.child()
    spec, _, g = swing_model.build(child)
    model = spec.compile()
    knee = child["shank"].scaled(2), child["foot"].scaled(2)
    kp, kv = servo.gains(chain_inertia(knee), *swing_model.SERVOS["knee"][1:])
    a = model.actuator("knee").id
    assert model.actuator_gainprm[a, 0] == pytest.approx(kp)
    assert model.actuator_biasprm[a, 1:3] == pytest.approx([-kp, -kv])
    assert g["knee"].kp == pytest.approx(kp)


def test_body_segments_from_the_tables():
    adult = bodies.adult(1.75, 75.0)
    assert adult["thigh"].mass == pytest.approx(7.5)
    assert adult["thigh"].length == pytest.approx(0.245 * 1.75)
    assert adult["thigh"].inertia_com == pytest.approx(7.5 * (0.323 * 0.245 * 1.75) ** 2)
    assert sum(s.mass for s in adult.segments.values()) + 5 * 0.0 == pytest.approx(
        75 * (0.081 + 0.497 + 0.028 + 0.016 + 0.006 + 0.1 + 0.0465 + 0.0145))
    child = bodies.child()
    assert child["head"].mass == pytest.approx(0.155 * 25.8)
    assert child.height == 1.28 and child.child


def test_child_strength_is_a_fraction_of_the_adult():
    child, adult = bodies.child(), bodies.adult()
    ratio = limits.strength("knee", child)[1] / limits.strength("knee", adult)[1]
    assert 0.2 <= ratio <= 0.3


@pytest.mark.parametrize("task", tasks.available())
def test_every_model_compiles_and_steps_without_warnings(task):
    module = tasks.load(task)
    scn = module.scenario(module.Settings(seconds=1.0))
    result = sim.simulate(scn, trace_rate=100)
    arrays = result.trace.arrays()
    assert all(np.isfinite(v).all() for v in arrays.values() if v.dtype.kind == "f")
    assert sum(scn.data.warning[w].number for w in sim.WARNINGS) == 0
    assert len(arrays["t"]) == 101


@pytest.mark.parametrize("task", tasks.available())
def test_same_seed_same_trace_bit_for_bit(task, tmp_path):
    from active_motion.controllers.trace import trace_arrays, write_npz

    module = tasks.load(task)
    paths = []
    for i in range(2):
        result = sim.simulate(module.scenario(module.Settings(seconds=2.0, seed=7)))
        paths.append(tmp_path / f"{i}.npz")
        write_npz(paths[-1], trace_arrays(result))
    assert paths[0].read_bytes() == paths[1].read_bytes()


def test_control_step_must_be_a_multiple_of_the_physics_step():
    from active_motion.controllers.tasks import swing

    scn = swing.scenario(swing.Settings(seconds=1.0))
    scn.control_dt = 0.0105
    with pytest.raises(InputError, match="multiple of the physics step"):
        sim.Runner(scn)


def test_trace_rate_must_divide_the_physics_rate():
    from active_motion.controllers.tasks import swing

    scn = swing.scenario(swing.Settings(seconds=1.0))
    with pytest.raises(InputError, match="--trace-rate"):
        sim.Runner(scn, trace_rate=300)


def test_a_diverging_simulation_is_an_error():
    from active_motion.controllers.tasks import swing

    scn = swing.scenario(swing.Settings(seconds=1.0))
    scn.data.qvel[:] = 1e12
    with pytest.raises(SimulationError):
        sim.simulate(scn)


def test_machine_takes_the_first_true_transition_and_records_it():
    m = fsm.Machine("m", [fsm.State("a"), fsm.State("b"), fsm.State("c")],
                    [fsm.Transition("a", "b", lambda o: o > 1), fsm.Transition("b", "c", lambda o: o > 2)], "a")
    assert m.step(0, 0.0) is None and m.current == "a"
    assert m.step(5, 0.1).name == "b"
    assert m.step(5, 0.2).name == "c"
    assert m.changes == [(0.1, "a", "b"), (0.2, "b", "c")]
    with pytest.raises(ValueError):
        fsm.Machine("bad", [fsm.State("a")], [fsm.Transition("a", "z", lambda o: True)], "a")


def test_frames_blend_between_physics_steps():
    from active_motion.controllers.tasks import swing

    scn = swing.scenario(swing.Settings(seconds=1.0))
    frames = [0.0, 0.0125, 1 / 24, 0.5]
    result = sim.Runner(scn, 200, frames).run()
    fine = sim.Runner(swing.scenario(swing.Settings(seconds=1.0)), 1000).run().trace.arrays()
    for i, t in enumerate(frames):
        k = int(t / 0.001)
        w = t / 0.001 - k
        want = (1 - w) * fine["xpos"][k] + w * fine["xpos"][min(k + 1, len(fine["t"]) - 1)]
        assert np.abs(result.frames.xpos[i] - want).max() < 1e-9


def test_xpos_recomputes_from_qpos():
    from active_motion.controllers.tasks import swing

    scn = swing.scenario(swing.Settings(seconds=2.0))
    arrays = sim.simulate(scn).trace.arrays()
    data = mujoco.MjData(scn.model)
    for i in (0, 100, len(arrays["t"]) - 1):
        data.qpos[:] = arrays["qpos"][i]
        mujoco.mj_kinematics(scn.model, data)
        assert np.abs(data.xpos - arrays["xpos"][i]).max() < 1e-9
