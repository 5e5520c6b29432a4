"""DexGraspBench export: one pickled dict per grasp with the expected keys and meaning."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from conftest import TINY
from dexgrasp_dataset import load
from dexgrasp_dataset.caches import cached_asset
from dexgrasp_dataset.io.export import export_dexgraspbench
from dexgrasp_env.grasp import signed_distance
from dexgrasp_env.rotations import quat_to_mat
from dexgrasp_env.kinematics import HandKinematics


def _pads_from_qpos23(kin: HandKinematics, qpos: np.ndarray) -> np.ndarray:
    from dexgrasp_env.hand.pose import q_wrist_from_palm_pose

    q = np.concatenate([q_wrist_from_palm_pose(qpos[:3], quat_to_mat(qpos[3:7])), qpos[7:]])
    return kin.fingertips(torch.as_tensor(q[None]))[0, [3, 0, 1]].numpy()


def test_export_layout_and_squeeze(tiny_dataset, tmp_path: Path) -> None:
    out, summary = tiny_dataset
    n = export_dexgraspbench(out, tmp_path / "dgb")
    files = sorted((tmp_path / "dgb" / "sugar_box").glob("*.npy"))
    assert n == summary.records == len(files)
    grasp = np.load(files[0], allow_pickle=True).item()
    assert set(grasp) == {"obj_path", "obj_scale", "obj_pose", "pregrasp_qpos", "grasp_qpos",
                          "squeeze_qpos"}
    assert Path(grasp["obj_path"]).is_file() and grasp["obj_scale"] == 1.0
    for key in ("pregrasp_qpos", "grasp_qpos", "squeeze_qpos"):
        assert grasp[key].shape == (23,)
        np.testing.assert_allclose(np.linalg.norm(grasp[key][3:7]), 1.0, atol=1e-9)
    first = next(load(out).batches(1, dtype=torch.float64))
    np.testing.assert_allclose(grasp["grasp_qpos"][7:], first["q"][0, 6:].numpy())
    np.testing.assert_allclose(grasp["obj_pose"], first["rest_pose"][0].numpy(), atol=1e-6)
    kin = HandKinematics()
    asset = cached_asset("sugar_box", TINY.mesh_density)
    rot, pos = quat_to_mat(grasp["obj_pose"][3:]), grasp["obj_pose"][:3]
    sd = {k: signed_distance((_pads_from_qpos23(kin, grasp[k]) - pos) @ rot, asset.sdf_mesh)
          for k in ("pregrasp_qpos", "grasp_qpos", "squeeze_qpos")}
    assert (sd["squeeze_qpos"] < sd["grasp_qpos"]).all()  # squeeze target deeper inside
    assert (sd["pregrasp_qpos"] > 0).all()  # pre-grasp pads outside the object
