"""Observe, plan, validate in simulation, and only then execute: the robot pipeline.

1. ``observation``: one ``get_observation()``; the cloud is mapped into the planning frame.
2. ``segmentation`` and 3. ``object_model``: one call of the perception pipeline,
   :func:`dexgrasp_env.perception.perceive` (table plane, segmentation, denoising, the convex
   hull completed down to the table), its model written to ``DIR/observed_object.obj``
   (planning frame) and named by its ``model_digest``.
4. Up to ``max_plans`` times: ``plan`` (the planner on that same model, handed over as
   ``observation["object_model"]``), then
   ``sim_validation`` (:func:`~dexgrasp_agents.deploy.gate.simulation_gate`). A planner that
   returns the same plan again, or fails, ends the search.
5. The first plan that passed is streamed to the robot (``command`` events, one per tick),
   then ``executed`` (or ``dry_run_complete``); if none passed, ``abort``.

Every step is logged to ``DIR/decisions.jsonl`` (:mod:`dexgrasp_agents.deploy.decisions`). A
robot error (disconnect, timeout, tracking, limits) is logged as ``abort`` with its name and
message; the ticks sent before it are in the log already. An error raised by the planner or
inside the simulation gate also ends in ``abort``, with its type, message and (for an exception
that is not a DexGraspError) traceback; nothing is sent to the robot.

Exit codes (docs/cli.md): 0 executed (or a complete dry run), 1 no plan passed the gate (the
planner found none or raised, perception failed, the gate failed to run), 2 an error inside the
gate that names bad input (e.g. an object mass outside the scene's range), 3 a robot error.
"""

from __future__ import annotations

import traceback
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from dexgrasp_agents.robot.action import q_from_action
from dexgrasp_agents.robot.base import Robot
from dexgrasp_agents.robot.config import RobotConfig
from dexgrasp_agents.deploy.decisions import DecisionLog
from dexgrasp_agents.robot.errors import RobotError
from dexgrasp_agents.robot.frames import invert, transform_points
from dexgrasp_agents.deploy.gate import simulation_gate
from dexgrasp_agents.deploy.stream import Tracking, stream_judged
from dexgrasp_agents.deploy.trajectory import Trajectory
from dexgrasp_env.errors import EXIT_DONE, EXIT_FAILED, EXIT_ROBOT, DexGraspError
from dexgrasp_env.execution import get_protocol

EXIT_EXECUTED, EXIT_NOT_VALIDATED, EXIT_ROBOT_ERROR = EXIT_DONE, EXIT_FAILED, EXIT_ROBOT
"""Exit codes: executed (or a complete dry run); no plan passed the gate (or perception failed);
the robot failed while connecting or executing (docs/cli.md)."""


@dataclass(frozen=True)
class Search:
    """The outcome of step 4: the validated trajectory (None if no plan passed), the plans tried,
    why the search stopped, and the exit code if it ended without one."""

    trajectory: Trajectory | None
    tried: int
    why: str
    exit_code: int = EXIT_NOT_VALIDATED


@dataclass(frozen=True)
class PipelineResult:
    """What the pipeline did: ``executed`` (commands were transmitted), the exit code, a one-line
    ``message``, plans tried, ticks sent, and (SimRobot only) the protocol's outcome."""

    executed: bool
    exit_code: int
    message: str
    plans_tried: int = 0
    ticks_sent: int = 0
    outcome: dict | None = None


def _summary(points: np.ndarray) -> dict[str, Any]:
    if len(points) == 0:
        return {"n_points": 0}
    return {"n_points": len(points), "min": points.min(0).round(4), "max": points.max(0).round(4)}


