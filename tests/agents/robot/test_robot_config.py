"""The robot config file (YAML / JSON) and a base frame that is not the planning frame, end to
end: the same grasp lifts when observations and commands go through a rotated, shifted base."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import decisions

from dexgrasp_agents.deploy.cli import main
from dexgrasp_agents.robot.config import load_config
from dexgrasp_env.errors import InvalidArgumentError, UnknownNameError
from dexgrasp_env.rotations import rot_z


def test_yaml_config_sets_every_section(tmp_path):
    yaml = pytest.importorskip("yaml")  # PyYAML comes with the `real` extra
    path = tmp_path / "robot.yaml"
    path.write_text(yaml.safe_dump({
        "control_rate": 25.0, "max_plans": 5,
        "execution": {"squeeze_gain_kp": 2.0, "lift_height": 0.3},
        "limits": {"max_joint_step": 0.1, "on_violation": "raise"},
        "franka_allegro": {"arm_host": "10.0.0.2", "t_flange_palm": np.eye(4).tolist()}}))
    cfg = load_config(path)
    assert cfg.control_rate == 25.0 and cfg.max_plans == 5
    assert cfg.execution.squeeze_gain_kp == 2.0 and cfg.execution.lift_height == 0.3
    assert cfg.limits.max_joint_step == 0.1 and cfg.limits.on_violation == "raise"
    assert cfg.franka_allegro.arm_host == "10.0.0.2"


def test_bad_config_keys_and_values_are_named(tmp_path):
    path = tmp_path / "robot.json"
    path.write_text(json.dumps({"limits": {"max_joint_stp": 0.1}}))
    with pytest.raises(UnknownNameError, match="max_joint_stp.*max_joint_step"):
        load_config(path)
    path.write_text(json.dumps({"t_base_world": [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0],
                                                 [0, 0, 0, 1]]}))
    with pytest.raises(InvalidArgumentError, match="t_base_world"):
        load_config(path)


def test_a_rotated_and_shifted_base_frame_lifts_the_same_box(tmp_path):
    t = np.eye(4)
    t[:3, :3] = rot_z(np.pi / 2)
    t[:3, 3] = [0.5, 0.1, -0.2]
    # the default workspace box, (+-0.6, +-0.6, 0.02..0.75) in the world, seen from the base
    lower, upper = [0.5 - 0.6, 0.1 - 0.6, -0.18], [0.5 + 0.6, 0.1 + 0.6, 0.55]
    path = tmp_path / "robot.json"
    path.write_text(json.dumps({"t_base_world": t.tolist(),
                                "limits": {"workspace_lower": lower, "workspace_upper": upper}}))
    out = tmp_path / "out"
    assert main(["--robot", "sim", "--planner", "hardcoded", "--config", str(path),
                 "--out", str(out)]) == 0
    events = decisions(out)
    assert events[-1]["outcome"]["is_success"]
    # commands are in the base frame: the last wrist target is the world lift height + shift
    last = [e for e in events if e["event"] == "command"][-1]
    assert last["wrist_position"][2] == pytest.approx(0.43 - 0.2, abs=1e-6)
