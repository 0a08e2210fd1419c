"""The command line as a user meets it: exit codes, error lines, and nothing written on bad input."""
import os

import pytest

from conftest import run_cli  # tests/ is on the path (pyproject.toml)

BAD_SWING = [
    (["--seconds", "0"], "--seconds"),
    (["--seconds", "-3"], "--seconds"),
    (["--seconds", "nan"], "--seconds"),
    (["--seconds", "3601"], "--seconds"),
    (["--fps", "0"], "--fps"),
    (["--fps", "-24"], "--fps"),
    (["--schedule", "jump:10"], "--schedule"),
    (["--schedule", "pump:-1"], "--schedule"),
    (["--schedule", "pump"], "--schedule"),
    (["--start-angle", "80"], "--start-angle"),
    (["--start-angle", "-95"], "--start-angle"),
    (["--trace-rate", "300"], "--trace-rate"),
    (["--seconds", "abc"], "--seconds"),
]


@pytest.mark.parametrize("args,option", BAD_SWING)
def test_bad_input_exits_2_and_writes_nothing(tmp_path, args, option):
    trace, out = tmp_path / "t.npz", tmp_path / "s.blend"
    r = run_cli("bake", "swing", *args, "--trace", trace, "--out", out)
    assert r.returncode == 2, r.stderr
    assert "error:" in r.stderr and option in r.stderr
    assert not os.listdir(tmp_path)


def test_unknown_task_exits_2():
    r = run_cli("bake", "pogo")
    assert r.returncode == 2 and "error:" in r.stderr and "pogo" in r.stderr


def test_unwritable_trace_exits_2(tmp_path):
    r = run_cli("bake", "swing", "--seconds", "1", "--trace", tmp_path / "missing" / "t.npz")
    assert r.returncode == 2 and "--trace" in r.stderr
    r = run_cli("bake", "swing", "--seconds", "1", "--trace", tmp_path)
    assert r.returncode == 2 and "--trace" in r.stderr


def test_render_refuses_a_missing_blend(tmp_path):
    r = run_cli("render", tmp_path / "none.blend", "--frame", "1", "--out", tmp_path / "x.png")
    assert r.returncode == 2 and "BLEND" in r.stderr
    assert not os.listdir(tmp_path)


def test_bake_prints_progress_and_writes_the_trace(tmp_path):
    trace = tmp_path / "t.npz"
    r = run_cli("bake", "swing", "--seconds", "2", "--trace", trace)
    assert r.returncode == 0, r.stderr
    assert r.stderr.count("simulating:") >= 10
    assert trace.stat().st_size > 1000


def test_every_option_shows_in_help():
    r = run_cli("bake", "swing", "--help")
    for flag in ("--seconds", "--fps", "--seed", "--out", "--trace", "--trace-rate", "--schedule", "--start-angle"):
        assert flag in r.stdout


def test_diverging_simulation_exits_3(tmp_path, monkeypatch):
    from active_motion.addon import cli
    from active_motion.controllers.tasks import swing

    real = swing.scenario

    def exploding(settings):
        scn = real(settings)
        scn.data.qvel[:] = 1e12
        return scn

    monkeypatch.setattr(swing, "scenario", exploding)
    trace = tmp_path / "t.npz"
    assert cli.main(["bake", "swing", "--seconds", "1", "--trace", str(trace)]) == 3
    assert not trace.exists()


@pytest.mark.parametrize("task,args,option", [("swing", ["--height", "3"], "--height"),
                                              ("unicycle", ["--mass", "500"], "--mass")])
def test_a_body_out_of_human_range_names_the_tasks_own_option(tmp_path, task, args, option):
    r = run_cli("bake", task, *args, "--trace", tmp_path / "t.npz")
    assert r.returncode == 2 and f"error: {option}:" in r.stderr
    assert not os.listdir(tmp_path)
