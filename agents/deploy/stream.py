"""Streaming a :class:`~dexgrasp_agents.deploy.trajectory.Trajectory` to a robot, tick by tick.

Every target becomes an action (:func:`~dexgrasp_agents.robot.action.action_from_q`, through
``T_base_world``), goes through ``Robot.send_action`` (the safety limits), and what was actually
sent is logged as a ``command`` event. In the free-motion phases (not in a dry run, where
nothing moves) the measured state is compared
with the command sent: a finger joint off by more than ``tracking_tolerance`` rad, or the wrist
by more than ``tracking_wrist_tolerance`` m, for ``tracking_ticks`` consecutive ticks raises
:class:`TrackingError`. With ``realtime`` the loop waits for each tick's deadline (a real robot);
a simulated robot advances its own clock instead.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from dexgrasp_agents.robot.action import action_from_q
from dexgrasp_agents.robot.base import Robot
from dexgrasp_agents.deploy.decisions import DecisionLog
from dexgrasp_agents.robot.errors import TrackingError
from dexgrasp_agents.robot.sim import SimRobot
from dexgrasp_agents.deploy.trajectory import FREE_PHASES, Trajectory
from dexgrasp_env.execution import ExecutionConfig, Protocol, Snapshot, snapshot
from dexgrasp_env.hand.layout import FINGER_JOINTS
from dexgrasp_env.sim.presets import model_preset


@dataclass(frozen=True)
class Tracking:
    """Tracking check settings: rad (fingers), m (wrist), consecutive ticks."""

    tolerance: float = 0.15
    wrist_tolerance: float = 0.02
    ticks: int = 3


def stream(robot: Robot, trajectory: Trajectory, t_base_world: np.ndarray,
           log: DecisionLog | None = None, *, tracking: Tracking | None = Tracking(),
           realtime: bool = False, on_phase: Callable[[str], None] | None = None) -> int:
    """Send every tick of ``trajectory`` (see the module docstring); returns the number of
    ticks sent. ``on_phase(phase)`` is called before the first tick of each phase. Errors from
    the robot propagate (after the ticks before them were logged)."""
    period = 1.0 / trajectory.rate
    start = time.monotonic()
    lagging = 0
    for i in range(len(trajectory)):
        q, phase = trajectory.targets[i], trajectory.phases[i]
        if on_phase is not None and (i == 0 or trajectory.phases[i - 1] != phase):
            on_phase(phase)
        if realtime:
            time.sleep(max(0.0, start + i * period - time.monotonic()))
        sent = robot.send_action(action_from_q(q, t_base_world))
        if log is not None:
            log.write("command", tick=i, phase=phase, **sent)
        if tracking is not None and phase in FREE_PHASES and not robot.dry_run:
            lagging = _check_tracking(robot, sent, tracking, lagging, i, phase)
    return len(trajectory)


def stream_judged(robot: Robot, trajectory: Trajectory, t_base_world: np.ndarray,
                  protocol: Protocol, execution: ExecutionConfig,
                  log: DecisionLog | None = None, *, tracking: Tracking | None = Tracking(),
                  realtime: bool = False) -> tuple[int, dict[str, Any] | None]:
    """Stream all of ``trajectory``; on a simulated robot that moves (a :class:`SimRobot`, not
    a dry run) also judge the end state by ``protocol``'s success rule
    (:meth:`~dexgrasp_env.execution.Protocol.judge`), from snapshots taken as the executor takes
    them: ``"start"`` before the first tick, and each phase's at its first tick. Returns the
    ticks sent and the outcome terms (None on any other robot)."""
    sim = isinstance(robot, SimRobot) and not robot.dry_run
    marks: dict[str, Snapshot] = {}

    def mark(phase: str) -> None:
        marks[phase] = snapshot(robot.physics)

    if sim:
        mark("start")
    n = stream(robot, trajectory, t_base_world, log, tracking=tracking, realtime=realtime,
               on_phase=mark if sim else None)
    if not sim:
        return n, None
    config = protocol.configure(execution, model_preset(robot.physics.model))
    return n, protocol.judge(robot.physics, marks, config, {})


def _check_tracking(robot: Robot, sent: dict, tracking: Tracking, lagging: int, tick: int,
                    phase: str) -> int:
    state = robot.read_state()
    joint_err = np.abs(np.asarray(state["hand_joints"]) - sent["hand_joints"])
    wrist_err = float(np.linalg.norm(np.asarray(state["wrist_position"]) - sent["wrist_position"]))
    if joint_err.max() <= tracking.tolerance and wrist_err <= tracking.wrist_tolerance:
        return 0
    lagging += 1
    if lagging >= tracking.ticks:
        worst = int(np.argmax(joint_err))
        raise TrackingError(
            f"the hand does not follow its commands at tick {tick} ({phase}): joint "
            f"{FINGER_JOINTS[worst]} is {joint_err[worst]:.3f} rad from its command (tolerance "
            f"{tracking.tolerance} rad), wrist {wrist_err * 1000:.1f} mm (tolerance "
            f"{tracking.wrist_tolerance * 1000:.0f} mm), for {lagging} ticks in a row")
    return lagging


__all__ = ["Tracking", "stream", "stream_judged"]
