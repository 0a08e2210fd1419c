"""`make bench`: speed measured side by side in one run, results written to bench/results.json.

- each task's controller + recording (the juggler's cascade, shower and fountain each) against raw `mj_step` on
  the same model and timestep, with zero control from the task's first state and replaying the controls it chose;
- the bake's keyframe writing against per-key `keyframe_insert`, Blender's `nla.bake` and raw `foreach_set`;
- "Simulate Swing", operator call to keyed action, for a 40 s clip at 24 fps.
"""
import copy
import json
import os
import platform
import sys
import time

import mujoco
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def best_of(fn, repeat=3):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def interleaved(fns, repeat=5):
    """The best time of each function over `repeat` rounds that run them in turn, so a change in the
    shared machine's speed during the bench weighs on every side of a ratio alike. A function that
    returns a number has timed itself (to leave its setup out)."""
    best = [np.inf] * len(fns)
    for _ in range(repeat):
        for i, fn in enumerate(fns):
            t0 = time.perf_counter()
            own = fn()
            best[i] = min(best[i], own if own is not None else time.perf_counter() - t0)
    return best


#: the runs timed: each task at its defaults, and the juggler's three named patterns (the cascade is its default)
RUNS = [("swing", {}), ("seesaw", {}), ("juggle", {"pattern": "cascade"}), ("juggle", {"pattern": "shower"}),
        ("juggle", {"pattern": "fountain"}), ("unicycle", {})]


def task_ratio(task, seconds, **options):
    """The controlled run against two raw `mj_step` loops on the same model and timestep.

    - `ratio`: raw steps with zero control from the task's first state (the state the controlled run starts
      from, not the model's default pose: the juggler's balls start in its hands, and there the contacts
      make each step about twice as dear as with the balls parked in the air);
    - `ratio_same_motion`: raw steps replaying the controls the controller chose, so MuJoCo does the same
      work (the same contacts and solver iterations) and the difference is only what Python adds.
    """
    from active_motion.controllers import sim, tasks

    module = tasks.load(task)
    settings = module.Settings(seconds=seconds, **options)
    raw_model = module.scenario(settings).model
    steps = int(round(seconds / raw_model.opt.timestep))

    def controlled():
        scn = module.scenario(settings)   # built outside the clock: the model compile (and the juggler's
        # rehearsal of its tempo, juggle_rehearsal) is not the controller's per-step cost
        t0 = time.perf_counter()
        sim.Runner(scn, 200.0).run()
        return time.perf_counter() - t0

    m = copy.deepcopy(raw_model)
    start = module.scenario(settings).data

    def raw():
        d = copy.deepcopy(start)
        d.ctrl[:] = 0.0
        for _ in range(steps):
            mujoco.mj_step(m, d)

    replay = same_motion(module, settings)
    t_ctrl, t_raw, t_same = interleaved([controlled, raw, replay])
    return {"task": task, **options, "sim_seconds": seconds, "steps": steps, "raw_mj_step_s": t_raw,
            "raw_same_motion_s": t_same, "controlled_s": t_ctrl, "ratio": t_raw / t_ctrl,
            "ratio_same_motion": t_same / t_ctrl, "real_time_factor": seconds / t_ctrl,
            "steps_per_s": steps / t_ctrl}


def same_motion(module, settings):
    """A function stepping raw `mj_step` through the controls one controlled run chose, one step a call."""
    from active_motion.controllers import sim

    scn = module.scenario(settings)
    chosen, control = [], scn.controller.control

    def recording(t):
        control(t)
        chosen.append(scn.data.ctrl.copy())

    scn.controller.control = recording
    sim.Runner(scn, 200.0).run()
    m = copy.deepcopy(scn.model)
    k = int(round(scn.control_dt / m.opt.timestep))
    start = module.scenario(settings).data

    def replay():
        d = copy.deepcopy(start)
        for ctrl in chosen:
            d.ctrl[:] = ctrl
            for _ in range(k):
                mujoco.mj_step(m, d)
    return replay


