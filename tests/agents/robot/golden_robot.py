"""Golden robot run: what the pipeline streams to a recording robot for the hardcoded sugar-box
plan (the simulated observation of seed 0), and the simulation gate's verdicts on it.

Pinned in ``fixtures/golden_robot.json``: the digest of every command sent (hand joints, wrist
position and quaternion in the base frame, rounded to 1e-9), the tick count of each phase and
its last command, and the gate's executor and stream outcomes (floats to 1e-6). Run
``python tests/agents/robot/golden_robot.py --write`` to record it again (only for a change meant
to change the robot's motion; say why in the commit).
"""

from __future__ import annotations

import hashlib
import json
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

FIXTURE = Path(__file__).with_name("fixtures") / "golden_robot.json"
KEYS = ("hand_joints", "wrist_position", "wrist_quaternion")


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_plain(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (float, np.floating)):
        return float(value)
    return value


def robot_run(observation: dict) -> dict[str, Any]:
    """Run the pipeline on a recording robot holding ``observation``; the pinned terms."""
    from dexgrasp_agents.planners import HardcodedPlanner
    from dexgrasp_agents.robot.config import RobotConfig
    from dexgrasp_agents.deploy.decisions import read_decisions
    from dexgrasp_agents.deploy.pipeline import run_pipeline
    from dexgrasp_agents.robot.recording import RecordingRobot

    state = {k: v for k, v in observation.items() if k != "point_cloud"}
    robot = RecordingRobot(observation["point_cloud"], state)
    with tempfile.TemporaryDirectory() as tmp:
        result = run_pipeline(robot, HardcodedPlanner(), RobotConfig(), tmp)
        events = read_decisions(Path(tmp) / "decisions.jsonl")
    assert result.executed, result.message
    phases = [e["phase"] for e in events if e["event"] == "command"]
    digest = hashlib.sha256()
    per_phase: dict[str, dict[str, Any]] = {}
    for phase, command in zip(phases, robot.commands):
        digest.update(phase.encode())
        flat = np.concatenate([np.asarray(command[k], float) for k in KEYS])
        digest.update(np.round(flat, 9).tobytes())
        entry = per_phase.setdefault(phase, {"ticks": 0})
        entry["ticks"] += 1
        entry["last"] = [round(float(x), 6) for x in flat]
    gate = next(e for e in events if e["event"] == "sim_validation")
    return {"sha256": digest.hexdigest(), "ticks": len(robot.commands), "phases": per_phase,
            "executor": _plain(gate["executor"]), "stream": _plain(gate["stream"])}


def observation() -> dict:
    """The sugar box observation of the robot tests' ``sugar_box_observation`` fixture."""
    from dexgrasp_agents.robot.config import RobotConfig
    from dexgrasp_agents.robot.factory import sim_robot

    robot = sim_robot("sugar_box", RobotConfig(), seed=0)
    with robot:
        obs = robot.get_observation()
    robot.env.close()
    return obs


def load() -> dict:
    """The stored fixture."""
    return json.loads(FIXTURE.read_text())


if __name__ == "__main__":
    if "--write" not in sys.argv:
        raise SystemExit("usage: python tests/agents/robot/golden_robot.py --write")
    FIXTURE.parent.mkdir(exist_ok=True)
    FIXTURE.write_text(json.dumps(robot_run(observation()), indent=1) + "\n")
    print(f"wrote {FIXTURE}")
