"""Export to DexGraspBench's per-grasp ``.npy`` layout (docs/dataset.md), as its evaluator reads it.

One file per record, ``OUT/<object>/<object>-<pose:02d>-<row:05d>.npy`` (``row``: the record's
index within its shard): a pickled dict (``np.save(path, dict)``) with
- ``obj_path``: the absolute path of the object's FOLDER (:mod:`.dexgraspbench_object`), written
  once per object under ``objects_dir`` (default: ``OUT``'s sibling ``<OUT name>_objects``, outside
  the grasp tree, since the evaluator loads every ``**/*.npy`` under it as a grasp);
- ``obj_scale``: 1.0; ``obj_pose`` (7,): the record's rest pose, position (m) + quaternion
  (w, x, y, z), raised or lowered (with the hand) so that the object's lowest collision vertex
  lies on the tabletop floor z = 0;
- ``grasp_qpos``, ``squeeze_qpos``, ``pregrasp_qpos`` (23,): the hand ROOT frame pose + 16 finger
  joints (:mod:`.dexgraspbench_hand`): the contact pose with the pads on the surface, the squeeze
  target ``grasp + J^T f / kp`` with the record's forces scaled to ``squeeze_force`` N mean normal
  force, and the pre-grasp: the record's ``pregrasp_q`` where the dataset has one and the
  straight path from it to the grasp (how DexGraspBench moves) stays within ``PATH_CLEARANCE``
  of object and table; otherwise the fingers opened and the wrist backed off away from the
  object, chosen so that this path is clear.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq

from dexgrasp_dataset.caches import cached_asset, cached_kinematics, cached_model
from dexgrasp_dataset.io.dexgraspbench_hand import (FINGER_KP, HandObjectScene, approach_depth,
                                                    pregrasp_q, root_qpos, scaled_forces, squeeze_q,
                                                    surface_contact_q)
from dexgrasp_dataset.io.dexgraspbench_object import lowest_point, write_object_folder
from dexgrasp_dataset.io.manifest import require_intact
from dexgrasp_dataset.io.meta import read_info
from dexgrasp_dataset.io.models import replay_objects
from dexgrasp_dataset.io.shards import list_shards, safe_name
from dexgrasp_env.errors import InvalidArgumentError

SQUEEZE_FORCE = 4.0
"""Default mean normal force (N) of the squeeze: a few newtons per fingertip."""
PATH_CLEARANCE = 1e-3
"""Deepest penetration (m) allowed along the straight path from a record's own pre-grasp to the
grasp for it to be used (DexGraspBench moves the root pose and the finger targets together)."""
COLUMNS = ["object", "rest_pose", "rest_pose_index", "q", "normals", "forces"]


@dataclass
class ExportSummary:
    """What an export wrote: file count, object folders, and per-record diagnostics: residual pad
    capsule gaps at ``grasp_qpos`` (m, (N, 3)), clipped squeeze joints, the deepest penetration
    of object and table (m) along the straight path from the pre-grasp to the grasp in our scene,
    and the floor shift applied to each record (m)."""

    files: int = 0
    object_folders: dict[str, Path] = field(default_factory=dict)
    gaps: list[np.ndarray] = field(default_factory=list)
    clipped_joints: list[int] = field(default_factory=list)
    pregrasp_depth: list[tuple[float, float]] = field(default_factory=list)
    floor_shift: list[float] = field(default_factory=list)
    pregrasp_in_record: int = 0
    pregrasp_from_record: int = 0

    def report(self) -> str:
        """A few lines: counts and the residual gap / clipping / penetration statistics."""
        if not self.files:
            return "0 grasp files"
        g = np.abs(np.array(self.gaps))
        pre = np.array(self.pregrasp_depth)
        return "\n".join([
            f"{self.files} grasp files, {len(self.object_folders)} object folder(s)",
            f"pad capsule gap at grasp_qpos: |gap| median {np.median(g) * 1e3:.2f} mm, "
            f"max {g.max() * 1e3:.2f} mm",
            f"squeeze: {sum(c > 0 for c in self.clipped_joints)} records with joints clipped "
            f"at limits ({sum(self.clipped_joints)} joints)",
            f"pre-grasp: {self.pregrasp_in_record} records have one, {self.pregrasp_from_record} "
            f"used (the others' straight path hit object or table); approach path max "
            f"penetration object "
            f"{pre[:, 0].max() * 1e3:.2f} mm, table {pre[:, 1].max() * 1e3:.2f} mm; "
            f"{int(np.sum(pre.max(axis=1) > 0))} not clear",
            f"floor shift: max |dz| {np.abs(self.floor_shift).max() * 1e3:.2f} mm"])


def grasp_file_name(name: str, pose_index: int, row: int) -> Path:
    """``<object>/<object>-<pose:02d>-<row:05d>.npy`` (object names made file-name safe)."""
    s = safe_name(name)
    return Path(s) / f"{s}-{int(pose_index):02d}-{int(row):05d}.npy"


def _rows(path: Path) -> dict[str, np.ndarray | list]:
    """One shard's columns as arrays (float64), ``pregrasp_q`` included when present."""
    names = pq.read_schema(path).names
    cols = COLUMNS + (["pregrasp_q"] if "pregrasp_q" in names else [])
    t = pq.read_table(path, columns=cols)
    out: dict[str, np.ndarray | list] = {"object": t.column("object").to_pylist()}
    for c in cols[1:]:
        width = getattr(t.schema.field(c).type, "list_size", 1)
        a = np.array([np.full(width, np.nan) if v is None else v for v in t.column(c).to_pylist()],
                     float)
        out[c] = a.reshape(len(a), 3, 3) if c in ("normals", "forces") else a
    return out