def bake_rates():
    import bpy

    from active_motion.addon import bake, keyframes
    from active_motion.controllers import sim
    from active_motion.controllers.tasks import swing

    seconds, fps = 40.0, 24.0
    frames = [f / fps for f in range(int(seconds * fps) + 1)]
    result = sim.Runner(swing.scenario(swing.Settings(seconds=seconds)), 200.0, frames).run()
    bpy.ops.wm.read_factory_settings(use_empty=True)
    made = bake.bake_result(result, fps)
    arm = made["Swing Child"]
    n_frames = result.frames.count
    n_keys = n_frames * 7 * (len(arm.pose.bones) + 3)  # bones and props, location + quaternion

    whole = best_of(lambda: bake.bake_result(result, fps), repeat=2)
    made = bake.bake_result(result, fps)  # each bake replaces the last one's objects
    arm = made["Swing Child"]
    plan = bake.Plan(result, 1)
    ours = best_of(lambda: bake.write_actions(made, plan), repeat=3)
    # raw foreach_set: the same number of curves and keys, no pose arithmetic
    def raw():
        ob = bpy.data.objects.new("raw", None)
        bpy.context.scene.collection.objects.link(ob)
        add = keyframes.new_action(ob, "raw")
        values = np.zeros(n_frames)
        xs = np.arange(n_frames, dtype=float)
        for i in range(n_keys // n_frames):
            keyframes.write_curve(add, f'["c{i}"]', 0, "raw", xs, values)
        bpy.data.objects.remove(ob)
    raw_t = best_of(raw, repeat=2)
    # per-key keyframe_insert on the same rig, timed on a slice of the frames
    sample = 48
    def per_key():
        for f in range(1, sample + 1):
            for pb in arm.pose.bones:
                pb.keyframe_insert("location", frame=f)
                pb.keyframe_insert("rotation_quaternion", frame=f)
    per_key_t = best_of(per_key, repeat=1) * n_frames / sample * (len(arm.pose.bones) + 3) / len(arm.pose.bones)
    # Blender's own bake (visual keying of the pose), on a slice of the frames
    bpy.context.view_layer.objects.active = arm
    arm.select_set(True)
    bpy.ops.object.mode_set(mode="POSE")
    bpy.ops.pose.select_all(action="SELECT")
    t0 = time.perf_counter()
    bpy.ops.nla.bake(frame_start=1, frame_end=sample, only_selected=True, visual_keying=True,
                     bake_types={"POSE"})
    nla_t = (time.perf_counter() - t0) * n_frames / sample * (len(arm.pose.bones) + 3) / len(arm.pose.bones)
    bpy.ops.object.mode_set(mode="OBJECT")
    return {"keys": n_keys, "whole_bake_s": whole, "ours_s": ours, "keys_per_s": n_keys / ours,
            "vs_keyframe_insert": per_key_t / ours, "vs_nla_bake": nla_t / ours,
            "vs_raw_foreach_set": raw_t / ours}


def click_to_keys():
    import bpy

    import active_motion

    bpy.ops.wm.read_factory_settings(use_empty=True)
    active_motion.register()
    try:
        s = bpy.context.scene.active_motion.swing
        s.seconds, s.fps = 40.0, 24.0
        t = best_of(lambda: bpy.ops.active_motion.simulate_swing(), repeat=2)
    finally:
        active_motion.unregister()
    return {"clip_s": 40.0, "fps": 24.0, "wall_s": t, "fraction_of_clip": t / 40.0}


def main():
    from active_motion.controllers import tasks

    out = {"machine": platform.platform(), "python": sys.version.split()[0], "mujoco": mujoco.__version__,
           "when": time.strftime("%Y-%m-%d %H:%M:%S"), "tasks": []}
    assert sorted({task for task, _ in RUNS}) == sorted(tasks.available()), "a task is missing from RUNS"
    for task, options in RUNS:
        r = task_ratio(task, 20.0, **options)
        out["tasks"].append(r)
        name = " ".join([task, *options.values()])
        print(f"{name}: ratio {r['ratio']:.2f} to raw mj_step with zero control, {r['ratio_same_motion']:.2f} to raw "
              f"mj_step replaying the same controls; {r['real_time_factor']:.0f}x real time", flush=True)
    b = bake_rates()
    out["bake"] = b
    print(f"bake: whole bake (rig and keys) {b['whole_bake_s']:.3f} s; keys {b['keys_per_s']:.0f} keys/s; "
          f"{b['vs_keyframe_insert']:.0f}x keyframe_insert, "
          f"{b['vs_nla_bake']:.0f}x nla.bake, {b['vs_raw_foreach_set']:.2f} of raw foreach_set", flush=True)
    c = click_to_keys()
    out["simulate_swing"] = c
    print(f"Simulate Swing, 40 s at 24 fps: {c['wall_s']:.2f} s wall ({c['fraction_of_clip']:.3f} of the clip)")
    with open(os.path.join(HERE, "results.json"), "w") as fh:
        json.dump(out, fh, indent=2)


if __name__ == "__main__":
    main()
