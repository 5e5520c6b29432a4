"""The hand-target schedule of a grasp execution: the one sequence the simulator runs and the robot
streams.

A :class:`Segment` is one phase's targets: the hand's 22 actuator targets (``q`` layout, m and
rad, world frame) moving from ``start`` to ``end`` over ``duration`` s in one of three shapes:

=========  =========================================================================
shape      targets at the ticks of the phase
=========  =========================================================================
min_jerk   ``start + min_jerk(i / n) (end - start)``, i = 1..n, n = ceil(duration / period)
hold       ``end`` (= ``start``), round(duration / period) ticks
stages     DexGraspBench's 10 piecewise-constant stages (:func:`stage_targets`), each
           held ``duration / 10``
=========  =========================================================================

A :class:`Schedule` is the segments of one execution, in order. The executor
(:class:`~dexgrasp_env.execution.phases.PhaseRunner`) runs each segment in MuJoCo at its control
period; :meth:`Schedule.ticks` samples the same segments at any rate, which is how the robot
pipeline turns the schedule the simulation gate ran into the stream it sends.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from dexgrasp_env.errors import InvalidArgumentError, unknown_name
from dexgrasp_env.hand.layout import NQ
from dexgrasp_env.hand.pose import palm_pose_from_q, q_wrist_from_palm_pose
from dexgrasp_env.rotations import quat_to_mat, slerp

SHAPES = ("min_jerk", "hold", "stages")
N_STAGES = 10
"""DexGraspBench's interpolation stages per staged segment."""
_EPS = 1e-9  # a duration that is a whole number of periods up to rounding has that many ticks


def min_jerk(s: float) -> float:
    """Minimum-jerk blend 10 s^3 - 15 s^4 + 6 s^5 of a phase fraction ``s`` in [0, 1]."""
    s = min(max(s, 0.0), 1.0)
    return s * s * s * (10.0 + s * (-15.0 + 6.0 * s))


def stage_targets(start: np.ndarray, end: np.ndarray, n_stages: int = N_STAGES) -> np.ndarray:
    """DexGraspBench's interpolation targets (n_stages, 22) from ``start`` to ``end`` (22,),
    excluding ``start``: stage i (1..n) is ``i / n`` of the way, linear in the wrist position
    and the finger joints, slerp in the palm orientation. The wrist angles (rad) follow the
    slerp continuously from ``start``'s (each unwrapped to within pi of the stage before), so
    they may end 2 pi away from ``end``'s, at the same orientation."""
    start, end = np.asarray(start, float), np.asarray(end, float)
    quat0, quat1 = palm_pose_from_q(start)[1], palm_pose_from_q(end)[1]
    out = np.empty((n_stages, len(start)))
    previous = start[3:6]
    for i in range(1, n_stages + 1):
        t = i / n_stages
        out[i - 1] = start + t * (end - start)
        angles = q_wrist_from_palm_pose(out[i - 1, :3], quat_to_mat(slerp(quat0, quat1, t)))[3:]
        previous = previous + (angles - previous + np.pi) % (2.0 * np.pi) - np.pi
        out[i - 1, 3:6] = previous
    return out


def ramp_ticks(duration: float, period: float) -> int:
    """Ticks of a ``min_jerk`` segment: ceil(duration / period), at least 1."""
    return max(1, math.ceil(duration / period - _EPS))


@dataclass(frozen=True)
class Segment:
    """One phase of a schedule (see the module docstring).

    Attributes:
        phase: the phase's name (``"approach"``, ``"squeeze"``, ``"lift"`` ...).
        start, end: (22,) hand targets (m, rad, ``q`` layout, world) at the phase's start and end.
        duration: s.
        shape: one of :data:`SHAPES`.
    """

    phase: str
    start: np.ndarray
    end: np.ndarray
    duration: float
    shape: str = "min_jerk"

    def __post_init__(self) -> None:
        if self.shape not in SHAPES:
            raise unknown_name("segment shape", self.shape, SHAPES)
        if not self.duration >= 0:
            raise InvalidArgumentError(f"segment {self.phase!r}: duration must be >= 0 s, got "
                                       f"{self.duration!r}")
        object.__setattr__(self, "start", np.array(self.start, float))
        object.__setattr__(self, "end", np.array(self.end, float))

    def ticks(self, period: float) -> np.ndarray:
        """(n, 22) the targets at this segment's ticks, one every ``period`` s (module
        docstring); a ``hold`` shorter than half a period has none."""
        if self.shape == "min_jerk":
            n = ramp_ticks(self.duration, period)
            s = np.array([min_jerk(i / n) for i in range(1, n + 1)])[:, None]
            return self.start + s * (self.end - self.start)
        if self.shape == "hold":
            return np.repeat(self.end[None], max(0, round(self.duration / period)), axis=0)
        stage = self.duration / N_STAGES
        counts = np.diff([round(i * stage / period) for i in range(N_STAGES + 1)])
        return np.repeat(stage_targets(self.start, self.end), counts, axis=0)


@dataclass(frozen=True)
class Schedule:
    """The segments of one execution, in order (module docstring)."""

    segments: tuple[Segment, ...]

    @property
    def phases(self) -> tuple[str, ...]:
        """The segments' phase names, in order."""
        return tuple(s.phase for s in self.segments)

    def ticks(self, period: float) -> tuple[np.ndarray, tuple[str, ...]]:
        """The targets (T, 22) at every tick, one every ``period`` s, and each tick's phase."""
        if not period > 0:
            raise InvalidArgumentError(f"period must be > 0 s, got {period!r}")
        parts = [s.ticks(period) for s in self.segments]
        names = tuple(s.phase for s, p in zip(self.segments, parts) for _ in range(len(p)))
        targets = np.concatenate(parts) if parts else np.empty((0, NQ))
        return targets, names


__all__ = ["N_STAGES", "SHAPES", "Schedule", "Segment", "min_jerk", "ramp_ticks",
           "stage_targets"]