def record_pregrasp(rec: dict) -> np.ndarray | None:
    """The record's own pre-grasp ``pregrasp_q`` (22,), or None where the dataset has no such
    column or the record has none (NaN, as uncertified records store it)."""
    pre = rec.get("pregrasp_q")
    if pre is None or not np.all(np.isfinite(pre)):
        return None
    return np.asarray(pre, float)


def grasp_dict(kin, scene: HandObjectScene, rec: dict, obj_path: Path, floor_z: float,
               squeeze_force: float, kp: float) -> tuple[dict, dict]:
    """The DexGraspBench dict of one record ``rec`` (``q`` (22,), ``rest_pose`` (7,), ``normals``
    and ``forces`` (3, 3), optional ``pregrasp_q`` (22,): see :func:`record_pregrasp`);
    ``floor_z`` (m) the object's lowest point at its rest pose, removed from every height.
    Returns the dict and its diagnostics."""
    lo, hi = kin.lower.numpy(), kin.upper.numpy()
    q_pre, q_grasp, forces, diag = exported_q(kin, scene, rec, squeeze_force)
    q_squeeze, clipped = squeeze_q(kin, q_grasp, forces, lo, hi, kp)
    pose = np.asarray(rec["rest_pose"], float).copy()
    pose[3:7] /= np.linalg.norm(pose[3:7])
    pose[2] -= floor_z
    grasp = {"obj_path": str(obj_path), "obj_scale": 1.0, "obj_pose": pose}
    for key, qq in (("pregrasp_qpos", q_pre), ("grasp_qpos", q_grasp), ("squeeze_qpos", q_squeeze)):
        qpos = root_qpos(qq)
        qpos[2] -= floor_z
        grasp[key] = qpos
    return grasp, {**diag, "clipped": clipped}


def exported_q(kin, scene: HandObjectScene, rec: dict, squeeze_force: float = SQUEEZE_FORCE
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray, dict]:
    """What the export gives DexGraspBench for ``rec`` (see :func:`grasp_dict`), in our layout:
    the pre-grasp and the contact pose ``q`` (22,) each, the squeeze forces (3, 3) N (the
    record's, scaled to ``squeeze_force`` N mean normal force), and diagnostics (``gaps``,
    ``pregrasp_depth``, ``own_pregrasp``). ``DexGrasp-v0`` under the ``dexgraspbench`` preset
    turns the forces into the same squeeze target ``q + J^T f / kp``."""
    lo, hi = kin.lower.numpy(), kin.upper.numpy()
    q_grasp, gaps = surface_contact_q(kin, scene, rec["q"], rec["normals"])
    forces = scaled_forces(rec["forces"], rec["normals"], squeeze_force)
    q_pre, own = record_pregrasp(rec), False
    if q_pre is not None:
        depth = approach_depth(scene, q_pre, q_grasp)
        own = max(depth) <= PATH_CLEARANCE
    if not own:
        pre = pregrasp_q(scene, q_grasp, rec["normals"], lo, hi)
        q_pre, depth = pre.q, (pre.object_depth, pre.table_depth)
    return q_pre, q_grasp, forces, {"gaps": gaps, "pregrasp_depth": depth, "own_pregrasp": own}


