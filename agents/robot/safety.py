"""Safety limits, applied in one place (:meth:`SafetyLimits.apply`) to every command of every
robot adapter before it leaves the process.

Checked in this order, each against the previous command actually sent (or, for the first, the
state read when the robot connected):

1. finger joint limits (rad) -> clip into ``[joint_lower, joint_upper]``;
2. the workspace box (m, base frame) -> clip the wrist position into it;
3. the step per tick: every finger joint moves at most ``min(max_joint_step,
   max_joint_velocity / rate)`` rad, the wrist at most ``min(max_wrist_step, max_wrist_speed /
   rate)`` m (along the straight line) and ``min(max_wrist_rotation_step,
   max_wrist_angular_speed / rate)`` rad (along the slerp) from the previous command.

With ``on_violation="clip"`` (default) the clipped command is sent and the names of the limits
that bit are returned; with ``"raise"`` a :class:`LimitViolationError` is raised and nothing is
sent. Clipping keeps a command inside the limits because each box is convex and the step clip
moves the target towards a previous command that was already inside.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from dexgrasp_agents.robot.errors import LimitViolationError
from dexgrasp_env.errors import InvalidArgumentError, unknown_name
from dexgrasp_env.hand import joint_limits
from dexgrasp_env.hand.layout import FINGER_JOINTS
from dexgrasp_env.rotations import quat_angle, slerp

ON_VIOLATION = ("clip", "raise")


def _default_lower() -> tuple[float, ...]:
    return tuple(float(v) for v in joint_limits()[6:, 0])


def _default_upper() -> tuple[float, ...]:
    return tuple(float(v) for v in joint_limits()[6:, 1])


@dataclass(frozen=True)
class SafetyLimits:
    """Every limit a command must satisfy (see the module docstring).

    Attributes:
        joint_lower, joint_upper: (16,) finger joint limits (rad), ffj0..thj3; default the
            hand model's.
        workspace_lower, workspace_upper: (3,) corners (m, base frame) of the box the wrist
            (palm origin) must stay in.
        max_joint_step: rad per tick, each finger joint; max_joint_velocity: rad/s.
        max_wrist_step: m per tick; max_wrist_speed: m/s.
        max_wrist_rotation_step: rad per tick; max_wrist_angular_speed: rad/s.
        on_violation: ``"clip"`` or ``"raise"``.
    """

    joint_lower: tuple[float, ...] = field(default_factory=_default_lower)
    joint_upper: tuple[float, ...] = field(default_factory=_default_upper)
    workspace_lower: tuple[float, float, float] = (-0.6, -0.6, 0.02)
    workspace_upper: tuple[float, float, float] = (0.6, 0.6, 0.75)
    max_joint_step: float = 0.25
    max_joint_velocity: float = 5.0
    max_wrist_step: float = 0.03
    max_wrist_speed: float = 0.6
    max_wrist_rotation_step: float = 0.2
    max_wrist_angular_speed: float = 3.0
    on_violation: str = "clip"

    def __post_init__(self) -> None:
        for name in ("joint_lower", "joint_upper", "workspace_lower", "workspace_upper"):
            object.__setattr__(self, name, tuple(float(v) for v in getattr(self, name)))
        lo, hi = np.array(self.joint_lower), np.array(self.joint_upper)
        if lo.shape != (16,) or hi.shape != (16,) or np.any(lo > hi):
            raise InvalidArgumentError(f"joint_lower / joint_upper must be 16 values each with "
                                       f"lower <= upper, got {lo.tolist()} / {hi.tolist()}")
        wlo, whi = np.array(self.workspace_lower), np.array(self.workspace_upper)
        if wlo.shape != (3,) or whi.shape != (3,) or np.any(wlo >= whi):
            raise InvalidArgumentError(f"workspace box must be (3,) corners with lower < upper, "
                                       f"got {wlo.tolist()} / {whi.tolist()}")
        for name in ("max_joint_step", "max_joint_velocity", "max_wrist_step", "max_wrist_speed",
                     "max_wrist_rotation_step", "max_wrist_angular_speed"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise InvalidArgumentError(f"SafetyLimits.{name} must be finite and > 0, got "
                                           f"{value!r}")
        if self.on_violation not in ON_VIOLATION:
            raise unknown_name("on_violation", self.on_violation, ON_VIOLATION)

    def step_limits(self, rate: float) -> tuple[float, float, float]:
        """The per-tick bounds (finger rad, wrist m, wrist rad) at ``rate`` Hz."""
        return (min(self.max_joint_step, self.max_joint_velocity / rate),
                min(self.max_wrist_step, self.max_wrist_speed / rate),
                min(self.max_wrist_rotation_step, self.max_wrist_angular_speed / rate))

    def apply(self, action: dict[str, np.ndarray], previous: dict[str, np.ndarray],
              rate: float) -> tuple[dict[str, np.ndarray], tuple[str, ...]]:
        """The command to send for the validated ``action`` after ``previous`` (the last command
        sent, same keys) at ``rate`` Hz, and the names of the limits that changed it, e.g.
        ``"joint_limit:ffj1"``, ``"workspace:z"``, ``"joint_step:thj0"``, ``"wrist_step"``,
        ``"wrist_rotation_step"``.

        Raises:
            LimitViolationError: a limit bit and ``on_violation == "raise"``.
        """
        joint_step, wrist_step, rot_step = self.step_limits(rate)
        violations: list[str] = []
        joints = self._clip_joints(action["hand_joints"], previous["hand_joints"], joint_step,
                                   violations)
        pos = self._clip_position(action["wrist_position"], previous["wrist_position"],
                                  wrist_step, violations)
        quat = np.asarray(action["wrist_quaternion"], float)
        angle = quat_angle(previous["wrist_quaternion"], quat)
        if angle > rot_step + 1e-12:
            quat = slerp(previous["wrist_quaternion"], quat, rot_step / angle)
            violations.append("wrist_rotation_step")
        if violations and self.on_violation == "raise":
            raise LimitViolationError(f"command violates the safety limits {violations} "
                                      f"(requested {_jsonable(action)}); on_violation='raise' "
                                      "refuses it")
        return {"hand_joints": joints, "wrist_position": pos, "wrist_quaternion": quat}, \
            tuple(violations)

    def _clip_joints(self, target: np.ndarray, previous: np.ndarray, step: float,
                     violations: list[str]) -> np.ndarray:
        lo, hi = np.array(self.joint_lower), np.array(self.joint_upper)
        inside = np.clip(target, lo, hi)
        violations += [f"joint_limit:{FINGER_JOINTS[i]}"
                       for i in np.flatnonzero(np.abs(inside - target) > 1e-12)]
        prev = np.clip(np.asarray(previous, float), lo, hi)
        out = np.clip(inside, prev - step, prev + step)
        violations += [f"joint_step:{FINGER_JOINTS[i]}"
                       for i in np.flatnonzero(np.abs(out - inside) > 1e-12)]
        return out

    def _clip_position(self, target: np.ndarray, previous: np.ndarray, step: float,
                       violations: list[str]) -> np.ndarray:
        lo, hi = np.array(self.workspace_lower), np.array(self.workspace_upper)
        inside = np.clip(target, lo, hi)
        violations += [f"workspace:{'xyz'[i]}"
                       for i in np.flatnonzero(np.abs(inside - target) > 1e-12)]
        prev = np.clip(np.asarray(previous, float), lo, hi)
        delta = inside - prev
        dist = float(np.linalg.norm(delta))
        if dist > step + 1e-12:
            violations.append("wrist_step")
            return prev + delta * (step / dist)
        return inside


def _jsonable(action: dict[str, np.ndarray]) -> dict[str, list[float]]:
    return {k: np.round(np.asarray(v, float), 5).tolist() for k, v in action.items()}


__all__ = ["ON_VIOLATION", "SafetyLimits"]
