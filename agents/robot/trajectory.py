"""A grasp plan as the open-loop stream of hand targets the robot executes, one per tick.

The phases and their shapes are the simulator's (:mod:`dexgrasp_env.execution`), built from its
own functions: the pre-grasp (:func:`~dexgrasp_env.hand.approach.pregrasp_configuration` or the
plan's), the two approach segments (:func:`~dexgrasp_env.hand.approach.approach_path`), the
minimum-jerk blend (:func:`~dexgrasp_env.execution.phases.min_jerk`), the squeeze target
``theta* + k J^T f`` (:func:`~dexgrasp_env.execution.bench.planned_squeeze`, Jacobians at the
planned ``q``, default forces when the plan has none) and the lift height rule
(:data:`~dexgrasp_env.execution.lift.MIN_RISE`). Added in front is ``transfer``, a minimum-jerk
move from where the hand is to the pre-grasp (the simulator teleports the hand there instead).

=========  ============================================================  ==================
phase      targets                                                       duration (s)
=========  ============================================================  ==================
transfer   current -> pre-grasp                                          from the distance
approach   pre-grasp -> wrist at q, fingers at the pre-shape            ``approach_time``
close      -> q                                                          ``close_time``
squeeze    q -> q + k J^T f (fingers)                                    ``squeeze_time``
settle     hold                                                          ``settle_time``
lift       wrist z -> max(lift_height, z + MIN_RISE)                     ``lift_time``
hold       hold                                                          ``hold_time``
=========  ============================================================  ==================
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from dexgrasp_env.execution import ExecutionConfig
from dexgrasp_env.execution.approach import clip_to_limits
from dexgrasp_env.execution.bench import planned_squeeze
from dexgrasp_env.execution.lift import MIN_RISE
from dexgrasp_env.execution.phases import min_jerk
from dexgrasp_env.hand.approach import approach_path, pregrasp_configuration
from dexgrasp_env.plan import GraspPlan
from dexgrasp_env.sim.physics import Physics
from dexgrasp_env.validation import check_positive

PHASES = ("transfer", "approach", "close", "squeeze", "settle", "lift", "hold")
FREE_PHASES = ("transfer", "approach")
"""Phases without intended contact: joint tracking is checked in them."""


@dataclass(frozen=True)
class Trajectory:
    """Hand targets (T, 22) world frame (design ``q`` layout), one per tick at ``rate`` Hz,
    the phase of each tick (T,), and the squeeze forces (3, 3) N it was built with."""

    targets: np.ndarray
    phases: tuple[str, ...]
    rate: float
    forces: np.ndarray

    def __len__(self) -> int:
        return len(self.phases)

    def phase_slice(self, phase: str) -> slice:
        """The ticks of ``phase`` (phases are contiguous)."""
        idx = [i for i, p in enumerate(self.phases) if p == phase]
        return slice(idx[0], idx[-1] + 1) if idx else slice(0, 0)


def ramp(start: np.ndarray, end: np.ndarray, duration: float, rate: float) -> np.ndarray:
    """(n, 22) minimum-jerk samples from ``start`` (excluded) to ``end`` (included), one per
    tick, n = ceil(duration x rate) (the simulator's ramp)."""
    n = max(1, math.ceil(duration * rate - 1e-9))
    s = np.array([min_jerk(i / n) for i in range(1, n + 1)])[:, None]
    return np.asarray(start, float) + s * (np.asarray(end, float) - np.asarray(start, float))


def hold(target: np.ndarray, duration: float, rate: float) -> np.ndarray:
    """(n, 22) copies of ``target``, n = round(duration x rate)."""
    return np.repeat(np.asarray(target, float)[None], max(0, round(duration * rate)), axis=0)


def transfer_time(start: np.ndarray, end: np.ndarray, speed: float, angular_speed: float,
                  minimum: float = 0.5) -> float:
    """Duration (s) of a minimum-jerk move whose peak wrist speed (1.875 x mean) stays under
    ``speed`` m/s and peak joint speed under ``angular_speed`` rad/s."""
    d = np.abs(np.asarray(end, float) - np.asarray(start, float))
    return max(minimum, 1.875 * float(np.linalg.norm(d[:3])) / speed,
               1.875 * float(d[3:].max()) / angular_speed)


def grasp_trajectory(plan: GraspPlan, start: np.ndarray, physics: Physics,
                     config: ExecutionConfig, rate: float, transfer_speed: float = 0.15,
                     transfer_angular_speed: float = 1.0) -> Trajectory:
    """The tick-by-tick targets of ``plan`` from the hand at ``start`` (22,) (see the module
    docstring).

    Args:
        physics: a scene with the hand (for joint limits, servo gains and pad Jacobians; its
            state is not changed); the squeeze uses ``config.squeeze_gain_kp`` (None = the
            scene's physics preset's) and ``config.default_force``.
        rate: Hz; transfer_speed (m/s), transfer_angular_speed (rad/s): transfer peak speeds.
    """
    from dexgrasp_env.sim.presets import model_preset

    rate = check_positive("rate", rate)
    config = config.for_preset(model_preset(physics.model))
    action = plan.action()
    q = clip_to_limits(physics, np.asarray(action["q"], float))[0]
    pre = (np.asarray(action["pregrasp_q"], float) if "pregrasp_q" in action
           else pregrasp_configuration(q, config.pregrasp_backoff))
    pre = clip_to_limits(physics, pre)[0]
    mid = approach_path(pre, q, n_approach=1, n_close=1)[1]
    squeezed, forces = planned_squeeze(physics, q, np.asarray(action["contact_forces"], float),
                                       config)
    z_max = physics.model.jnt_range[physics.index.hand_joints[2], 1]
    lifted = squeezed.copy()
    lifted[2] = min(max(config.lift_height, squeezed[2] + MIN_RISE), z_max)
    start = np.asarray(start, float)
    segments = [
        ("transfer", ramp(start, pre, transfer_time(start, pre, transfer_speed,
                                                    transfer_angular_speed), rate)),
        ("approach", ramp(pre, mid, config.approach_time, rate)),
        ("close", ramp(mid, q, config.close_time, rate)),
        ("squeeze", ramp(q, squeezed, config.squeeze_time, rate)),
        ("settle", hold(squeezed, config.settle_time, rate)),
        ("lift", ramp(squeezed, lifted, config.lift_time, rate)),
        ("hold", hold(lifted, config.hold_time, rate)),
    ]
    targets = np.concatenate([s for _, s in segments])
    phases = tuple(name for name, s in segments for _ in range(len(s)))
    return Trajectory(targets, phases, rate, forces)


__all__ = ["FREE_PHASES", "PHASES", "Trajectory", "grasp_trajectory", "hold", "ramp",
           "transfer_time"]