def perceive(obs: dict, config: RobotConfig, out: Path, mass: float | None, log: DecisionLog,
             rng: np.random.Generator) -> tuple[np.ndarray, Any, Path]:
    """Steps 1-3: the observed cloud in the planning frame through the one perception pipeline
    (:func:`dexgrasp_env.perception.perceive` with ``config.perception``); returns the object
    points (planning frame), the :class:`ObjectModel` (which the planner and the gate both use)
    and its mesh file."""
    from dexgrasp_env.perception import perceive as perceive_cloud

    cloud = transform_points(invert(config.T_base_world), obs["point_cloud"])
    log.write("observation", **_summary(cloud), frame="world",
              hand_joints=obs["hand_joints"], wrist_position=obs["wrist_position"],
              wrist_quaternion=obs["wrist_quaternion"])
    mass = mass if mass is not None else config.assumed_object_mass
    seen = perceive_cloud(cloud, config.perception, rng, mass=mass)
    points, model = seen.points, seen.model
    log.write("segmentation", **_summary(points), table_height=config.table_height,
              table_tolerance=config.table_tolerance, crop=config.crop,
              smoothing_neighbours=config.smoothing_neighbours)
    mesh_path = out / "observed_object.obj"
    model.mesh.export(mesh_path)
    log.write("object_model", source=model.source, path=str(mesh_path), pose=model.pose,
              model_digest=model.digest, closed_on_table=seen.table_found,
              table_height=seen.table_height, completion=model.completion,
              volume=float(model.mesh.volume), extents=model.mesh.extents,
              stated_mass=model.stated_mass)
    return points, model, mesh_path


def gate_mass(model: Any, plan: Any) -> float:
    """The payload (kg) the simulation gate lifts: the stated mass, else the capacity the plan's
    certificate claims (the gate then confirms that claim), else the model's nominal mass."""
    if model.stated_mass is not None:
        return float(model.stated_mass)
    capacity = float(plan.certificate.capacity_kg)
    return capacity if np.isfinite(capacity) and capacity > 0 else float(model.asset.mass)


def find_validated_plan(planner: Any, points: np.ndarray, model: Any, mesh_path: Path,
                        start_q: np.ndarray, config: RobotConfig, log: DecisionLog,
                        rng: np.random.Generator, seed: int) -> Search:
    """Step 4: the trajectory of the first plan that passed the gate, or why none did. A planner
    that raises ends the search (its error and message logged with the ``plan`` event); an
    exception inside the gate ends it too (logged with ``sim_validation``), with the error's
    exit code (a DexGraspError's own, else :data:`EXIT_NOT_VALIDATED`)."""
    seen: list[np.ndarray] = []
    for attempt in range(config.max_plans):
        observation = {"point_cloud": points, "object_model": model}
        if model.stated_mass is not None:
            observation["object_mass"] = model.stated_mass
        try:
            plan = planner.plan(observation, rng)
        except Exception as err:  # noqa: BLE001 - logged and reported, never sent on
            log.write("plan", attempt=attempt, **_error_terms(err))
            found = "found no further plan" if attempt else "found no plan"
            return Search(None, attempt, f"the planner {found}: {_describe(err)}")
        if any(np.allclose(plan.q, q) for q in seen):
            log.write("plan", attempt=attempt, duplicate=True, note="the planner returned a "
                      "plan already tried; no further plans")
            return Search(None, attempt, "the planner returned a plan already tried")
        seen.append(plan.q)
        log.write("plan", attempt=attempt, planner=plan.planner, q=plan.q, model_digest=model.digest,
                  certified=plan.certificate.certified, has_pregrasp=plan.pregrasp is not None)
        try:
            gate = simulation_gate(plan, mesh_path, gate_mass(model, plan), model.pose, start_q,
                                   config, seed)
        except Exception as err:  # noqa: BLE001 - the gate could not judge: nothing passes
            log.write("sim_validation", attempt=attempt, passed=False, **_error_terms(err))
            code = err.exit_code if isinstance(err, DexGraspError) else EXIT_NOT_VALIDATED
            return Search(None, attempt + 1, f"the simulation gate failed on plan {attempt}: "
                          f"{_describe(err)}", code)
        log.write("sim_validation", attempt=attempt, passed=gate.passed, reasons=gate.reasons,
                  model_digest=model.digest, executor=gate.executor, stream=gate.stream)
        if gate.passed:
            return Search(gate.trajectory, attempt + 1, "passed")
    return Search(None, config.max_plans, f"the limit of {config.max_plans} plans was reached")


