"""Table-point removal and the stored point cloud of a rest pose."""

from __future__ import annotations

import numpy as np
import pytest

from dexgrasp_dataset.pipeline.sampling import pose_cloud
from dexgrasp_env.grasp import signed_distance
from dexgrasp_dataset.pipeline.table import off_table_mask
from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.objects import find_rest_poses, load_object


def test_off_table_mask() -> None:
    pts = np.array([[0, 0, 0.0], [0, 0, 0.002], [0, 0, 0.0031], [0, 0, 0.1]])
    np.testing.assert_array_equal(off_table_mask(pts, 0.003), [False, False, True, True])
    with pytest.raises(InvalidArgumentError, match="contact_tol"):
        off_table_mask(pts, -1.0)


def test_pose_cloud_on_surface_off_table() -> None:
    asset = load_object("sugar_box")
    pose = find_rest_poses(asset, n_drops=24, seed=0)[0]
    cloud = pose_cloud(asset, pose.quat, pose.position, 96, 0.003, seed=1)
    assert 0 < len(cloud.points) < 96  # the face on the table lost its points
    assert cloud.points[:, 2].min() > 0.003
    local = (cloud.points - cloud.position) @ cloud.rotation
    assert np.abs(signed_distance(local, asset.sdf_mesh)).max() < 1e-6
    # tangents: orthonormal, orthogonal to the normals, object-fixed (same for every pose)
    t = cloud.tangents
    np.testing.assert_allclose(np.einsum("nd,njd->nj", cloud.normals, t), 0.0, atol=1e-9)
    np.testing.assert_allclose(np.einsum("nd,nd->n", t[:, 0], t[:, 1]), 0.0, atol=1e-9)
    # the same object-frame sample at every pose
    other = find_rest_poses(asset, n_drops=24, seed=0)[1]
    cloud2 = pose_cloud(asset, other.quat, other.position, 96, 0.003, seed=1)
    local2 = (cloud2.points - cloud2.position) @ cloud2.rotation
    d = np.linalg.norm(local2[:, None] - local[None], axis=2).min(1)
    assert (d < 1e-9).mean() > 0.3
