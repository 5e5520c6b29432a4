"""Every setting of the robot pipeline in one frozen dataclass, loadable from YAML or JSON.

The file (``dexgrasp-plan --config robot.yaml``) mirrors :class:`RobotConfig`: top-level keys are
its fields, ``limits`` holds :class:`~dexgrasp_agents.robot.safety.SafetyLimits` fields,
``execution`` :class:`~dexgrasp_env.execution.ExecutionConfig` fields (phase timings, squeeze,
lift) and ``franka_allegro`` :class:`FrankaAllegroConfig` fields. Unknown keys are refused.
docs/robot.md has a complete example.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np

from dexgrasp_agents.robot.frames import as_transform
from dexgrasp_agents.robot.safety import SafetyLimits
from dexgrasp_env.env.assets import OBJECT_MASS_RANGE
from dexgrasp_env.errors import AssetError, InvalidArgumentError, unknown_name
from dexgrasp_env.execution import ExecutionConfig, list_protocols
from dexgrasp_env.perception import PerceptionConfig
from dexgrasp_env.validation import check_positive

Box = tuple[tuple[float, float, float], tuple[float, float, float]]


@dataclass(frozen=True)
class FrankaAllegroConfig:
    """Links and transforms of the Franka + Allegro adapter (docs/robot.md).

    Attributes:
        arm_host: the Franka's FCI IP address.
        ros_host, ros_port: the rosbridge websocket server the Allegro driver is reachable by.
        hand_command_topic, hand_state_topic: the driver's ``sensor_msgs/JointState`` topics.
        calibration: path of the camera calibration file (YAML or JSON).
        t_flange_palm: (4, 4) the hand-mount transform, the palm frame in the arm's flange
            frame (required: measure it for your adapter plate).
        connect_timeout: s allowed to each link (arm, ROS bridge, every camera) to connect.
        state_timeout: s to wait for the hand's first joint state and each camera frame.
        relative_dynamics_factor: franky's velocity / acceleration / jerk scale, (0, 1].
    """

    arm_host: str = "172.16.0.2"
    ros_host: str = "localhost"
    ros_port: int = 9090
    hand_command_topic: str = "/allegroHand_0/joint_cmd"
    hand_state_topic: str = "/allegroHand_0/joint_states"
    calibration: str | None = None
    t_flange_palm: tuple[tuple[float, ...], ...] | None = None
    connect_timeout: float = 5.0
    state_timeout: float = 1.0
    relative_dynamics_factor: float = 0.1

    def __post_init__(self) -> None:
        check_positive("franka_allegro.connect_timeout", self.connect_timeout)
        check_positive("franka_allegro.state_timeout", self.state_timeout)
        if not 0 < self.relative_dynamics_factor <= 1:
            raise InvalidArgumentError(f"franka_allegro.relative_dynamics_factor must be in "
                                       f"(0, 1], got {self.relative_dynamics_factor!r}")
        if self.t_flange_palm is not None:
            t = as_transform("franka_allegro.t_flange_palm", self.t_flange_palm)
            object.__setattr__(self, "t_flange_palm", tuple(map(tuple, t.tolist())))


@dataclass(frozen=True)
class RobotConfig:
    """The pipeline's settings (see the module docstring for the file format).

    Attributes:
        control_rate: Hz at which commands are streamed (the paper: 20).
        protocol: the simulation gate's protocol: a registered protocol that runs on a robot
            (:func:`dexgrasp_env.execution.list_protocols` with ``on_robot=True``; ``lift``).
        execution: phase timings, squeeze gain (k x kp) and default force, lift height.
        limits: the safety limits.
        t_base_world: (4, 4) the planning frame (z up, table top at z = 0) in the base frame.
        crop: ((x, y, z) min, (x, y, z) max) m, planning frame: the segmentation crop box.
        table_height: m, planning frame; None fits the table plane by RANSAC.
        table_tolerance: m; points this close to the table plane (or under it) are table
            (``segment_object``'s ``plane_tol``). 1 cm: with 2 mm depth noise, the 4 mm of
            ``segment_object``'s default left 1,300 table points scattered over the crop box
            (tomato soup can, seed 0) and the model spanned the box; the object's lowest
            centimetre that goes with them is restored by the table footprint
            (:func:`dexgrasp_env.perception.perceive`).
        assumed_object_mass: kg: the object's mass when the task knows it (the planner then
            certifies for it and the simulation gate lifts it); None = unknown: the planner
            states the capacity its plan holds and the gate lifts that.
        max_plans: plans tried before giving up.
        transfer_speed: m/s peak wrist speed of the move from the current pose to the pre-grasp.
        tracking_tolerance: rad; tracking_wrist_tolerance: m; tracking_ticks: a joint (or the
            wrist) farther than this from its command for this many consecutive ticks of free
            motion (transfer, approach) aborts with TrackingError.
        max_cloud_points: the fused cloud is subsampled to at most this many points.
        smoothing_neighbours: k of the neighbour-mean denoising of the segmented cloud
            (:mod:`dexgrasp_env.perception.denoise`); 0 or 1 = off.
        franka_allegro: the real adapter's links.
    """

    control_rate: float = 20.0
    protocol: str = "lift"
    execution: ExecutionConfig = field(default_factory=ExecutionConfig)
    limits: SafetyLimits = field(default_factory=SafetyLimits)
    t_base_world: tuple[tuple[float, ...], ...] = tuple(map(tuple, np.eye(4).tolist()))
    crop: Box = ((-0.3, -0.3, -0.05), (0.3, 0.3, 0.6))
    table_height: float | None = 0.0
    table_tolerance: float = 0.01
    assumed_object_mass: float | None = None
    max_plans: int = 3
    transfer_speed: float = 0.15
    tracking_tolerance: float = 0.15
    tracking_wrist_tolerance: float = 0.02
    tracking_ticks: int = 3
    max_cloud_points: int = 80000
    smoothing_neighbours: int = 16
    franka_allegro: FrankaAllegroConfig = field(default_factory=FrankaAllegroConfig)

    def __post_init__(self) -> None:
        for name in ("control_rate", "table_tolerance", "transfer_speed", "tracking_tolerance",
                     "tracking_wrist_tolerance"):
            check_positive(name, getattr(self, name))
        if self.assumed_object_mass is not None:  # the gate's scene must be able to hold it
            lo, hi = OBJECT_MASS_RANGE
            mass = check_positive("assumed_object_mass", self.assumed_object_mass)
            if not lo <= mass <= hi:
                raise InvalidArgumentError(f"assumed_object_mass must be in [{lo:g}, {hi:g}] kg "
                                           f"(the simulation gate's range), got {mass!r}")
        for name in ("max_plans", "tracking_ticks", "max_cloud_points"):
            check_positive(name, getattr(self, name), integer=True)
        check_positive("smoothing_neighbours", self.smoothing_neighbours, allow_zero=True,
                       integer=True)
        t = as_transform("t_base_world", self.t_base_world)
        object.__setattr__(self, "t_base_world", tuple(map(tuple, t.tolist())))
        if self.protocol not in list_protocols(on_robot=True):
            raise unknown_name("robot gate protocol (one that runs on a robot)", self.protocol,
                               list_protocols(on_robot=True))

    @property
    def T_base_world(self) -> np.ndarray:  # noqa: N802 - the frame convention's name
        """(4, 4) array of :attr:`t_base_world`."""
        return np.array(self.t_base_world)

    @property
    def perception(self) -> PerceptionConfig:
        """The perception pipeline's settings (planning frame): the table, its tolerance, the crop
        box and the denoising of this config; the planning frame's table top is z = 0 when the
        cloud shows no table."""
        return PerceptionConfig(table_height=self.table_height, table_tolerance=self.table_tolerance,
                                crop=self.crop, smoothing_neighbours=self.smoothing_neighbours)


_SECTIONS = {"execution": ExecutionConfig, "limits": SafetyLimits,
             "franka_allegro": FrankaAllegroConfig}


def config_from_mapping(data: dict[str, Any]) -> RobotConfig:
    """A :class:`RobotConfig` from a nested mapping (the parsed file).

    Raises:
        UnknownNameError: a key that is no field (the message lists the valid ones).
        InvalidArgumentError: a value a field refuses.
    """
    kwargs = _checked(data, RobotConfig, "robot config")
    for key, cls in _SECTIONS.items():
        if key in kwargs:
            if not isinstance(kwargs[key], dict):
                raise InvalidArgumentError(f"config section {key!r} must be a mapping, got "
                                           f"{type(kwargs[key]).__name__}")
            kwargs[key] = cls(**_checked(kwargs[key], cls, f"config section {key!r}"))
    return RobotConfig(**kwargs)


def _checked(data: dict[str, Any], cls: type, what: str) -> dict[str, Any]:
    valid = [f.name for f in fields(cls)]
    for key in data:
        if key not in valid:
            raise unknown_name(f"key in {what}", key, valid)
    return dict(data)


def load_config(path: str | Path | None) -> RobotConfig:
    """The config in file ``path`` (``.yaml``/``.yml`` or ``.json``); None = the defaults.

    Raises:
        AssetError: the file is missing or does not parse.
        UnknownNameError, InvalidArgumentError: see :func:`config_from_mapping`.
    """
    if path is None:
        return RobotConfig()
    return config_from_mapping(read_mapping(path, "robot config"))


def read_mapping(path: str | Path, what: str) -> dict[str, Any]:
    """The mapping stored in a YAML or JSON file (by suffix)."""
    path = Path(path)
    if not path.is_file():
        raise AssetError(f"{what} file {str(path)!r} does not exist")
    try:
        text = path.read_text()
        if path.suffix.lower() in (".yaml", ".yml"):
            data = _yaml().safe_load(text)
        else:
            data = json.loads(text)
    except Exception as err:  # yaml and json raise their own types
        raise AssetError(f"{what} file {str(path)!r} does not parse: {err}") from err
    if not isinstance(data, dict):
        raise AssetError(f"{what} file {str(path)!r} must hold a mapping, got "
                         f"{type(data).__name__}")
    return data


def _yaml() -> Any:
    try:
        import yaml
    except ImportError as err:
        raise AssetError("YAML files need PyYAML (pip install pyyaml, or pip install -e "
                         "\".[real]\"); or write the file as JSON") from err
    return yaml


__all__ = ["FrankaAllegroConfig", "RobotConfig", "config_from_mapping", "load_config",
           "read_mapping"]
