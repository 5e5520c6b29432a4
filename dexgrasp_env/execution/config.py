"""Every setting of the scripted grasp execution, in one frozen dataclass."""

from __future__ import annotations

from dataclasses import dataclass

from dexgrasp_env.errors import InvalidArgumentError

@dataclass(frozen=True)
class ExecutionConfig:
    """Timings (s of sim time), distances (m), forces (N) and thresholds of grasp execution.

    Attributes:
        approach_time: move from the pre-grasp to the planned wrist pose, fingers open.
        close_time: fingers from open to the planned joints.
        squeeze_time: fingers from planned to squeezed targets.
        settle_time: hold the squeezed grasp before lifting / pushing.
        lift_time: wrist rise to ``lift_height``; hold_time: hold it there.
        pregrasp_backoff: distance (m) backed off along the approach direction (palm normal).
        squeeze_gain_kp: k x kp (unitless) of the squeeze ``theta <- theta + k J^T f``, with kp
            each finger servo's stiffness read from the model (10 N m / rad for the built-in
            hand). 1 would exactly produce f against a rigid contact; the compliant pads absorb
            part of the motion, so the default is 3.5 (3-4 delivered the planned force in a
            pinch; see docs/physics.md).
        default_force: magnitude (N) of each pad's push towards the pads' centroid when the plan
            carries no forces.
        lift_height: wrist (palm origin) height above the table at the end of the lift (m).
        lift_ratio: success needs the object to rise by this fraction of the wrist's rise.
        control_period: interval (s) between controller updates (mj_step runs in between).
        push_accel: push force = mass x push_accel (m/s^2) in six_direction.
        push_time: duration (s) of each push; push_mass: mass (kg) override during the
            push test (DexGraspBench uses 0.1 kg, so 1 N); None = the object's real mass.
        max_push_displacement (m), max_push_rotation (rad): six_direction thresholds.
        max_pregrasp_penetration: DexGraspBench fails a plan whose planned configuration
            penetrates the object by more than this (m) (checked in six_direction only).
    """

    approach_time: float = 0.8
    close_time: float = 0.6
    squeeze_time: float = 0.4
    settle_time: float = 0.3
    lift_time: float = 2.0
    hold_time: float = 1.0
    pregrasp_backoff: float = 0.1
    squeeze_gain_kp: float = 3.5
    default_force: float = 4.0
    lift_height: float = 0.43
    lift_ratio: float = 0.8
    control_period: float = 0.02
    push_accel: float = 10.0
    push_time: float = 2.0
    push_mass: float | None = None
    max_push_displacement: float = 0.05
    max_push_rotation: float = 0.2617993877991494  # 15 degrees
    max_pregrasp_penetration: float = 0.01

    def __post_init__(self) -> None:
        for name, value in vars(self).items():
            if value is None:
                continue
            if not (value == value) or value < 0:  # NaN or negative
                raise InvalidArgumentError(f"ExecutionConfig.{name} must be >= 0, got {value}")
        if self.control_period <= 0:
            raise InvalidArgumentError(f"control_period must be > 0 s, got {self.control_period}")
        if self.push_mass is not None and self.push_mass <= 0:
            raise InvalidArgumentError(f"push_mass must be > 0 kg or None, got {self.push_mass}")


__all__ = ["ExecutionConfig"]
