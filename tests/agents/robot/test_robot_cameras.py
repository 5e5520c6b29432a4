"""Depth-camera fusion: back-projection against a known plane, extrinsics, crop, calibration
file parsing."""

from __future__ import annotations

import json

import numpy as np
import pytest

from dexgrasp_agents.robot.calibration import load_calibration
from dexgrasp_agents.robot.cameras import DepthFrame, Intrinsics, fuse_depth_frames
from dexgrasp_agents.robot.frames import make_transform
from dexgrasp_env.errors import AssetError, InvalidArgumentError
from dexgrasp_env.rotations import rot_x

INTR = Intrinsics(fx=300.0, fy=310.0, cx=79.5, cy=59.5, width=160, height=120)


def _plane_depth(distance: float) -> np.ndarray:
    """A fronto-parallel wall ``distance`` m in front of the camera (depth is along z)."""
    return np.full((INTR.height, INTR.width), distance)


def test_a_wall_seen_by_a_tilted_camera_lands_on_its_plane_in_the_base_frame():
    # camera 1 m above the table looking straight down: optical z = base -z
    t_down = make_transform(rot_x(np.pi), [0.1, -0.2, 1.0])
    points = fuse_depth_frames([DepthFrame(_plane_depth(1.0), INTR, t_down, "down")])
    assert points.shape == (INTR.width * INTR.height, 3)
    np.testing.assert_allclose(points[:, 2], 0.0, atol=1e-12)
    # the image centre maps to the camera's foot point; a corner pixel to its ray
    centre = points.mean(axis=0)
    np.testing.assert_allclose(centre[:2], [0.1, -0.2], atol=1e-9)
    half_w = (INTR.width - 1 - INTR.cx) / INTR.fx
    assert points[:, 0].max() == pytest.approx(0.1 + half_w, rel=1e-9)


def test_two_cameras_fuse_into_one_cloud_and_the_crop_applies():
    t_a = make_transform(rot_x(np.pi), [0.0, 0.0, 1.0])
    t_b = make_transform(rot_x(np.pi), [0.5, 0.0, 0.5])  # sees the same wall depth at z = -0.3
    depth = _plane_depth(0.8)
    depth[:10] = 0.0          # invalid pixels are dropped
    depth[10:20] = np.nan
    frames = [DepthFrame(depth, INTR, t_a, "a"), DepthFrame(_plane_depth(0.8), INTR, t_b, "b")]
    points = fuse_depth_frames(frames)
    assert len(points) == (INTR.height - 20) * INTR.width + INTR.width * INTR.height
    assert np.sum(np.isclose(points[:, 2], 0.2)) == (INTR.height - 20) * INTR.width
    assert np.sum(np.isclose(points[:, 2], -0.3)) == INTR.width * INTR.height
    cropped = fuse_depth_frames(frames, crop=((-1, -1, 0.1), (1, 1, 1)))
    assert len(cropped) == (INTR.height - 20) * INTR.width
    rng = np.random.default_rng(0)
    assert len(fuse_depth_frames(frames, max_points=100, rng=rng)) == 100


def test_bad_frames_are_refused():
    with pytest.raises(InvalidArgumentError, match="at least one"):
        fuse_depth_frames([])
    bad = np.eye(4)
    bad[0, 0] = 2.0
    with pytest.raises(InvalidArgumentError, match="rigid"):
        fuse_depth_frames([DepthFrame(_plane_depth(1.0), INTR, bad, "x")])
    with pytest.raises(InvalidArgumentError, match="does not match"):
        fuse_depth_frames([DepthFrame(np.ones((5, 5)), INTR, np.eye(4), "x")])


def test_calibration_file(tmp_path):
    t = make_transform(rot_x(2.5), [0.3, 0.1, 0.7])
    data = {"frame": "base", "depth_range": [0.2, 1.2],
            "cameras": [{"name": "front", "serial": "123", "T_base_camera": t.tolist(),
                         "intrinsics": {"fx": 600, "fy": 601, "cx": 320, "cy": 240}},
                        {"name": "left", "serial": "456", "T_base_camera": np.eye(4).tolist(),
                         "width": 848, "height": 480, "fps": 15}]}
    path = tmp_path / "cameras.json"
    path.write_text(json.dumps(data))
    calib = load_calibration(path)
    assert [c.name for c in calib.cameras] == ["front", "left"]
    np.testing.assert_allclose(calib.cameras[0].t_base_camera, t)
    assert calib.cameras[0].intrinsics.fy == 601 and calib.cameras[1].intrinsics is None
    assert calib.cameras[1].width == 848 and calib.depth_range == (0.2, 1.2)
    pytest.importorskip("yaml")  # PyYAML comes with the `real` extra
    yaml_path = tmp_path / "cameras.yaml"
    yaml_path.write_text("frame: base\ncameras:\n  - name: a\n    serial: '1'\n"
                         "    T_base_camera: [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n")
    assert load_calibration(yaml_path).cameras[0].serial == "1"
    data["frame"] = "world"
    path.write_text(json.dumps(data))
    with pytest.raises(InvalidArgumentError, match="'frame' must be 'base'"):
        load_calibration(path)
    with pytest.raises(AssetError, match="does not exist"):
        load_calibration(tmp_path / "missing.yaml")
