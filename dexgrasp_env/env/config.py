"""Every setting of :class:`dexgrasp_env.env.DexGraspEnv`, validated once at construction."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from dexgrasp_env.env.placement import DEFAULT_XY_RANGE, DEFAULT_YAW_RANGE
from dexgrasp_env.errors import InvalidArgumentError, unknown_name
from dexgrasp_env.validation import check_positive
from dexgrasp_env.execution import ExecutionConfig, list_protocols
from dexgrasp_env.hand import DEFAULT_HAND, HandSpec, resolve_hand
from dexgrasp_env.sim.presets import PHYSICS_PRESETS
from dexgrasp_env.sim.arena import CAMERA_SIZE

POINT_CLOUD_MODES = ("cameras", "surface")


@dataclass(frozen=True)
class EnvConfig:
    """Settings of ``DexGrasp-v0`` (the env's keyword arguments; see its docstring).

    Attributes:
        protocol: evaluation protocol, a registered name
            (:func:`dexgrasp_env.execution.list_protocols`).
        hand: a registered hand name (``dexgrasp_env.list_hands()``) or a
            :class:`~dexgrasp_env.hand.HandSpec`; physics: the scene's physics preset.
        n_points: points per observed cloud; point_cloud_mode: ``"cameras"`` or ``"surface"``.
        point_noise: std (m) of Gaussian noise on every observed point.
        object_path: a mesh file to use instead of a catalog object (needs ``object_mass``).
        object_mass: kg, overriding the catalog mass.
        record_video: keep the frames of the last executed episode.
        camera_size, render_size: (width, height) px of the depth cameras and of render().
        yaw_range (rad), xy_range (m): half-widths of the uniform placement yaw and offset.
        settle_time: s simulated after placing the object, before observing.
        execution_config: timings and thresholds of the executed grasp.
    """

    protocol: str = "lift"
    hand: str | HandSpec = DEFAULT_HAND
    physics: str = "default"
    n_points: int = 1024
    point_cloud_mode: str = "cameras"
    point_noise: float = 0.0
    object_path: str | None = None
    object_mass: float | None = None
    record_video: bool = False
    camera_size: tuple[int, int] = CAMERA_SIZE
    render_size: tuple[int, int] = (640, 480)
    yaw_range: float = DEFAULT_YAW_RANGE
    xy_range: float = DEFAULT_XY_RANGE
    settle_time: float = 0.5
    execution_config: ExecutionConfig = field(default_factory=ExecutionConfig)

    def __post_init__(self) -> None:
        for name, value, choices in (
            ("protocol", self.protocol, list_protocols()),
            ("physics preset", self.physics, PHYSICS_PRESETS),
            ("point cloud mode", self.point_cloud_mode, POINT_CLOUD_MODES),
        ):
            if value not in choices:
                raise unknown_name(name, value, choices)
        resolve_hand(self.hand)  # an unknown hand fails here, naming the registered ones
        check_positive("n_points", self.n_points, integer=True)
        for name in ("point_noise", "yaw_range", "xy_range", "settle_time"):
            check_positive(name, getattr(self, name), allow_zero=True)
        if not isinstance(self.execution_config, ExecutionConfig):
            raise InvalidArgumentError(
                f"execution_config must be an ExecutionConfig, got "
                f"{type(self.execution_config).__name__}"
            )


__all__ = ["POINT_CLOUD_MODES", "EnvConfig"]
