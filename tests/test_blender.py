"""The Blender side with the bpy module: bake fidelity, re-bake, operators, save and reopen, render."""
import json
import os

import numpy as np
import pytest

bpy = pytest.importorskip("bpy")  # the bpy module is a pinned dependency: a missing one fails below

from conftest import run_cli  # noqa: E402  (tests/ is on the path)

import active_motion  # noqa: E402
from active_motion.addon import keyframes  # noqa: E402


def test_bpy_is_installed():
    assert bpy.app.version >= (4, 2, 0)


@pytest.fixture(scope="module")
def baked(tmp_path_factory):
    d = tmp_path_factory.mktemp("bake")
    blend, trace = d / "s.blend", d / "s.npz"
    r = run_cli("bake", "swing", "--seconds", "12", "--out", blend, "--trace", trace)
    assert r.returncode == 0, r.stderr
    return blend, trace


def _quat_mat(q):
    from active_motion.addon.poses import quat_to_mat

    return quat_to_mat(np.asarray(q, dtype=float)[None])[0]


def test_every_body_follows_the_trace(baked):
    blend, trace = baked
    z = np.load(trace)
    meta = json.loads(str(z["meta"]))
    bpy.ops.wm.open_mainfile(filepath=str(blend))
    scene = bpy.context.scene
    arm = bpy.data.objects["Swing Child"]
    fps = scene.render.fps / scene.render.fps_base
    worst, worst_rot, offsets = 0.0, 0.0, {}
    for f in range(scene.frame_start, scene.frame_end + 1, 7):
        t = (f - scene.frame_start) / fps
        scene.frame_set(f)
        for i, name in enumerate(meta["bodies"][1:], start=1):
            if name in arm.pose.bones:
                mat = arm.matrix_world @ arm.pose.bones[name].matrix
            else:
                mat = bpy.data.objects[name].matrix_world
            want = np.array([np.interp(t, z["t"], z["xpos"][:, i, k]) for k in range(3)])
            worst = max(worst, float(np.abs(np.array(mat.translation) - want).max()))
            k = int(round(t * meta["rate"]))
            rel = _quat_mat(z["xquat"][k, i]).T @ np.array(mat.to_3x3())
            offsets.setdefault(name, rel)
            c = (np.trace(offsets[name].T @ rel) - 1) / 2
            worst_rot = max(worst_rot, float(np.degrees(np.arccos(np.clip(c, -1, 1)))))
    assert worst < 2e-3
    assert worst_rot < 2.0
    assert scene.frame_end - scene.frame_start >= 12 * fps - 1
    settings = json.loads(arm["active_motion"])
    assert settings["task"] == "swing" and settings["params"]["seconds"] == 12


def test_set_points_are_custom_property_curves(baked):
    bpy.ops.wm.open_mainfile(filepath=str(baked[0]))
    arm = bpy.data.objects["Swing Child"]
    scene = bpy.context.scene
    values = []
    for f in range(1, scene.frame_end, 12):
        scene.frame_set(f)
        values.append(arm["knee_desired"])
    assert max(values) - min(values) > 60  # degrees: the knee is told to bend and extend


@pytest.fixture
def registered():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    active_motion.register()
    yield bpy.context.scene
    active_motion.unregister()


def _counts():
    return len(bpy.data.objects), len(bpy.data.actions), len(bpy.data.meshes), len(bpy.data.armatures)


def test_baking_twice_replaces_the_first_bake(registered):
    registered.active_motion.swing.seconds = 3.0
    assert bpy.ops.active_motion.simulate_swing() == {"FINISHED"}
    first = _counts()
    assert bpy.ops.active_motion.simulate_swing() == {"FINISHED"}
    assert _counts() == first


def test_a_bad_schedule_changes_nothing(registered):
    registered.active_motion.swing.schedule = "jump:10"
    before = _counts(), registered.frame_end
    with pytest.raises(RuntimeError, match="schedule"):
        bpy.ops.active_motion.simulate_swing()
    assert (_counts(), registered.frame_end) == before


