"""``RecordingRobot``: a fake for tests that records every command and injects faults.

It holds a fixed point cloud (given, e.g. one observed in a simulated scene) and a state that
follows every command exactly (a perfect servo), except for injected faults:

- ``disconnect_at=n``: the n-th command (0-based) finds the link gone: the robot turns
  disconnected and raises :class:`RobotNotConnectedError`; the command is not recorded;
- ``timeout_at=n``: the n-th command is not acknowledged: :class:`RobotTimeoutError`, not
  recorded, the robot stays connected;
- ``stuck_joint=(name, value)``: that finger joint (e.g. ``"ffj1"``) reads ``value`` rad
  whatever it is commanded (commands are still recorded).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from dexgrasp_agents.robot.base import Robot
from dexgrasp_agents.robot.errors import RobotNotConnectedError, RobotTimeoutError
from dexgrasp_agents.robot.safety import SafetyLimits
from dexgrasp_env.errors import InvalidArgumentError, unknown_name
from dexgrasp_env.hand.layout import FINGER_JOINTS


class RecordingRobot(Robot):
    """See the module docstring.

    Args:
        point_cloud: (N, 3) m, base frame: what ``get_observation`` returns.
        initial_state: the :data:`STATE_FEATURES` values at connection.
        disconnect_at, timeout_at, stuck_joint: faults (module docstring).

    Attributes:
        commands: every command transmitted (after the safety limits), in order.
    """

    name = "recording"
    realtime = False

    def __init__(self, point_cloud: np.ndarray, initial_state: Mapping[str, np.ndarray], *,
                 limits: SafetyLimits | None = None, control_rate: float = 20.0,
                 dry_run: bool = False, disconnect_at: int | None = None,
                 timeout_at: int | None = None,
                 stuck_joint: tuple[str, float] | None = None) -> None:
        super().__init__(limits, control_rate, dry_run)
        cloud = np.asarray(point_cloud, float)
        if cloud.ndim != 2 or cloud.shape[1] != 3:
            raise InvalidArgumentError(f"point_cloud must be (N, 3) m, got {cloud.shape}")
        if stuck_joint is not None and stuck_joint[0] not in FINGER_JOINTS:
            raise unknown_name("stuck joint", stuck_joint[0], FINGER_JOINTS)
        self._cloud = cloud
        self._initial = {k: np.asarray(v, float).copy() for k, v in initial_state.items()}
        self.disconnect_at, self.timeout_at, self.stuck_joint = (disconnect_at, timeout_at,
                                                                 stuck_joint)
        self.commands: list[dict[str, np.ndarray]] = []
        self._state: dict[str, np.ndarray] = {}
        self._attempts = 0
        self._connected = False

    @property
    def is_connected(self) -> bool:
        return self._connected

    def _connect(self) -> None:
        self._state = {k: v.copy() for k, v in self._initial.items()}
        self._connected = True

    def _disconnect(self) -> None:
        self._connected = False

    def _read_state(self) -> dict[str, np.ndarray]:
        state = {k: v.copy() for k, v in self._state.items()}
        if self.stuck_joint is not None:
            state["hand_joints"][FINGER_JOINTS.index(self.stuck_joint[0])] = self.stuck_joint[1]
        return state

    def _read_cloud(self) -> np.ndarray:
        return self._cloud.copy()

    def _send(self, action: dict[str, np.ndarray]) -> None:
        attempt, self._attempts = self._attempts, self._attempts + 1
        if attempt == self.disconnect_at:
            self._connected = False
            raise RobotNotConnectedError(f"RecordingRobot: the link dropped at command "
                                         f"{attempt} (injected fault)")
        if attempt == self.timeout_at:
            raise RobotTimeoutError(f"RecordingRobot: command {attempt} was not acknowledged "
                                    "(injected fault)")
        self.commands.append({k: v.copy() for k, v in action.items()})
        self._state.update({k: v.copy() for k, v in action.items()})


__all__ = ["RecordingRobot"]
