"""The Python module karc (docs/python.md): run by ctest over the build (ctest -L python) and by
scripts/check-install.sh over the installed tree. KARC_BINARY names the karc command whose
answers the module's must equal (default: karc on PATH)."""

import _thread
import os
import shutil
import signal
import subprocess
import threading
import time

import numpy as np
import pytest

import karc

CLI = os.environ.get("KARC_BINARY") or shutil.which("karc")


def cli(*args):
    assert CLI, "set KARC_BINARY or put karc on PATH"
    return subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)


def swap_instance():
    """Two unicycles swapping ends of a 4 m square around a box, from numpy arrays."""
    return karc.Instance(
        min=np.array([0.0, 0.0]),
        max=(4, 4),
        obstacles=[{"type": "box", "center": [2, 2], "size": np.array([0.6, 0.6])}],
        robots=[
            {"type": "unicycle1", "start": np.array([0.5, 2.2, 0.0]), "goal": [3.5, 1.8, 0.0]},
            {"type": "unicycle1", "start": [3.5, 2.2, np.pi], "goal": (0.5, 1.8, np.pi)},
        ],
        name="swap",
    )


def test_plan_open_cross_4_checked_and_equal_to_the_cli(tmp_path):
    inst = karc.scenario("open-cross", robots=4)
    assert len(inst) == 4
    sol = karc.plan(inst, planner="karc", time_limit=120, seed=1, threads=2)
    assert sol.solved and sol.planner == "karc"
    report = karc.check(inst, sol)
    assert report.valid and report.violations == []
    assert report.cost == pytest.approx(sol.cost)
    assert sol.stats["solved"] is True and sol.stats["segments"] >= 1
    for robot, traj in zip(inst.robots, sol.trajectories):
        states, actions, durations = traj.states, traj.actions, traj.durations
        assert isinstance(states, np.ndarray) and states.shape == (len(actions) + 1, len(robot["start"]))
        assert actions.shape[0] == durations.shape[0] > 0
        assert np.array_equal(states[0], robot["start"])
    assert sol.makespan == pytest.approx(max(t.duration for t in sol.trajectories))

    # The command line, same scenario and seed: the same trajectories, number for number.
    problem, answer = tmp_path / "cross.yaml", tmp_path / "cross.solution.yaml"
    assert cli("scenario", "open-cross", "--robots", 4, "-o", problem).returncode == 0
    assert karc.load_instance(str(problem)).to_yaml() == inst.to_yaml()
    run = cli("plan", problem, "--planner", "karc", "--seed", 1, "--threads", 2, "--time-limit", 120, "-o", answer)
    assert run.returncode == 0, run.stderr
    theirs = karc.load_solution(str(answer), inst)
    assert theirs.to_yaml() == sol.to_yaml()


def test_design_choices_equal_to_the_cli(tmp_path):
    problem, answer = tmp_path / "cross.yaml", tmp_path / "cross.solution.yaml"
    assert cli("scenario", "open-cross", "--robots", 4, "-o", problem).returncode == 0
    inst = karc.load_instance(str(problem))
    sol = karc.plan(inst, time_limit=120, seed=1, threads=2, guides="coordinated", segment_by="time")
    assert sol.solved and karc.check(inst, sol).valid
    assert sol.stats["guides_coordinated"] >= 1
    run = cli("plan", problem, "--seed", 1, "--threads", 2, "--time-limit", 120, "--guides", "coordinated",
              "--segment-by", "time", "-o", answer)
    assert run.returncode == 0, run.stderr
    assert karc.load_solution(str(answer), inst).to_yaml() == sol.to_yaml()


def test_instance_from_numpy_plan_render(tmp_path):
    inst = swap_instance()
    assert inst.name == "swap" and len(inst) == 2 and np.array_equal(inst.max, [4, 4])
    progress = []
    sol = karc.plan(inst, time_limit=60, seed=3, progress=progress.append)
    assert sol.solved and karc.check(inst, sol).valid
    assert [p.phase for p in progress][0] == "guides" and progress[-1].fraction == 1.0
    assert all(a.elapsed <= b.elapsed for a, b in zip(progress, progress[1:]))
    for name in ("plan.html", "plan.svg"):
        karc.render(inst, sol, str(tmp_path / name))
    assert (tmp_path / "plan.html").read_text().startswith("<!DOCTYPE html>")
    assert "<svg" in (tmp_path / "plan.svg").read_text()
    karc.render(inst, None, str(tmp_path / "problem.svg"))
    sol.save(str(tmp_path / "s.yaml"))
    inst.save(str(tmp_path / "i.yaml"))
    assert cli("check", tmp_path / "i.yaml", tmp_path / "s.yaml", "--quiet").returncode == 0