def test_every_panel_setting_reaches_the_core(registered):
    """Each task's panel shows fields of its PropertyGroup, and what the operator hands the core is a valid
    Settings of that task (the juggler's variation included)."""
    from active_motion.addon import panels
    from active_motion.addon.properties import CORE_FIELDS
    from active_motion.controllers import tasks

    for panel in panels.CLASSES:
        for name in getattr(panel, "fields", ()):
            assert hasattr(getattr(registered.active_motion, panel.task), name), (panel.task, name)
    registered.active_motion.juggle.variation = 0.4
    for task, fields in CORE_FIELDS.items():
        core = fields(getattr(registered.active_motion, task))
        tasks.load(task).Settings(**core).resolved()
    assert CORE_FIELDS["juggle"](registered.active_motion.juggle)["variation"] == pytest.approx(0.4)


def test_each_juggling_ball_has_a_colour_of_its_own(registered):
    """The balls are told apart by colour (they were once all the fallback grey); none is grey."""
    registered.active_motion.juggle.seconds = 0.5
    assert bpy.ops.active_motion.simulate_juggle() == {"FINISHED"}
    colours = [tuple(bpy.data.objects[f"ball_{i}"].active_material.diffuse_color[:3]) for i in range(3)]
    assert len(set(colours)) == 3
    assert all(max(c) - min(c) > 0.5 for c in colours), colours


def test_simulate_juggle_bakes_and_reports_a_drop_as_a_warning(registered):
    from types import SimpleNamespace

    from active_motion.operators.simulate import SimulateTask

    registered.active_motion.juggle.seconds = 1.0
    assert bpy.ops.active_motion.simulate_juggle() == {"FINISHED"}
    assert "Juggler" in bpy.data.objects and "ball_0" in bpy.data.objects
    seen = []
    op = SimpleNamespace(task="juggle", runner=SimpleNamespace(scn=SimpleNamespace(seconds=3.0)),
                         report=lambda kind, text: seen.append((kind, text)))
    catch, drop = [{"t": 0.8, "kind": "catch", "ball": 0, "hand": 0}], [{"t": 2.0, "kind": "drop", "ball": 1}]
    moved = {"rehearsal": [{"beat": 0.26, "dwell": 0.26, "first_miss": 3.18},
                           {"beat": 0.24, "dwell": 0.24, "first_miss": None}]}
    SimulateTask._report_outcome(op, SimpleNamespace(events=catch, meta={"rehearsal": []}))
    SimulateTask._report_outcome(op, SimpleNamespace(events=drop, meta={"rehearsal": []}))
    SimulateTask._report_outcome(op, SimpleNamespace(events=catch, meta=moved))
    assert seen == [({"INFO"}, "Baked juggle: 3 s, 1 catch, no drop"),
                    ({"WARNING"}, "Baked juggle: 3 s, 0 catches, 1 drop; 1 ball dropped, the first at 2.00 s"),
                    ({"INFO"}, "Baked juggle: 3 s, 1 catch, no drop, at a beat of 0.24 s (its own 0.26 s lost a "
                               "ball at 3.18 s in rehearsal)")]


def test_setting_dwell_or_flight_starts_from_the_default_patterns_own_timing(registered):
    from active_motion.addon.properties import CORE_FIELDS
    from active_motion.controllers.tasks import juggle_patterns as jp

    s = registered.active_motion.juggle
    own = jp.resolve(s.pattern)
    s.use_dwell = s.use_flight = True
    fields = CORE_FIELDS["juggle"](s)
    assert fields["dwell"] == pytest.approx(own.dwell) and fields["flight"] == pytest.approx(own.flight)


