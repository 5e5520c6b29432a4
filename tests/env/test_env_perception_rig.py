"""DepthCameraRig and surface sampling on a hand-made scene whose geometry is known exactly."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
import trimesh

from dexgrasp_env.errors import InvalidArgumentError, SimulationError, UnknownNameError
from dexgrasp_env.sim.perception import DepthCameraRig, resample, surface_points

HALF = np.array([0.03, 0.05, 0.045])  # box half extents (m)
XML = f"""<mujoco><visual><global offwidth="640" offheight="480"/></visual><worldbody>
<geom name="table" type="plane" size="1 1 0.1"/>
<camera name="depth_cam0" pos="0.5 0 0.4" xyaxes="0 1 0 -0.6 0 0.8"/>
<camera name="depth_cam1" pos="-0.5 0 0.4" xyaxes="0 -1 0 0.6 0 0.8"/>
<camera name="depth_cam2" pos="0 0.5 0.4" xyaxes="-1 0 0 0 -0.6 0.8" fovy="60"/>
<camera name="depth_cam3" pos="0 -0.5 0.4" xyaxes="1 0 0 0 0.6 0.8" fovy="30"/>
<body name="object" pos="0.01 0.02 {HALF[2]}" euler="0 0 0.3"><freejoint/>
<geom type="box" size="{HALF[0]} {HALF[1]} {HALF[2]}" group="2"/></body>
<body name="other" pos="0.2 0.2 0.05"><geom type="sphere" size="0.05"/></body>
</worldbody></mujoco>"""


@pytest.fixture(scope="module")
def scene():
    model = mujoco.MjModel.from_xml_string(XML)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data


def box_signed_distance(points: np.ndarray, data: mujoco.MjData) -> np.ndarray:
    body = 1
    local = (points - data.xpos[body]) @ data.xmat[body].reshape(3, 3)
    q = np.abs(local) - HALF
    return np.linalg.norm(np.maximum(q, 0.0), axis=1) + np.minimum(q.max(axis=1), 0.0)


def test_every_camera_sees_the_box_and_points_lie_on_its_surface(scene):
    model, data = scene
    with DepthCameraRig(model, width=160, height=120) as rig:
        per_camera = rig.camera_points(data)
    assert all(len(p) > 100 for p in per_camera)
    d = box_signed_distance(np.concatenate(per_camera), data)
    assert np.abs(d).max() < 2e-3  # float depth buffer; measured about 1e-7 m here
    # segmentation keeps the object only: no table (z=0) and no points of the other sphere
    assert np.concatenate(per_camera)[:, 2].min() > -1e-3


def test_fused_cloud_covers_several_faces(scene):
    model, data = scene
    with DepthCameraRig(model, width=160, height=120) as rig:
        pts = rig.point_cloud(data, 2048, np.random.default_rng(0))
    local = (pts - data.xpos[1]) @ data.xmat[1].reshape(3, 3)
    on_face = np.abs(np.abs(local) - HALF) < 1e-3  # (N, 3): point on a +-axis face
    faces = {
        (axis, sign)
        for axis in range(3)
        for sign in (-1, 1)
        if np.any(on_face[:, axis] & (np.sign(local[:, axis]) == sign))
    }
    assert len(faces) >= 5  # the four cameras see the top and all four sides


def test_point_cloud_seeded_and_noisy(scene):
    model, data = scene
    with DepthCameraRig(model, width=160, height=120) as rig:
        a = rig.point_cloud(data, 512, np.random.default_rng(3))
        b = rig.point_cloud(data, 512, np.random.default_rng(3))
        c = rig.point_cloud(data, 512, np.random.default_rng(3), noise=0.004)
    assert a.shape == (512, 3) and np.array_equal(a, b)
    err = np.abs(box_signed_distance(c, data))
    assert (
        1e-3 < np.median(err) < 6e-3
    )  # |N(0, 4 mm)| projected on the normal: median 2.7 mm


def test_resample_with_and_without_replacement():
    rng = np.random.default_rng(0)
    few = np.arange(15.0).reshape(5, 3)
    out = resample(few, 12, rng, 0.0)
    assert out.shape == (12, 3) and set(map(tuple, out)) <= set(map(tuple, few))
    many = np.arange(300.0).reshape(100, 3)
    assert len({tuple(p) for p in resample(many, 100, rng, 0.0)}) == 100
    with pytest.raises(SimulationError, match="not visible"):
        resample(np.empty((0, 3)), 4, rng, 0.0)


def test_surface_points_lie_on_posed_mesh():
    mesh = trimesh.creation.box(extents=2 * HALF)
    pos, quat = (
        np.array([0.1, -0.2, 0.3]),
        np.array([np.cos(0.4), 0.0, np.sin(0.4), 0.0]),
    )
    pts = surface_points(mesh, pos, quat, 1000, np.random.default_rng(1))
    rot = np.empty(9)
    mujoco.mju_quat2Mat(rot, quat)
    local = (pts - pos) @ rot.reshape(3, 3)
    assert np.abs(np.abs(local) - HALF).min(axis=1).max() < 1e-9
    # uniform by area: the share of points on the two largest faces matches their area share
    share = np.mean(np.abs(np.abs(local[:, 2]) - HALF[2]) < 1e-9)
    areas = 4 * np.array([HALF[1] * HALF[2], HALF[0] * HALF[2], HALF[0] * HALF[1]])
    assert abs(share - areas[2] / areas.sum()) < 0.05


def test_rig_errors(scene):
    model, _ = scene
    with pytest.raises(UnknownNameError, match="camera 'nope'.*depth_cam0"):
        DepthCameraRig(model, camera_names=("nope",))
    with pytest.raises(
        InvalidArgumentError, match="exceeds the model's offscreen buffer"
    ):
        DepthCameraRig(model, width=1280, height=960)
    rig = DepthCameraRig(model, width=64, height=48)
    rig.close()
    rig.close()  # idempotent
    with pytest.raises(InvalidArgumentError, match="closed"):
        rig.camera_points(mujoco.MjData(model))
