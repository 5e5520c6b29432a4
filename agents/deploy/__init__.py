"""Deployment on a robot: observe, perceive, plan, validate the plan in simulation, and only then
execute it (``dexgrasp-plan``; docs/robot.md).

- :func:`run_pipeline`: the whole sequence on any :class:`~dexgrasp_agents.robot.Robot`, every
  decision in ``decisions.jsonl`` (:mod:`.decisions`);
- :func:`simulation_gate`: the plan in ``DexGrasp-v0`` on the perceived model, twice (the
  executor, and the exact tick stream through a ``SimRobot``), judged by the protocol's rule;
- :func:`robot_trajectory`: the hand-target schedule the gate's executor ran, as the
  tick-by-tick stream the robot receives.
"""

from dexgrasp_agents.deploy.gate import GateResult, simulation_gate
from dexgrasp_agents.deploy.pipeline import PipelineResult, run_pipeline
from dexgrasp_agents.deploy.trajectory import Trajectory, robot_trajectory

__all__ = ["GateResult", "PipelineResult", "Trajectory", "robot_trajectory", "run_pipeline",
           "simulation_gate"]
