"""rgb_array rendering, video recording, and the accuracy of the camera point cloud in the scene."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
import trimesh
from envtools import FAST

from dexgrasp_env.env import DexGraspEnv


@pytest.fixture(scope="module")
def camera_env():
    env = DexGraspEnv(
        object_name="mustard_bottle",
        render_mode="rgb_array",
        record_video=True,
        execution_config=FAST,
        n_points=2048,
    )
    yield env
    env.close()


def _posed_mesh(env: DexGraspEnv) -> trimesh.Trimesh:
    pos, quat = env.physics.object_pose()
    rot = np.empty(9)
    mujoco.mju_quat2Mat(rot, quat)
    transform = np.eye(4)
    transform[:3, :3], transform[:3, 3] = rot.reshape(3, 3), pos
    return env.asset.mesh.copy().apply_transform(transform)


def test_render_rgb_array(camera_env):
    camera_env.reset(seed=0)
    frame = camera_env.render()
    assert frame.shape == (480, 640, 3) and frame.dtype == np.uint8
    assert frame.std() > 10.0  # not a constant image
    assert not np.shares_memory(frame, camera_env.render())


@pytest.mark.parametrize("seed", [0, 1])
def test_camera_points_lie_on_object_surface(camera_env, seed):
    obs, _ = camera_env.reset(seed=seed)
    points = obs["point_cloud"].astype(np.float64)
    _, dist, _ = trimesh.proximity.closest_point(_posed_mesh(camera_env), points)
    assert np.max(dist) < 3e-3, np.max(dist)
    # the cloud spans the object, not one side: its extent is close to the object's size
    extent = np.ptp(points, axis=0)
    assert np.linalg.norm(extent) > 0.8 * np.linalg.norm(
        _posed_mesh(camera_env).extents
    )


def test_video_of_last_episode_written(camera_env, tmp_path):
    camera_env.reset(seed=0)
    _, _, _, _, info = camera_env.step(camera_env.action_space.sample())
    sim_time = info["sim_steps"] * camera_env.model.opt.timestep
    expected = sim_time * camera_env.metadata["render_fps"]
    assert 0.8 * expected <= len(camera_env.frames) <= 1.2 * expected + 2
    path = camera_env.save_video(str(tmp_path / "episode.mp4"))
    assert (
        path.endswith((".mp4", ".gif"))
        and (tmp_path / path.split("/")[-1]).stat().st_size > 1000
    )
    n_frames = len(camera_env.frames)
    camera_env.reset(seed=1)  # frames stay until the next step replaces them
    assert len(camera_env.frames) == n_frames


def test_write_video_gif_and_errors(tmp_path):
    import imageio.v3 as iio

    from dexgrasp_env.errors import InvalidArgumentError
    from dexgrasp_env.sim.recording import write_video

    frames = [np.full((24, 32, 3), 10 * i, np.uint8) for i in range(6)]
    path = write_video(frames, tmp_path / "clip.gif", fps=10)
    assert path.suffix == ".gif" and iio.imread(path).shape[0] == 6
    with pytest.raises(InvalidArgumentError, match="no frames"):
        write_video([], tmp_path / "empty.mp4")
    with pytest.raises(InvalidArgumentError, match="fps must be > 0"):
        write_video(frames, tmp_path / "bad.mp4", fps=0)
