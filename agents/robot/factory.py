"""Robots by name, as ``dexgrasp-plan --robot`` builds them: ``sim``, ``recording`` and
``franka_allegro``.

``sim`` and ``recording`` place ``object`` (a catalog name or a mesh file, with its mass) in a
simulated DexGrasp-v0 scene: ``sim`` is that scene as a robot; ``recording`` observes that scene
once through the simulated cameras and is then the recording fake, which records every command
and moves nothing. ``franka_allegro`` is the real robot (the ``real`` extra).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from dexgrasp_agents.robot.base import Robot
from dexgrasp_agents.robot.config import RobotConfig
from dexgrasp_agents.robot.frames import transform_points
from dexgrasp_env.errors import unknown_name

ROBOTS = ("sim", "recording", "franka_allegro")


def base_crop(config: RobotConfig) -> tuple[np.ndarray, np.ndarray]:
    """The axis-aligned base-frame box holding the planning-frame crop box (a superset when
    ``T_base_world`` rotates): a cheap pre-crop of the fused cloud."""
    lo, hi = (np.asarray(c, float) for c in config.crop)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                        for z in (lo[2], hi[2])])
    pts = transform_points(config.T_base_world, corners)
    return pts.min(axis=0), pts.max(axis=0)


def sim_scene(object_spec: str, object_mass: float | None, config: RobotConfig) -> Any:
    """A DexGrasp-v0 env holding ``object_spec`` (catalog name, or a mesh path + mass)."""
    from dexgrasp_env.env import DexGraspEnv

    is_file = Path(object_spec).suffix != "" and Path(object_spec).exists()
    return DexGraspEnv(Path(object_spec).stem if is_file else object_spec,
                       object_path=object_spec if is_file else None, object_mass=object_mass,
                       point_cloud_mode="surface", execution_config=config.execution)


def sim_robot(object_spec: str, config: RobotConfig, *, object_mass: float | None = None,
              seed: int = 0, point_noise: float = 0.0, dry_run: bool = False) -> Robot:
    """A :class:`SimRobot` on a new scene of ``object_spec`` (reset with ``seed``)."""
    from dexgrasp_agents.robot.sim import SimRobot

    return SimRobot(sim_scene(object_spec, object_mass, config), limits=config.limits,
                    control_rate=config.control_rate, dry_run=dry_run, seed=seed,
                    point_noise=point_noise, t_base_world=config.T_base_world,
                    crop=base_crop(config), max_points=config.max_cloud_points)


def recording_robot(object_spec: str, config: RobotConfig, *, object_mass: float | None = None,
                    seed: int = 0, point_noise: float = 0.0, dry_run: bool = False,
                    **faults: Any) -> Robot:
    """A :class:`RecordingRobot` holding one observation of a simulated scene of
    ``object_spec``; ``faults``: ``disconnect_at``, ``timeout_at``, ``stuck_joint``."""
    from dexgrasp_agents.robot.recording import RecordingRobot

    scene = sim_robot(object_spec, config, object_mass=object_mass, seed=seed,
                      point_noise=point_noise)
    with scene:
        obs = scene.get_observation()
    scene.env.close()
    cloud = obs.pop("point_cloud")
    return RecordingRobot(cloud, obs, limits=config.limits, control_rate=config.control_rate,
                          dry_run=dry_run, **faults)


def make_robot(name: str, config: RobotConfig, *, object_spec: str | None = "sugar_box",
               object_mass: float | None = None, seed: int = 0, point_noise: float = 0.0,
               dry_run: bool = False) -> Robot:
    """The robot ``name`` (one of :data:`ROBOTS`; see the module docstring).

    Raises:
        UnknownNameError: an unknown robot name.
        MissingExtraError: ``franka_allegro`` without the ``real`` extra.
    """
    if name not in ROBOTS:
        raise unknown_name("robot", name, ROBOTS)
    if name == "franka_allegro":
        from dexgrasp_agents.robot.franka_allegro import FrankaAllegroRobot

        return FrankaAllegroRobot(config.franka_allegro, limits=config.limits,
                                  control_rate=config.control_rate, dry_run=dry_run,
                                  crop=base_crop(config), max_points=config.max_cloud_points,
                                  seed=seed)
    build = sim_robot if name == "sim" else recording_robot
    return build(object_spec or "sugar_box", config, object_mass=object_mass, seed=seed,
                 point_noise=point_noise, dry_run=dry_run)


__all__ = ["ROBOTS", "base_crop", "make_robot", "recording_robot", "sim_robot", "sim_scene"]