def test_save_and_reopen_keeps_settings_and_animation(registered, tmp_path):
    s = registered.active_motion.swing
    s.seconds, s.schedule, s.start_angle = 4.0, "pump:4", 12.0
    bpy.ops.active_motion.simulate_swing()
    path = str(tmp_path / "kept.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    registered.frame_set(60)
    hand = np.array(bpy.data.objects["Swing Child"].pose.bones["hand"].matrix.translation)
    bpy.ops.wm.open_mainfile(filepath=path)
    scene = bpy.context.scene
    assert scene.active_motion.swing.schedule == "pump:4" and scene.active_motion.swing.start_angle == 12.0
    scene.frame_set(60)
    again = np.array(bpy.data.objects["Swing Child"].pose.bones["hand"].matrix.translation)
    assert np.allclose(hand, again, atol=1e-6)


def test_enable_and_disable_ten_times():
    for _ in range(10):
        active_motion.register()
        assert hasattr(bpy.ops.active_motion, "simulate_swing")
        active_motion.unregister()
    assert not hasattr(bpy.types.Scene, "active_motion")


def test_quaternions_stay_continuous():
    q = np.array([[1, 0, 0, 0], [-0.99, -0.1, 0, 0], [0.98, 0.2, 0, 0], [-0.97, -0.24, 0, 0]], dtype=float)
    c = keyframes.continuous(q)
    assert (np.einsum("ij,ij->i", c[1:], c[:-1]) > 0).all()
    assert np.allclose(np.abs(c), np.abs(q))


def test_render_writes_a_picture_that_is_not_blank(baked, tmp_path):
    png = tmp_path / "f.png"
    r = run_cli("render", baked[0], "--frame", "40", "--out", png, "--samples", "4", "--size", "160x90")
    assert r.returncode == 0, r.stderr
    img = bpy.data.images.load(str(png))
    px = np.array(img.pixels[:]).reshape(-1, 4)[:, :3]
    assert px.std() > 0.02 and os.path.getsize(png) > 1000


def test_render_refuses_a_frame_outside_the_scene(baked, tmp_path):
    r = run_cli("render", baked[0], "--frame", "99999", "--out", tmp_path / "f.png")
    assert r.returncode == 2 and "--frame" in r.stderr
    assert not os.listdir(tmp_path)


def test_the_status_bar_and_the_child_process_say_when_the_juggler_rehearses():
    from types import SimpleNamespace

    from active_motion.addon import remote
    from active_motion.operators.simulate import SimulateTask

    rehearsing = SimpleNamespace(stage="rehearsing tempo 2 of 4", stage_fraction=0.4)
    text = SimulateTask._stage(SimpleNamespace(task="juggle", runner=rehearsing), 0.0)
    assert text == "Juggle: rehearsing tempo 2 of 4: 40%"
    plain = SimpleNamespace(task="swing", runner=SimpleNamespace(stage="simulating"))
    assert SimulateTask._stage(plain, 0.25) == "Simulating swing: 25%"
    # the child's stderr, as controllers.worker prints it, read back by the fallback's runner
    child = remote.SubprocessRunner.__new__(remote.SubprocessRunner)
    child.fraction, child.errors, child.stage, child.stage_fraction = 0.0, [], "simulating", 0.0
    child.proc = SimpleNamespace(stderr=iter(["rehearsing tempo 1 of 4: 35%\n"]))
    child._read()
    assert (child.stage, child.stage_fraction) == ("rehearsing tempo 1 of 4", 0.35)
    assert (child.fraction, child.errors) == (0.35, [])
    child.proc = SimpleNamespace(stderr=iter(["rehearsing try 2 of 4: 60%\n"]))   # at a timing given
    child._read()
    assert (child.stage, child.stage_fraction, child.errors) == ("rehearsing try 2 of 4", 0.6, [])
    child.proc = SimpleNamespace(stderr=iter(["simulating: 12%\n", "error: --pattern: got '711'\n"]))
    child._read()
    assert (child.stage, child.fraction, child.errors) == ("simulating", 0.12, ["error: --pattern: got '711'"])


def test_the_subprocess_fallback_bakes_the_same_motion(registered, monkeypatch):
    """Blender on Windows may fail `import mujoco`: then the simulation runs in a child Python."""
    s = registered.active_motion.swing
    s.seconds, s.schedule = 3.0, "pump:3"
    assert bpy.ops.active_motion.simulate_swing() == {"FINISHED"}
    registered.frame_set(50)
    here = np.array(bpy.data.objects["Swing Child"].pose.bones["hand"].matrix.translation)
    monkeypatch.setenv("ACTIVE_MOTION_SUBPROCESS", "1")
    from active_motion.addon import remote

    assert not remote.in_process_ok()
    assert bpy.ops.active_motion.simulate_swing() == {"FINISHED"}
    registered.frame_set(50)
    there = np.array(bpy.data.objects["Swing Child"].pose.bones["hand"].matrix.translation)
    assert np.allclose(here, there, atol=1e-9)
    s.schedule = "jump:1"
    with pytest.raises(RuntimeError, match="schedule"):
        bpy.ops.active_motion.simulate_swing()
