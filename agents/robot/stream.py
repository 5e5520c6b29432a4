"""Streaming a :class:`~dexgrasp_agents.robot.trajectory.Trajectory` to a robot, tick by tick.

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
from dataclasses import dataclass

import numpy as np

from dexgrasp_agents.robot.action import action_from_q
from dexgrasp_agents.robot.base import Robot
from dexgrasp_agents.robot.decisions import DecisionLog
from dexgrasp_agents.robot.errors import TrackingError
from dexgrasp_agents.robot.trajectory import FREE_PHASES, Trajectory
from dexgrasp_env.hand.layout import FINGER_JOINTS


@dataclass(frozen=True)
class Tracking:
    """Tracking check settings: rad (fingers), m (wrist), consecutive ticks."""

    tolerance: float = 0.15
    wrist_tolerance: float = 0.02
    ticks: int = 3


def stream(robot: Robot, trajectory: Trajectory, t_base_world: np.ndarray,
           log: DecisionLog | None = None, *, tracking: Tracking | None = Tracking(),
           realtime: bool = False, ticks: slice = slice(None)) -> int:
    """Send the ticks ``ticks`` (default all) of ``trajectory`` (see the module docstring);
    returns the number of ticks sent. Errors from the robot propagate (after the ticks before
    them were logged)."""
    period = 1.0 / trajectory.rate
    start = time.monotonic()
    lagging = 0
    first, stop, _ = ticks.indices(len(trajectory))
    for i in range(first, stop):
        q, phase = trajectory.targets[i], trajectory.phases[i]
        if realtime:
            time.sleep(max(0.0, start + (i - first) * period - time.monotonic()))
        sent = robot.send_action(action_from_q(q, t_base_world))
        if log is not None:
            log.write("command", tick=i, phase=phase, **sent)
        if tracking is not None and phase in FREE_PHASES and not robot.dry_run:
            lagging = _check_tracking(robot, sent, tracking, lagging, i, phase)
    return max(0, stop - first)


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


__all__ = ["Tracking", "stream"]