def export_dexgraspbench(dataset_dir: str | Path, out_dir: str | Path, *,
                         objects_dir: str | Path | None = None,
                         squeeze_force: float = SQUEEZE_FORCE, kp: float = FINGER_KP,
                         use_record_pregrasp: bool = False) -> ExportSummary:
    """Write every record of a dataset folder as a DexGraspBench grasp file (module docstring).

    Args:
        dataset_dir: a folder written by ``dexgrasp-dataset generate``.
        out_dir: the grasp directory to give DexGraspBench (``grasp_dir``).
        objects_dir: where the object folders go (default ``<out_dir>_objects``).
        squeeze_force: mean normal force (N) the squeeze target commands per grasping pad.
        kp: the evaluator's finger servo gain (N m / rad).
        use_record_pregrasp: take each record's ``pregrasp_q`` where it has one and its path is
            clear; False (default) always computes the pre-grasp for DexGraspBench's motion
            (:func:`~.dexgraspbench_hand.pregrasp_q`): DexGraspBench moves the wrist and closes
            the fingers together, a motion the record's pre-grasp (certified for our executor's
            wrist-then-fingers approach) was not checked for (docs/dataset.md, "Export").
    """
    if not (np.isfinite(squeeze_force) and squeeze_force > 0):
        raise InvalidArgumentError(f"squeeze_force must be > 0 N, got {squeeze_force!r}")
    root, out = Path(dataset_dir), Path(out_dir).resolve()
    objects = Path(objects_dir).resolve() if objects_dir else out.parent / f"{out.name}_objects"
    params = read_info(root)["parameters"]
    shards = list_shards(root)
    require_intact(root, shards)
    specs = {name: obj.spec for name, obj in replay_objects(root).items()}  # replayable as made
    kin = cached_kinematics(params["hand"])
    summary = ExportSummary()
    for shard in shards:
        cols = _rows(shard)
        for row, name in enumerate(cols["object"]):
            spec = specs.get(name, name)
            asset = cached_asset(spec, params["mesh_density"])
            if name not in summary.object_folders:
                summary.object_folders[name] = write_object_folder(asset, objects / safe_name(name)).path
            rec = {k: v[row] for k, v in cols.items()
                   if k != "object" and (use_record_pregrasp or k != "pregrasp_q")}
            if row == 0:  # one rest pose per shard
                scene = HandObjectScene(cached_model(spec, params["mesh_density"], params["hand"],
                                                     params.get("physics", "default")), rec["rest_pose"])
                floor_z = lowest_point(asset, rec["rest_pose"])
            grasp, diag = grasp_dict(kin, scene, rec, summary.object_folders[name], floor_z,
                                     squeeze_force, kp)
            path = out / grasp_file_name(name, int(rec["rest_pose_index"]), row)
            path.parent.mkdir(parents=True, exist_ok=True)
            np.save(path, grasp, allow_pickle=True)
            summary.files += 1
            summary.gaps.append(diag["gaps"])
            summary.clipped_joints.append(diag["clipped"])
            summary.pregrasp_depth.append(diag["pregrasp_depth"])
            summary.floor_shift.append(-floor_z)
            summary.pregrasp_from_record += int(diag["own_pregrasp"])
            summary.pregrasp_in_record += int(record_pregrasp(rec) is not None)
    return summary


__all__ = ["COLUMNS", "ExportSummary", "PATH_CLEARANCE", "SQUEEZE_FORCE", "export_dexgraspbench",
           "exported_q", "grasp_dict",
           "grasp_file_name", "record_pregrasp"]
