"""The ``Robot`` protocol, in LeRobot's conventions: connect / disconnect (or ``with robot:``),
``is_connected``, ``observation_features`` / ``action_features``, ``get_observation()`` and
``send_action()``, which returns what was actually sent after the safety limits.

Adapters implement the underscored hooks only; the base class owns the connection guard, the
safety limits (:class:`~dexgrasp_agents.robot.safety.SafetyLimits`, applied here and nowhere
else) and the dry-run switch, so no adapter can send an unchecked command.
"""

from __future__ import annotations

import abc
from typing import Any, ClassVar

import numpy as np

from dexgrasp_agents.robot.action import (
    ACTION_FEATURES,
    CLOUD_FEATURE,
    STATE_FEATURES,
    validate_action,
)
from dexgrasp_agents.robot.errors import RobotNotConnectedError
from dexgrasp_agents.robot.safety import SafetyLimits
from dexgrasp_env.validation import check_positive


class Robot(abc.ABC):
    """A hand (and arm) commanded at a fixed control rate.

    Args:
        limits: the safety limits every command passes through.
        control_rate: Hz; the tick at which commands are streamed (the per-tick step limits
            scale with it).
        dry_run: commands are checked, clipped, recorded and returned, but never transmitted.

    Observation (``get_observation``): ``point_cloud`` (N, 3) m, base frame, the fused camera
    cloud before segmentation, plus ``read_state()``'s keys. Action (``send_action``): see
    :data:`~dexgrasp_agents.robot.action.ACTION_FEATURES`.
    """

    name: ClassVar[str] = "robot"
    realtime: ClassVar[bool] = True
    """Whether commands must be paced by the wall clock (a real robot) or the adapter advances
    its own clock per command (a simulation, a fake)."""

    def __init__(self, limits: SafetyLimits | None = None, control_rate: float = 20.0,
                 dry_run: bool = False) -> None:
        self.limits = limits if limits is not None else SafetyLimits()
        self.control_rate = check_positive("control_rate", control_rate)
        self.dry_run = bool(dry_run)
        self._last_sent: dict[str, np.ndarray] | None = None

    # --- LeRobot-style surface ----------------------------------------------------------------
    @property
    def observation_features(self) -> dict[str, dict]:
        """Every key of ``get_observation()`` with its shape, unit and frame."""
        return {**CLOUD_FEATURE, **STATE_FEATURES, **self._extra_state_features()}

    @property
    def action_features(self) -> dict[str, dict]:
        """Every key of an action with its shape, unit and frame."""
        return dict(ACTION_FEATURES)

    @property
    @abc.abstractmethod
    def is_connected(self) -> bool:
        """Whether commands and readings can flow."""

    def connect(self) -> None:
        """Open the connection (no-op when connected) and take the current state as the
        reference of the first command's step limit.

        Raises:
            RobotConnectionError: the robot did not answer within the adapter's timeout.
            MissingExtraError: the adapter's optional dependencies are not installed.
        """
        if self.is_connected:
            return
        self._connect()
        state = self._read_state()
        self._last_sent = {k: np.asarray(state[k], float).copy() for k in ACTION_FEATURES}

    def disconnect(self) -> None:
        """Close every link and free its resources; safe to call when already closed or when
        one link was lost (the hooks are idempotent)."""
        self._disconnect()

    def __enter__(self) -> Robot:
        self.connect()
        return self

    def __exit__(self, *exc: object) -> None:
        self.disconnect()

    def get_observation(self) -> dict[str, np.ndarray]:
        """The fused point cloud (base frame) and the joint / wrist state (see the class doc)."""
        self._require_connected("get_observation")
        return {"point_cloud": self._read_cloud(), **self._read_state()}

    def read_state(self) -> dict[str, np.ndarray]:
        """The proprioceptive state only (cheap; no cameras): :data:`STATE_FEATURES` keys."""
        self._require_connected("read_state")
        return self._read_state()

    def send_action(self, action: dict[str, Any]) -> dict[str, Any]:
        """Check ``action`` against the limits and send it (unless ``dry_run``).

        Returns:
            the action actually sent (the :data:`ACTION_FEATURES` keys, after clipping), plus
            ``"clipped"``: the names of the limits that changed it (empty when none did), and
            ``"dry_run"``.

        Raises:
            RobotNotConnectedError: not connected (or the link dropped while sending).
            LimitViolationError: a limit bit and the limits refuse instead of clipping.
            RobotTimeoutError: the robot did not acknowledge within its timeout.
            InvalidArgumentError: a malformed action.
        """
        self._require_connected("send_action")
        requested = validate_action(action)
        sent, clipped = self.limits.apply(requested, self._last_sent, self.control_rate)
        if not self.dry_run:
            self._send(sent)
        self._last_sent = sent
        return {**{k: v.copy() for k, v in sent.items()}, "clipped": clipped,
                "dry_run": self.dry_run}

    # --- adapter hooks ------------------------------------------------------------------------
    @abc.abstractmethod
    def _connect(self) -> None:
        """Open every link; raise RobotConnectionError within the stated timeout."""

    @abc.abstractmethod
    def _disconnect(self) -> None:
        """Close every link still open (idempotent)."""

    @abc.abstractmethod
    def _read_state(self) -> dict[str, np.ndarray]:
        """The measured :data:`STATE_FEATURES` (+ extra) values."""

    @abc.abstractmethod
    def _read_cloud(self) -> np.ndarray:
        """The fused camera cloud (N, 3), base frame, m."""

    @abc.abstractmethod
    def _send(self, action: dict[str, np.ndarray]) -> None:
        """Transmit one checked command and advance one tick."""

    def _extra_state_features(self) -> dict[str, dict]:
        """Adapter-specific state keys (e.g. the arm's joints)."""
        return {}

    def _require_connected(self, what: str) -> None:
        if not self.is_connected:
            raise RobotNotConnectedError(f"{type(self).__name__}.{what}() needs a connected "
                                         "robot; call connect() (or use `with robot:`) first")


__all__ = ["Robot"]
