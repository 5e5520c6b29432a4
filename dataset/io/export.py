"""Export to DexGraspBench's per-grasp ``.npy`` layout (docs/dataset.md).

One file per grasp, ``OUT/<object>/<object>-<pose:02d>-<row:05d>.npy``: a pickled dict
(``np.save(..., allow_pickle=True)``) with
- ``obj_path``: the object's surface mesh, written once to ``OUT/meshes/<object>.obj`` (m);
- ``obj_scale``: 1.0; ``obj_pose`` (7,): the rest pose, position (m) + quaternion (w, x, y, z);
- ``grasp_qpos``, ``pregrasp_qpos``, ``squeeze_qpos`` (23,): the palm pose (position m +
  quaternion w, x, y, z, world frame; the palm frame is menagerie's palm body frame) then the 16
  finger joints ffj0..thj3 (rad).
``pregrasp``: the palm backed off ``PREGRASP_BACKOFF`` along its grasping-side normal, fingers
open (thumb keeps its opposition joint). ``squeeze``: each grasping pad pushed ``SQUEEZE_DEPTH``
further into the object along its inward contact normal (finger-only IK), a target inside the
object, as DexGraspBench expects.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from dexgrasp_dataset.caches import cached_asset, cached_kinematics
from dexgrasp_dataset.io.meta import read_json
from dexgrasp_dataset.io.reader import load
from dexgrasp_dataset.io.shards import safe_name
from dexgrasp_env.hand.layout import FINGER_SLICES, FINGERS, GRASP_FINGERS, OPEN_FINGERS
from dexgrasp_env.hand.pose import palm_pose_from_q, palm_rotation_from_q

PREGRASP_BACKOFF = 0.05
SQUEEZE_DEPTH = 0.01


def qpos23(q: np.ndarray) -> np.ndarray:
    """(23,) palm position + quaternion (w, x, y, z) + 16 finger joints of a hand ``q`` (22,)."""
    pos, quat = palm_pose_from_q(q)
    return np.concatenate([pos, quat, q[6:]])


def pregrasp_q(q: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """``q`` with the palm backed off along its grasping-side normal and the fingers opened."""
    out = np.asarray(q, float).copy()
    out[:3] -= PREGRASP_BACKOFF * palm_rotation_from_q(q)[:, 0]
    th0 = out[FINGER_SLICES["th"].start]
    out[6:] = OPEN_FINGERS
    out[FINGER_SLICES["th"].start] = th0
    return np.clip(out, lower, upper)


def squeeze_q(kin, q: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """``q`` with the thumb, index and middle pads pushed ``SQUEEZE_DEPTH`` into the object along
    the inward contact normals ``-normals`` (3, 3): finger-only IK (wrist fixed, joint limits
    kept) onto the pushed pad targets. (Pushing along the planned forces instead would slide
    pads tangentially by up to mu times the depth, past an edge near the contact.)"""
    qt = torch.as_tensor(np.asarray(q, float)[None])
    pads = kin.fingertips(qt)[0, [FINGERS.index(f) for f in GRASP_FINGERS]].numpy()
    dirs = -normals / np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-9)
    res = kin.solve_ik(torch.as_tensor(pads + SQUEEZE_DEPTH * dirs)[None], GRASP_FINGERS, qt,
                       max_iters=50, fixed_wrist=True)
    return res.q[0].numpy()


def _object_specs(root: Path) -> dict[str, str]:
    """Object name -> the spec it was generated from (from meta/object-*.json)."""
    return {d["name"]: d["spec"] for d in map(read_json, sorted((root / "meta").glob("object-*.json")))}


def export_dexgraspbench(dataset_dir: str | Path, out_dir: str | Path) -> int:
    """Write every grasp of a dataset folder as DexGraspBench ``.npy`` files; returns the count."""
    reader, out = load(dataset_dir), Path(out_dir)
    specs, params = _object_specs(Path(dataset_dir)), reader.info["parameters"]
    kin = cached_kinematics(params["hand"])
    lo, hi = kin.lower.numpy(), kin.upper.numpy()
    t = reader.table(["object", "rest_pose", "rest_pose_index", "q", "normals"])
    names = t.column("object").to_pylist()
    poses = np.array(t.column("rest_pose").to_pylist(), float)
    idx = np.array(t.column("rest_pose_index").to_pylist())
    qs = np.array(t.column("q").to_pylist(), float)
    normals = np.array(t.column("normals").to_pylist(), float).reshape(-1, 3, 3)
    meshes, counter = {}, {}
    for i, name in enumerate(names):
        if name not in meshes:
            meshes[name] = _write_mesh(specs.get(name, name), out, name, params["mesh_density"])
        row = counter.setdefault((name, idx[i]), 0)
        counter[(name, idx[i])] += 1
        grasp = {"obj_path": str(meshes[name]), "obj_scale": 1.0, "obj_pose": poses[i],
                 "grasp_qpos": qpos23(qs[i]), "pregrasp_qpos": qpos23(pregrasp_q(qs[i], lo, hi)),
                 "squeeze_qpos": qpos23(squeeze_q(kin, qs[i], normals[i]))}
        path = out / safe_name(name) / f"{safe_name(name)}-{idx[i]:02d}-{row:05d}.npy"
        path.parent.mkdir(parents=True, exist_ok=True)
        np.save(path, grasp, allow_pickle=True)
    return len(names)


def _write_mesh(spec: str, out: Path, name: str, density: float) -> Path:
    path = out / "meshes" / f"{safe_name(name)}.obj"
    path.parent.mkdir(parents=True, exist_ok=True)
    cached_asset(spec, density).mesh.export(path)
    return path.resolve()


__all__ = ["export_dexgraspbench", "pregrasp_q", "qpos23", "squeeze_q"]
