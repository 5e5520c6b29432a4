"""find_rest_poses: real drop simulations, grouped into distinct stable poses, cached on disk."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
import trimesh

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.objects import find_rest_poses, load_object, rest
from dexgrasp_env.rotations import quat_to_mat


def gravity_in_object(pose):
    return quat_to_mat(pose.quat).T @ np.array([0.0, 0.0, -1.0])


def check_common(asset, poses, n_drops):
    freqs = [p.frequency for p in poses]
    assert sum(freqs) == pytest.approx(1.0)
    assert freqs == sorted(freqs, reverse=True)
    assert all(f * n_drops == pytest.approx(round(f * n_drops)) for f in freqs)
    for pose in poses:
        np.testing.assert_allclose(pose.position[:2], 0.0)
        assert pose.position[2] == pytest.approx(asset.resting_height(pose.quat))


def test_box_rests_on_its_faces(tmp_path):
    asset = load_object("sugar_box")
    poses = find_rest_poses(asset, n_drops=24, seed=0, cache_dir=tmp_path)
    check_common(asset, poses, 24)
    assert 2 <= len(poses) <= 6
    for pose in poses:  # gravity points through a face: along one box axis within 3 degrees
        g = gravity_in_object(pose)
        assert np.abs(g).max() > np.cos(np.deg2rad(3.0))
    axes = {int(np.argmax(np.abs(gravity_in_object(p)))) for p in poses}
    assert len(axes) == len(poses)  # distinct poses rest on distinct face pairs
    # the most frequent pose of a 4.5 x 9.2 x 17.6 cm box is lying on its largest face
    assert int(np.argmax(np.abs(gravity_in_object(poses[0])))) == 1


def test_sphere_has_one_rest_pose(tmp_path):
    path = tmp_path / "ball.stl"
    trimesh.creation.icosphere(subdivisions=3, radius=0.04).export(path)
    asset = load_object(path, mass=0.2, cache_dir=tmp_path)
    poses = find_rest_poses(asset, n_drops=12, seed=1, cache_dir=tmp_path)
    assert len(poses) == 1 and poses[0].frequency == pytest.approx(1.0)
    assert poses[0].position[2] == pytest.approx(0.04, abs=1e-3)


def test_rest_poses_are_cached_and_seeded(tmp_path, monkeypatch):
    asset = load_object("gelatin_box")
    first = find_rest_poses(asset, n_drops=8, seed=3, cache_dir=tmp_path)
    assert len(list((tmp_path / "rest_poses").glob("*.npz"))) == 1

    def no_simulation(*args, **kwargs):
        raise AssertionError("cache miss: simulated again")

    monkeypatch.setattr(rest, "simulate_drops", no_simulation)
    again = find_rest_poses(asset, n_drops=8, seed=3, cache_dir=tmp_path)
    assert len(again) == len(first)
    for a, b in zip(first, again):
        np.testing.assert_array_equal(a.quat, b.quat)
        assert a.frequency == b.frequency
    with pytest.raises(AssertionError, match="cache miss"):
        find_rest_poses(asset, n_drops=8, seed=4, cache_dir=tmp_path)


def test_rest_pose_is_stable_in_simulation(tmp_path, table_model):
    """Placing the object in its most frequent found pose, it stays there."""
    asset = load_object("potted_meat_can")
    pose = find_rest_poses(asset, n_drops=12, seed=0, cache_dir=tmp_path)[0]
    _, _, model = table_model(asset)
    data = mujoco.MjData(model)
    data.qpos[:7] = np.concatenate([pose.position, pose.quat])
    mujoco.mj_step(model, data, nstep=1000)
    assert np.linalg.norm(data.qpos[:3] - pose.position) < 1e-3


@pytest.mark.parametrize("bad", [0, -3, 2.5])
def test_bad_drop_count(bad):
    with pytest.raises(InvalidArgumentError, match="n_drops"):
        find_rest_poses(load_object("sugar_box"), n_drops=bad)
