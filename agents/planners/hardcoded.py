"""The paper's hardcoded baseline: a fixed top-down tripod placed from point-cloud statistics.

Wrist (palm origin) position: ``x, y = mean(x_i, y_i) + R(yaw) [x_off, y_off]``,
``z = max z_i + z_off``; yaw aligns the finger direction (palm +z) with the short principal axis
of the cloud's x-y projection, so the thumb (one side) and index + middle (other side) close
across it. The finger joints are fixed (:data:`TRIPOD_FINGERS`): they put the pads 4 mm inside
the faces of a 5 cm wide block, thumb at the centre line, index and middle 2 cm either side; the
offsets centre that pinch on the cloud, 7.7 cm below its highest point (palm origin 4.5 cm above
it). How these values were chosen: docs/planners.md, "Calibration notes".
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.hand import DEFAULT_HAND, HandSpec, resolve_hand
from dexgrasp_env.hand.layout import RING_CLEAR
from dexgrasp_env.plan import GraspPlan

TRIPOD_FINGERS = np.array([-0.005, 1.160, 0.388, 0.300,  # index ffj0..3 (rad)
                           0.038, 1.178, 0.390, 0.297,   # middle
                           *RING_CLEAR,                  # ring, held clear
                           1.342, 0.436, 0.242, 0.566])  # thumb
"""Finger joints (16,) rad of the tuned tripod."""
TRIPOD_HANDS = ("allegro", "menagerie")
"""The hands the tripod was tuned for (the Allegro's joint roles and link lengths)."""


@dataclass(frozen=True)
class HardcodedPlanner:
    """Top-down tripod baseline (paper, appendix "Hardcoded Baseline Design").

    Attributes:
        offset: (x_off, y_off, z_off) m; x along the fingers, y lateral (thumb side +), in the
            yaw-rotated hand frame; z above the highest cloud point.
        fingers: (16,) fixed finger joints (rad).
        hand: the hand; the tuned tripod is the Allegro's (:data:`TRIPOD_HANDS`), another hand
            is refused unless ``fingers`` is given for it.
    """

    offset: tuple[float, float, float] = (0.002, -0.025, 0.045)
    fingers: np.ndarray | None = None
    name: str = "hardcoded"
    hand: str | HandSpec = DEFAULT_HAND

    def __post_init__(self) -> None:
        spec = resolve_hand(self.hand)
        if self.fingers is None:
            if spec.name not in TRIPOD_HANDS:
                raise InvalidArgumentError(
                    f"the hardcoded tripod is tuned for the hands {', '.join(TRIPOD_HANDS)}, not "
                    f"{spec.name!r}; pass fingers= ({spec.nq - 6},) rad for it")
            object.__setattr__(self, "fingers", TRIPOD_FINGERS.copy())
        object.__setattr__(self, "_nq", spec.nq)

    def plan(self, observation: Mapping[str, np.ndarray], rng: np.random.Generator) -> GraspPlan:
        """Plan from ``observation["point_cloud"]`` (N, 3) world frame (m); ``rng`` unused
        (the baseline is deterministic)."""
        cloud = _cloud(observation)
        yaw = short_axis_yaw(cloud[:, :2])
        c, s = np.cos(yaw), np.sin(yaw)
        x_off, y_off, z_off = self.offset
        q = np.zeros(self._nq)
        q[0:2] = cloud[:, :2].mean(axis=0) + np.array([c * x_off - s * y_off,
                                                      s * x_off + c * y_off])
        q[2] = cloud[:, 2].max() + z_off
        q[3] = yaw
        q[6:] = self.fingers
        return GraspPlan(q=q, planner=self.name)


def short_axis_yaw(xy: np.ndarray) -> float:
    """Yaw (rad, in (-pi/2, pi/2]) of the short principal axis of points ``xy`` (N, 2)."""
    centred = xy - xy.mean(axis=0)
    _, vecs = np.linalg.eigh(centred.T @ centred)
    short = vecs[:, 0]  # eigh sorts eigenvalues ascending
    yaw = float(np.arctan2(short[1], short[0]))
    if yaw > np.pi / 2:
        yaw -= np.pi
    elif yaw <= -np.pi / 2:
        yaw += np.pi
    return yaw


def _cloud(observation: Mapping[str, np.ndarray]) -> np.ndarray:
    if "point_cloud" not in observation:
        raise InvalidArgumentError(f"observation needs 'point_cloud' (N, 3); got keys "
                                   f"{sorted(observation)}")
    cloud = np.asarray(observation["point_cloud"], dtype=float)
    if cloud.ndim != 2 or cloud.shape[1] != 3 or cloud.shape[0] < 3:
        raise InvalidArgumentError(f"point_cloud must be (N >= 3, 3), got shape {cloud.shape}")
    cloud = cloud[np.all(np.isfinite(cloud), axis=1)]
    if cloud.shape[0] < 3:
        raise InvalidArgumentError("point_cloud has fewer than 3 finite points")
    return cloud


__all__ = ["TRIPOD_FINGERS", "HardcodedPlanner", "short_axis_yaw"]
