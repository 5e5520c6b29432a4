"""``dexgrasp-plan`` and the pipeline when the planner or the gate raises, and on bad config:
the one exit-code contract of docs/cli.md, the reason on stderr and as the log's ``abort``."""

from __future__ import annotations

import json

from conftest import decisions

from dexgrasp_agents.planners import HardcodedPlanner
from dexgrasp_agents.deploy.cli import main
from dexgrasp_agents.robot.config import RobotConfig
from dexgrasp_agents.deploy.pipeline import run_pipeline
from dexgrasp_agents.robot.recording import RecordingRobot
from robot_testplanners import Buggy

ARGS = ["--robot", "recording", "--object", "gelatin_box"]


def test_a_planner_argument_error_exits_1_with_its_message_on_stderr(tmp_path, capsys):
    """Before: exit 2, 'no plan passed the simulation gate', the message only in the log."""
    code = main([*ARGS, "--planner", "robot_testplanners:BadArgument", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 1
    assert "InvalidArgumentError: the cloud needs at least 4096 points, got 1200" in err
    abort = decisions(tmp_path)[-1]
    assert abort["event"] == "abort" and abort["exit_code"] == 1
    assert "the cloud needs at least 4096 points" in abort["reason"]


def test_a_planner_bug_ends_in_an_abort_event_with_its_traceback(sugar_box_observation, tmp_path):
    """Before: a raw traceback, and decisions.jsonl ended without 'sim_validation' or 'abort'."""
    state = {k: v for k, v in sugar_box_observation.items() if k != "point_cloud"}
    robot = RecordingRobot(sugar_box_observation["point_cloud"], state)
    result = run_pipeline(robot, Buggy(), RobotConfig(), tmp_path)
    assert result.exit_code == 1 and robot.commands == []
    events = decisions(tmp_path)
    plan, abort = events[-2], events[-1]
    assert plan["event"] == "plan" and "RuntimeError (unexpected): index out of sync" in plan["error"]
    assert "Traceback (most recent call last)" in plan["traceback"]
    assert abort["event"] == "abort" and "index out of sync" in abort["reason"]


def test_an_error_inside_the_gate_ends_in_an_abort_event(sugar_box_observation, tmp_path):
    """A mass the gate's scene refuses (1e-12 kg: a raw MuJoCo ValueError before, with no
    'sim_validation' or 'abort' in the log) ends the search: the abort names it, exit 2."""
    state = {k: v for k, v in sugar_box_observation.items() if k != "point_cloud"}
    robot = RecordingRobot(sugar_box_observation["point_cloud"], state)
    result = run_pipeline(robot, HardcodedPlanner(), RobotConfig(), tmp_path, object_mass=1e-12)
    assert result.exit_code == 2 and robot.commands == []
    events = decisions(tmp_path)
    gate, abort = events[-2], events[-1]
    assert gate["event"] == "sim_validation" and gate["passed"] is False
    assert "object_mass must be a finite number of kg in [0.001, 100], got 1e-12" in gate["error"]
    assert abort["event"] == "abort" and abort["exit_code"] == 2
    assert "the simulation gate failed on plan 0" in abort["reason"]


def test_a_config_mass_the_gate_cannot_simulate_is_bad_input(tmp_path, capsys):
    config = tmp_path / "robot.json"
    config.write_text(json.dumps({"assumed_object_mass": 1e-12}))
    code = main([*ARGS, "--planner", "hardcoded", "--config", str(config),
                 "--out", str(tmp_path / "run")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1 and "Traceback" not in err
    assert err == ("dexgrasp-plan: error: assumed_object_mass must be in [0.001, 100] kg (the "
                   "simulation gate's range), got 1e-12")


def test_bad_arguments_exit_2(tmp_path, capsys):
    code = main([*ARGS, "--planner", "magic", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 2 and err.startswith("dexgrasp-plan: error: unknown planner 'magic'")