def test_check_reports_violations_of_own_trajectories():
    inst = swap_instance()
    # Robot 0 drives 1 m straight ahead and stops short of its goal; robot 1 stays put.
    states = np.array([[0.5 + 0.1 * k, 2.2, 0.0] for k in range(11)])
    own = karc.Solution(
        [
            karc.Trajectory(states, np.tile([1.0, 0.0], (10, 1)), [0.1] * 10),
            karc.Trajectory(np.array([[3.5, 2.2, np.pi]]), np.zeros((0, 2)), []),
        ]
    )
    report = karc.check(inst, own)
    assert not report.valid and not report
    goals = [v for v in report.violations if v.kind == "goal"]
    assert sorted(v.robots for v in goals) == [[0], [1]]
    assert all(v.message and isinstance(v.time, float) for v in report.violations)
    assert str(goals[0]).startswith("robot ")


def test_errors_are_the_cli_messages(tmp_path):
    missing = tmp_path / "missing.yaml"
    with pytest.raises(karc.InputError) as err:
        karc.load_instance(str(missing))
    run = cli("check", missing, missing)
    assert run.returncode == 2 and run.stderr.strip() == "error: " + str(err.value)
    bad = tmp_path / "bad.yaml"
    bad.write_text("environment:\n  min: [0, 0]\n  max: [4, 4]\nrobots:\n  - type: rocket\n    start: [1, 1, 0]\n")
    with pytest.raises(karc.InputError) as err:
        karc.load_instance(str(bad))
    assert cli("check", bad, bad).stderr.strip() == "error: " + str(err.value)
    assert "robots[0].type" in str(err.value) and issubclass(karc.InputError, ValueError)
    with pytest.raises(karc.InputError, match=r"^karc.Instance: robots\[0\].type: unknown model 'rocket'"):
        karc.Instance(min=[0, 0], max=[4, 4], robots=[{"type": "rocket", "start": [1, 1, 0], "goal": [2, 2, 0]}])
    with pytest.raises(karc.InputError, match="planner: unknown planner 'fast'"):
        karc.plan(swap_instance(), planner="fast")
    with pytest.raises(karc.InputError, match=r"time_limit: must be from 0.001 to 1e\+07, got -1"):
        karc.plan(swap_instance(), time_limit=-1)
    with pytest.raises(karc.InputError, match="guides: expected 'independent' or 'coordinated', got 'joint'"):
        karc.plan(swap_instance(), guides="joint")
    with pytest.raises(karc.InputError, match="segment_by: expected 'count' or 'time', got 'length'"):
        karc.plan(swap_instance(), segment_by="length")
    with pytest.raises(karc.InputError, match="unknown scenario"):
        karc.scenario("nowhere")


def test_ctrl_c_cancels_planning():
    # A 600 s run interrupted after 1 s, as Ctrl-C would: KeyboardInterrupt once the planner
    # has stopped; without the cancel flag this test would wait for the time limit. The
    # 64-robot open cross, far from solved after 1 s whatever the machine.
    inst = karc.scenario("open-cross", robots=64)
    # Python's own Ctrl-C handler even where SIGINT came ignored (a job started with & in a
    # script): interrupt_main does nothing without it.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(1.0, _thread.interrupt_main)
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            karc.plan(inst, time_limit=600, seed=1)
    finally:
        timer.join()
        signal.signal(signal.SIGINT, previous)
    assert time.monotonic() - start < 300


def test_progress_callback_exception_stops_the_run():
    class Enough(Exception):
        pass

    def stop(progress):
        raise Enough(progress.phase)

    with pytest.raises(Enough, match="guides"):
        karc.plan(karc.scenario("open-cross", robots=8), time_limit=600, seed=1, progress=stop)


def test_help_explains_plan():
    doc = karc.plan.__doc__
    for word in ("time_limit", "seed", "threads", "progress", "KeyboardInterrupt", "checker"):
        assert word in doc
    assert set(karc.planner_names()) >= {"karc", "kcbs", "cbmpc"}
    assert "open-cross" in karc.scenario_names() and "unicycle1" in karc.model_names()
