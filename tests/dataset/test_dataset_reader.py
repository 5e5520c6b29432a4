"""``dexgrasp_dataset.load``: torch batches, and augmentation that keeps each grasp physical."""

from __future__ import annotations

import numpy as np
import pyarrow.dataset as pads
import pytest
import torch

from conftest import TINY
from dexgrasp_dataset import load
from dexgrasp_dataset.caches import cached_asset
from dexgrasp_dataset.pipeline.ik_filter import KinematicFilter
from dexgrasp_env.grasp import signed_distance
from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.rotations import quat_to_mat
from dexgrasp_env.kinematics import HandKinematics


def test_batches_shapes_and_other_readers(tiny_dataset) -> None:
    out, summary = tiny_dataset
    reader = load(out)
    assert len(reader) == summary.records
    # plain pyarrow: skip the meta/ folder (and temporaries) by prefix
    ds = pads.dataset(str(out), format="parquet", ignore_prefixes=[".", "_", "meta"])
    assert ds.count_rows() == summary.records
    batches = list(reader.batches(5))
    assert sum(len(b["q"]) for b in batches) == summary.records
    b = batches[0]
    assert b["q"].shape == (5, 22) and b["q"].dtype == torch.float32
    assert b["contacts"].shape == (5, 3, 3) and b["assignment"].dtype == torch.int64
    assert b["point_cloud"].shape[0] == 5 and b["point_cloud"].shape[2] == 3
    assert (b["point_count"] <= b["point_cloud"].shape[1]).all()
    with pytest.raises(InvalidArgumentError, match="rng"):
        next(reader.batches(4, augment=True))
    with pytest.raises(InvalidArgumentError, match="batch_size"):
        next(reader.batches(0))


def test_augmented_grasps_stay_physical(tiny_dataset) -> None:
    out, _ = tiny_dataset
    reader = load(out)
    kin = HandKinematics()
    asset = cached_asset("sugar_box", TINY.mesh_density)
    plain = next(reader.batches(8, dtype=torch.float64))
    aug = next(reader.batches(8, augment=True, rng=np.random.default_rng(0), dtype=torch.float64))
    assert not torch.allclose(plain["q"][:, :6], aug["q"][:, :6])
    np.testing.assert_allclose(plain["q"][:, 6:], aug["q"][:, 6:])  # fingers unchanged
    np.testing.assert_allclose(plain["point_cloud"][..., 2], aug["point_cloud"][..., 2], atol=1e-9)
    for i in range(8):
        q = aug["q"][i].numpy()
        pose = aug["rest_pose"][i].numpy()
        pads_w = kin.fingertips(torch.as_tensor(q[None]))[0, [3, 0, 1]].numpy()
        target = aug["contacts"][i].numpy() - TINY.pad_depth * aug["normals"][i].numpy()
        assert np.linalg.norm(pads_w - target, axis=1).max() <= TINY.ik_tol + 1e-6
        local = (pads_w - pose[:3]) @ quat_to_mat(pose[3:])
        sd = signed_distance(local, asset.sdf_mesh)
        assert ((sd >= TINY.pad_band[0] - 1e-6) & (sd <= TINY.pad_band[1] + 1e-6)).all()
        cloud_local = (aug["point_cloud"][i].numpy() - pose[:3]) @ quat_to_mat(pose[3:])
        assert np.abs(signed_distance(cloud_local, asset.sdf_mesh)).max() < 1e-5
        f = aug["forces"][i].numpy()
        assert np.linalg.norm(f.sum(0)) < 1e-4 * np.abs(f).sum()
