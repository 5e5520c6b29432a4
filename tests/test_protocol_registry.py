"""One protocol registry: a protocol registered in a test is accepted by the env, ``validate``,
``dexgrasp-bench`` and the robot gate; unknown names list the registered ones; nothing
registered by one test is seen by another; the docs' recipe for adding a protocol runs."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import dexgrasp_env
from dexgrasp_env.errors import InvalidArgumentError, UnknownNameError
from dexgrasp_env.execution import (
    LiftProtocol,
    ProtocolRegistry,
    get_protocol,
    list_protocols,
    register_protocol,
    registered_protocol,
    unregister_protocol,
)

BUILT_IN = ("lift", "six_direction", "tabletop")
HOLD = LiftProtocol("hold", height=0.3)
"""``lift`` with a lower height: the wrist ends 0.3 m above the table instead of 0.43 m."""
DOCS = Path(__file__).resolve().parents[1] / "docs" / "protocols.md"


def test_the_registry_holds_the_built_in_protocols_and_names_the_choices():
    assert dexgrasp_env.list_protocols() == list_protocols() == BUILT_IN
    assert list_protocols(on_robot=True) == ("lift",)
    assert get_protocol("lift").name == "lift"
    with pytest.raises(UnknownNameError, match="unknown protocol 'shake'; valid choices: lift, "
                                               "six_direction, tabletop"):
        get_protocol("shake")


def test_a_registration_lasts_its_with_block_only():
    with registered_protocol(HOLD) as hold:
        assert hold is get_protocol("hold") and list_protocols()[-1] == "hold"
        assert list_protocols(on_robot=True) == ("lift", "hold")
        with pytest.raises(InvalidArgumentError, match="'hold' is already registered"):
            register_protocol(LiftProtocol("hold"))
    assert "hold" not in list_protocols()
    with pytest.raises(RuntimeError), registered_protocol(HOLD):
        raise RuntimeError("a failing block still unregisters")
    assert "hold" not in list_protocols()
    register_protocol(HOLD)
    try:
        assert "hold" in list_protocols()
    finally:
        unregister_protocol("hold")
    with pytest.raises(UnknownNameError, match="unknown protocol 'hold'"):
        unregister_protocol("hold")


def test_a_registry_refuses_what_is_no_protocol():
    registry = ProtocolRegistry()
    with pytest.raises(InvalidArgumentError, match="must be a Protocol instance, got str"):
        registry.register("lift")
    with pytest.raises(InvalidArgumentError, match="non-empty name"):
        registry.register(LiftProtocol(""))
    with pytest.raises(InvalidArgumentError, match="lift height must be > 0 m"):
        LiftProtocol("low", height=-0.1)
    assert registry.names() == ()


def _hardcoded_plan(env):
    from dexgrasp_agents.planners import HardcodedPlanner

    obs, _ = env.reset(seed=0)
    return HardcodedPlanner().plan(obs, np.random.default_rng(0))


def test_a_registered_protocol_runs_in_the_env():
    from dexgrasp_env.env import DexGraspEnv

    with registered_protocol(HOLD):
        env = DexGraspEnv("sugar_box", protocol="hold", point_cloud_mode="surface")
        info = env.step(_hardcoded_plan(env).action())[4]
        lift = next(s for s in env.last_schedule.segments if s.phase == "lift")
        env.close()
    assert info["protocol"] == "hold" and info["is_success"], info
    assert lift.end[2] == pytest.approx(0.3)
    with pytest.raises(UnknownNameError, match="unknown protocol 'hold'; valid choices: lift,"):
        DexGraspEnv("sugar_box", protocol="hold", point_cloud_mode="surface")


def test_a_registered_protocol_is_accepted_by_validate(tmp_path):
    from dexgrasp_dataset.config import GenerateConfig
    from dexgrasp_dataset.run.generation import generate
    from dexgrasp_dataset.run.validate import validate

    cfg = GenerateConfig(rest_poses=1, points=32, max_grasps_per_pose=2, seed=1, certify=False)
    generate("sugar_box", tmp_path / "d", cfg, workers=1, progress=False)
    with pytest.raises(UnknownNameError, match="unknown protocol 'hold'"):
        validate(tmp_path / "d", tmp_path / "v.parquet", protocol="hold", progress=False)
    with registered_protocol(HOLD):
        table = validate(tmp_path / "d", tmp_path / "v.parquet", protocol="hold",
                         progress=False).to_pydict()
    assert len(table["protocol"]) >= 2 and set(table["protocol"]) == {"hold"}


def test_a_registered_protocol_is_accepted_by_dexgrasp_bench(tmp_path, capsys):
    from dexgrasp_agents.benchmark.cli import main

    args = ["--planners", "hardcoded", "--objects", "sugar_box", "--trials", "1",
            "--point-cloud", "surface", "--no-render", "--no-progress", "--out", str(tmp_path / "b")]
    assert main([*args, "--protocol", "hold"]) == 2  # not registered: bad input
    assert "--protocol: unknown value 'hold'; valid choices: lift," in capsys.readouterr().err
    with registered_protocol(HOLD):
        assert main([*args, "--protocol", "hold"]) == 0
    run = json.loads((tmp_path / "b" / "run.json").read_text())
    assert run["settings"]["protocol"] == "hold"


def test_a_registered_protocol_is_accepted_by_the_robot_gate(tmp_path):
    from dexgrasp_agents.planners import HardcodedPlanner
    from dexgrasp_agents.robot.config import RobotConfig
    from dexgrasp_agents.deploy.decisions import read_decisions
    from dexgrasp_agents.robot.factory import sim_robot
    from dexgrasp_agents.deploy.pipeline import run_pipeline

    with pytest.raises(UnknownNameError, match="valid choices: lift$"):
        RobotConfig(protocol="hold")
    with registered_protocol(HOLD):
        with pytest.raises(UnknownNameError, match="valid choices: hold, lift"):
            RobotConfig(protocol="six_direction")  # gravity off: no robot runs it
        config = RobotConfig(protocol="hold")
        robot = sim_robot("sugar_box", config, seed=0)
        result = run_pipeline(robot, HardcodedPlanner(), config, tmp_path)
        robot.env.close()
    assert result.executed and result.outcome["is_success"], result.message
    events = read_decisions(tmp_path / "decisions.jsonl")
    gate = next(e for e in events if e["event"] == "sim_validation")
    assert gate["passed"] and gate["stream"]["wrist_rise"] > 0.05
    commands = [e for e in events if e["event"] == "command"]
    assert commands[-1]["wrist_position"][2] == pytest.approx(0.3, abs=1e-6)


def test_the_docs_recipe_for_adding_a_protocol_runs(tmp_path):
    section = DOCS.read_text().split("## Adding a protocol", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, flags=re.S).group(1)
    env = {**os.environ, "MUJOCO_GL": "egl", "OMP_NUM_THREADS": "1"}
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "steady_lift True 0.3" in done.stdout