def _describe(err: BaseException) -> str:
    """``"<Type>: <message>"``, marked unexpected for an exception that is not a DexGraspError."""
    kind = "" if isinstance(err, DexGraspError) else " (unexpected)"
    return f"{type(err).__name__}{kind}: {err}"


def _error_terms(err: BaseException) -> dict[str, Any]:
    """The log terms of an error: its description, and the traceback of an unexpected one."""
    terms: dict[str, Any] = {"error": _describe(err)}
    if not isinstance(err, DexGraspError):
        terms["traceback"] = traceback.format_exc()
    return terms


def execute(robot: Robot, trajectory: Trajectory, config: RobotConfig, log: DecisionLog,
            realtime: bool) -> tuple[int, dict | None]:
    """Step 5: stream the trajectory; for a SimRobot also judge it by the gate's protocol's
    success rule (None otherwise)."""
    tracking = Tracking(config.tracking_tolerance, config.tracking_wrist_tolerance,
                        config.tracking_ticks)
    return stream_judged(robot, trajectory, config.T_base_world, get_protocol(config.protocol),
                         config.execution, log, tracking=tracking, realtime=realtime)


def run_pipeline(robot: Robot, planner: Any, config: RobotConfig, out_dir: str | Path, *,
                 object_mass: float | None = None, seed: int = 0,
                 realtime: bool | None = None) -> PipelineResult:
    """Run the whole pipeline (module docstring) and return what it did; never raises for a
    robot, perception or planning failure (those are logged and give a non-zero exit code).

    ``realtime``: pace the ticks by the wall clock; None = the robot's own ``realtime`` (True
    for real robots, False for SimRobot and RecordingRobot)."""
    realtime = robot.realtime if realtime is None else bool(realtime)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(seed)
    with DecisionLog(out / "decisions.jsonl") as log:
        log.write("start", robot=robot.name, planner=getattr(planner, "name", "?"),
                  dry_run=robot.dry_run, control_rate=robot.control_rate, seed=seed,
                  max_plans=config.max_plans)
        tried, sent = 0, 0
        try:
            with robot:
                obs = robot.get_observation()
                try:
                    points, model, mesh_path = perceive(obs, config, out, object_mass, log, rng)
                except DexGraspError as err:
                    return _abort(log, EXIT_NOT_VALIDATED, f"perception failed: {err}", 0)
                start_q = q_from_action(obs, invert(config.T_base_world))
                search = find_validated_plan(planner, points, model, mesh_path, start_q,
                                             config, log, rng, seed)
                tried = search.tried
                if search.trajectory is None:
                    return _abort(log, search.exit_code, f"no plan passed the simulation "
                                  f"gate ({tried} tried; {search.why}); nothing was sent to "
                                  "the robot", tried)
                sent, outcome = execute(robot, search.trajectory, config, log, realtime)
        except RobotError as err:
            sent = sum(e["event"] == "command" for e in log.events)
            return _abort(log, err.exit_code, f"robot error after {sent} ticks: "
                          f"{type(err).__name__}: {err}", tried, error=type(err).__name__)
        except Exception as err:  # noqa: BLE001 - a bug: the log still ends with why
            code = err.exit_code if isinstance(err, DexGraspError) else EXIT_FAILED
            return _abort(log, code, f"the pipeline failed: {_describe(err)}", tried,
                          **_error_terms(err))
        event = "dry_run_complete" if robot.dry_run else "executed"
        log.write(event, ticks=sent, outcome=outcome)
        message = (f"{'dry run: ' if robot.dry_run else ''}{sent} ticks "
                   f"{'checked' if robot.dry_run else 'sent'} for plan {tried - 1}")
        return PipelineResult(not robot.dry_run, EXIT_EXECUTED, message, tried, sent, outcome)


def _abort(log: DecisionLog, code: int, message: str, tried: int, **extra: Any) -> PipelineResult:
    log.write("abort", reason=message, exit_code=code, **extra)
    return PipelineResult(False, code, message, tried)


__all__ = ["EXIT_EXECUTED", "EXIT_NOT_VALIDATED", "EXIT_ROBOT_ERROR", "PipelineResult", "Search",
           "execute", "find_validated_plan", "perceive", "run_pipeline"]
