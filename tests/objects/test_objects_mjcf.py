"""add_object: the compiled body carries the asset's mass properties and rests still on a plane."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from dexgrasp_env.objects import list_objects, load_object
from dexgrasp_env.objects.dropsim import TIMESTEP
from dexgrasp_env.objects.mjcf import add_object


@pytest.mark.parametrize("name", list_objects())
def test_object_rests_still_in_its_eval_pose(name, table_model):
    asset = load_object(name)
    _, _, model = table_model(asset)
    data = mujoco.MjData(model)
    start = np.concatenate([asset.rest_position(asset.eval_quat, xy=(0.2, 0.1)), asset.eval_quat])
    data.qpos[:7] = start
    mujoco.mj_step(model, data, nstep=int(2.0 / TIMESTEP))
    assert np.linalg.norm(data.qpos[:3] - start[:3]) < 1e-3  # m, over 2 s
    angle = 2 * np.arccos(min(1.0, abs(float(data.qpos[3:7] @ start[3:]))))
    assert angle < np.deg2rad(1.0)


def test_body_layout_and_mass_properties(table_model):
    asset = load_object("mustard_bottle")
    spec, body, model = table_model(asset, name="prop")
    bid = model.body("prop").id
    assert model.body_mass[bid] == pytest.approx(asset.mass)
    np.testing.assert_allclose(model.body_ipos[bid], 0.0, atol=1e-12)
    # MuJoCo diagonalises the inertia: its principal moments must be the asset's eigenvalues
    np.testing.assert_allclose(
        np.sort(model.body_inertia[bid]), np.linalg.eigvalsh(asset.inertia), rtol=1e-9
    )
    assert model.joint("prop_free").type == mujoco.mjtJoint.mjJNT_FREE
    for i in range(len(asset.collision_parts)):
        geom = model.geom(f"prop_col{i}")
        assert geom.group == 3 and geom.contype == 1 and geom.type == mujoco.mjtGeom.mjGEOM_MESH
    visual = model.geom("prop_visual")
    assert visual.group == 2 and visual.contype == 0 and visual.conaffinity == 0


def test_body_falls_under_gravity_with_its_mass():
    """A free object (no table) falls at g: the explicit inertial is the one simulated."""
    asset = load_object("soda_can")
    spec = mujoco.MjSpec()
    add_object(spec, asset)
    model = spec.compile()
    data = mujoco.MjData(model)
    data.qpos[:7] = [0, 0, 1.0, 1, 0, 0, 0]
    mujoco.mj_step(model, data, nstep=100)
    t = data.time
    assert data.qpos[2] == pytest.approx(1.0 - 0.5 * 9.81 * t * t, abs=2e-3)
    mujoco.mj_forward(model, data)
    assert data.qfrc_bias[2] == pytest.approx(asset.mass * 9.81, rel=1e-6)
