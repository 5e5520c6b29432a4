"""Fixtures of the simulation tests: scenes, object placement, surface clouds, analytic pinches."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from sim_support import pad_ik, place, world_vertices

from dexgrasp_env.hand.layout import RING_CLEAR
from dexgrasp_env.objects.loader import load_object
from dexgrasp_env.sim.physics import Physics
from dexgrasp_env.sim.scene import SceneConfig, build_scene

_SCENES: dict[tuple[str, str], object] = {}


def _model(name: str, physics: str = "default") -> mujoco.MjModel:
    key = (name, physics)
    if key not in _SCENES:  # compile once per session; every test gets fresh MjData
        asset = load_object(name)
        _SCENES[key] = (asset, build_scene(asset, SceneConfig(physics=physics)))
    return _SCENES[key]


@pytest.fixture
def make_physics():
    """make_physics(name, physics="default") -> (asset, Physics) with the object at rest pose
    (eval_quat, xy = 0)."""

    def make(name: str, physics: str = "default"):
        asset, model = _model(name, physics)
        phys = Physics(model)
        place(phys, asset)
        return asset, phys

    return make


@pytest.fixture
def box_pinch():
    """box_pinch(phys, asset) -> q (22,): top-down pinch of a box placed at its eval pose with
    yaw 0, thumb pad 4 mm inside the -x face, index and middle pads 4 mm inside the +x face
    (a clean antipodal-plus-one tripod found by IK on the simulator's own Jacobians)."""

    def plan(phys: Physics, asset, depth_below_top: float = 0.045, inset: float = 0.004):
        pos, quat = phys.object_pose()
        world = world_vertices(asset, pos, quat)
        half_x = world[:, 0].max() - pos[0]
        top = world[:, 2].max()
        zg = top - depth_below_top
        targets = np.array([[pos[0] - half_x + inset, pos[1], zg],
                            [pos[0] + half_x - inset, pos[1] + 0.02, zg],
                            [pos[0] + half_x - inset, pos[1] - 0.02, zg]])
        q0 = np.zeros(22)
        q0[:3] = (pos[0], pos[1], top + 0.08)
        q0[6:] = [0, 1.2, 0.4, 0.3, 0, 1.2, 0.4, 0.3, *RING_CLEAR, 1.3, 0.4, 0.3, 0.6]
        q = pad_ik(phys, q0, targets)
        phys.set_object_pose(pos, quat)
        return q

    return plan
