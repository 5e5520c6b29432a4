"""``SimRobot``: DexGrasp-v0 driven as a robot, one control tick per ``send_action``.

Each command sets the hand's servo targets (the wrist pose turned back into the wrist joints,
the finger targets as given) and advances MuJoCo by one control period (``1 / control_rate``
s), the targets moving linearly from the previous setpoint to the new one over that period's
physics steps, as a robot's own servo loop interpolates between streamed setpoints (stepped
targets would jerk the object in the grasp at 20 Hz: docs/robot.md, "Measurements behind the
pipeline's defaults").
Observations come from the scene's four depth cameras rendered raw (table included,
:mod:`dexgrasp_agents.robot.sim_cameras`) and fused by the same code as the real cameras, with
optional Gaussian point noise, so the pipeline segments a simulated cloud exactly as a real one.
The base frame is the env's world frame mapped by ``t_base_world`` (identity by default).
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np

from dexgrasp_agents.robot.action import action_from_q, q_from_action
from dexgrasp_agents.robot.base import Robot
from dexgrasp_agents.robot.cameras import DepthFrame, fuse_depth_frames
from dexgrasp_agents.robot.frames import as_transform, invert
from dexgrasp_agents.robot.safety import SafetyLimits
from dexgrasp_agents.robot.sim_cameras import SimDepthCameras
from dexgrasp_env.errors import InvalidArgumentError, SimulationError
from dexgrasp_env.execution.divergence import clear_warnings, fired_warnings
from dexgrasp_env.sim.perception import add_noise
from dexgrasp_env.sim.arena import CAMERA_SIZE


class SimRobot(Robot):
    """A :class:`Robot` over a ``DexGraspEnv`` (see the module docstring).

    Args:
        env: the environment (``gym.make("DexGrasp-v0", ...).unwrapped`` or ``DexGraspEnv``);
            ``connect()`` resets it with ``seed`` and ``reset_options``.
        cameras: render the depth cameras for ``get_observation`` (False: state only, e.g. for
            the simulation gate).
        point_noise: std (m) of Gaussian noise added to every observed point.
        camera_size: (width, height) px of the simulated depth images.
        t_base_world: (4, 4) the env's world frame in the robot base frame.
        crop: ((x, y, z) min, max) m, base frame, applied to the fused cloud; None = none.
        max_points: the fused cloud is subsampled to at most this many points.
        start_q: (22,) world-frame hand configuration set right after the reset (default: the
            env's parked hand), e.g. a real robot's current pose for the simulation gate.
    """

    name = "sim"
    realtime = False

    def __init__(self, env: Any, *, limits: SafetyLimits | None = None,
                 control_rate: float = 20.0, dry_run: bool = False, seed: int = 0,
                 reset_options: dict[str, Any] | None = None, cameras: bool = True,
                 point_noise: float = 0.0, camera_size: tuple[int, int] = CAMERA_SIZE,
                 t_base_world: np.ndarray | None = None, crop: Any = None,
                 max_points: int | None = 20000, start_q: np.ndarray | None = None) -> None:
        super().__init__(limits, control_rate, dry_run)
        if point_noise < 0:
            raise InvalidArgumentError(f"point_noise must be >= 0 m, got {point_noise!r}")
        self.env = env
        self.seed, self.reset_options = int(seed), reset_options
        self.point_noise, self.camera_size = float(point_noise), tuple(camera_size)
        self.use_cameras, self.crop, self.max_points = bool(cameras), crop, max_points
        self.t_base_world = as_transform("t_base_world",
                                         np.eye(4) if t_base_world is None else t_base_world)
        self.start_q = None if start_q is None else np.asarray(start_q, float).copy()
        self._rng = np.random.default_rng(self.seed)
        self._cams: SimDepthCameras | None = None
        self._connected = False
        self.ticks = 0

    @property
    def is_connected(self) -> bool:
        return self._connected

    @property
    def physics(self) -> Any:
        """The env's :class:`~dexgrasp_env.sim.physics.Physics` (for outcome checks)."""
        return self.env.physics

    def _connect(self) -> None:
        self.env.reset(seed=self.seed, options=self.reset_options)
        if self.start_q is not None:
            self.env.physics.set_hand_q(self.start_q)
        if self.use_cameras:
            width, height = self.camera_size
            self._cams = SimDepthCameras(self.env.model, width=width, height=height)
        clear_warnings(self.env.data)
        self._connected = True

    def _disconnect(self) -> None:
        if self._cams is not None:
            self._cams.close()
            self._cams = None
        self._connected = False

    def _read_state(self) -> dict[str, np.ndarray]:
        return action_from_q(self.env.physics.hand_q(), self.t_base_world)

    def _read_cloud(self) -> np.ndarray:
        if self._cams is None:
            raise InvalidArgumentError("this SimRobot was built with cameras=False; it "
                                       "observes no point cloud")
        frames = [DepthFrame(f.depth, f.intrinsics, self.t_base_world @ f.t_base_camera, f.name)
                  for f in self._cams.capture(self.env.data)]
        cloud = fuse_depth_frames(frames, depth_range=(0.05, 3.0), crop=self.crop,
                                  max_points=self.max_points, rng=self._rng)
        return add_noise(cloud, self._rng, self.point_noise)

    def _send(self, action: dict[str, np.ndarray]) -> None:
        physics = self.env.physics
        q = q_from_action(action, invert(self.t_base_world), reference=physics.hand_ctrl())
        previous = physics.hand_ctrl()
        n = max(1, round(1.0 / (self.control_rate * physics.model.opt.timestep)))
        for i in range(1, n + 1):  # the servo loop interpolates between setpoints
            physics.set_hand_ctrl(previous + (i / n) * (q - previous))
            mujoco.mj_step(physics.model, physics.data)
        self.ticks += 1
        fired = fired_warnings(physics.data)
        if fired:
            raise SimulationError(f"MuJoCo diverged at tick {self.ticks} ({fired}); the "
                                  "simulated robot stopped")


__all__ = ["SimRobot"]
