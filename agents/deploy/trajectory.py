"""A validated plan as the open-loop stream of hand targets the robot executes, one per tick.

The targets are the simulation gate's: the hand-target schedule the executor ran for the plan in
``DexGrasp-v0`` (``env.last_schedule``, :class:`dexgrasp_env.execution.Schedule`: for ``lift``
the phases approach, close, squeeze, settle, lift, hold with the end targets the simulation
computed, the squeeze scaled by the grip as simulated), sampled at the robot's control rate by
the same :meth:`Schedule.ticks` the executor's segments are defined by. Added in front is
``transfer``, a minimum-jerk move from where the hand is to the schedule's first target (the
pre-grasp; the simulator teleports the hand there instead).

=========  ============================================================  ==================
phase      targets                                                       duration (s)
=========  ============================================================  ==================
transfer   current -> pre-grasp                                          from the distance
...        the executor's segments, in order                             as simulated
=========  ============================================================  ==================
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.execution import Schedule, Segment
from dexgrasp_env.validation import check_positive

FREE_PHASES = ("transfer", "approach")
"""Phases without intended contact: joint tracking is checked in them."""


@dataclass(frozen=True)
class Trajectory:
    """Hand targets (T, 22) world frame (design ``q`` layout), one per tick at ``rate`` Hz,
    the phase of each tick (T,), the squeeze forces (3, 3) N it was built with, and the
    schedule it samples (``transfer`` first)."""

    targets: np.ndarray
    phases: tuple[str, ...]
    rate: float
    forces: np.ndarray
    schedule: Schedule

    def __len__(self) -> int:
        return len(self.phases)

    def phase_slice(self, phase: str) -> slice:
        """The ticks of ``phase`` (phases are contiguous)."""
        idx = [i for i, p in enumerate(self.phases) if p == phase]
        return slice(idx[0], idx[-1] + 1) if idx else slice(0, 0)


def transfer_time(start: np.ndarray, end: np.ndarray, speed: float, angular_speed: float,
                  minimum: float = 0.5) -> float:
    """Duration (s) of a minimum-jerk move whose peak wrist speed (1.875 x mean) stays under
    ``speed`` m/s and peak joint speed under ``angular_speed`` rad/s."""
    d = np.abs(np.asarray(end, float) - np.asarray(start, float))
    return max(minimum, 1.875 * float(np.linalg.norm(d[:3])) / speed,
               1.875 * float(d[3:].max()) / angular_speed)


def robot_trajectory(schedule: Schedule, start: np.ndarray, rate: float, forces: np.ndarray,
                     transfer_speed: float = 0.15,
                     transfer_angular_speed: float = 1.0) -> Trajectory:
    """The tick-by-tick targets of ``schedule`` (the executor's) from the hand at ``start``
    (22,, world), at ``rate`` Hz (see the module docstring).

    Args:
        forces: (3, 3) N the squeeze the schedule was built with (``info["squeeze_forces"]``).
        transfer_speed (m/s), transfer_angular_speed (rad/s): transfer peak speeds.

    Raises:
        InvalidArgumentError: an empty schedule, or a non-positive rate.
    """
    rate = check_positive("rate", rate)
    if not schedule.segments:
        raise InvalidArgumentError("the schedule has no segments: nothing to stream")
    start = np.asarray(start, float)
    pre = schedule.segments[0].start
    transfer = Segment("transfer", start, pre,
                       transfer_time(start, pre, transfer_speed, transfer_angular_speed))
    full = Schedule((transfer, *schedule.segments))
    targets, phases = full.ticks(1.0 / rate)
    return Trajectory(targets, phases, rate, np.asarray(forces, float), full)


__all__ = ["FREE_PHASES", "Trajectory", "robot_trajectory", "transfer_time"]
