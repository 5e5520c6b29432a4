"""The dataset's Parquet schema (docs/dataset.md): one row per verified grasp."""

from __future__ import annotations

from typing import Final

import numpy as np
import pyarrow as pa

from dexgrasp_env.errors import InvalidArgumentError

SCHEMA_VERSION: Final = 3
Q_SIZE: Final = 22
"""Length of a stored hand configuration ``q``: the 6 wrist entries and 16 finger joints of both
shipped hands (Allegro, LEAP); a hand with another joint count needs a schema version."""

CERTIFICATE_COLUMNS: Final = {
    "certified": (pa.bool_(), None),
    "failed": (pa.string(), None),
    "squeezed": (pa.bool_(), None),
    "pregrasp_q": (pa.float32(), Q_SIZE),
    "pad_contacts": (pa.float32(), 9),
    "pad_normals": (pa.float32(), 9),
    "pad_depths": (pa.float32(), 3),  # Certificate.pad_penetrations (schema 3 named it so)
    "pad_offsets": (pa.float32(), 3),
    "support_gaps": (pa.float32(), 3),
    "hand_clearance": (pa.float32(), None),
    "critical_mu": (pa.float32(), None),
    "max_normal_force": (pa.float32(), None),
    "max_joint_torque": (pa.float32(), None),
    "approach_clearance": (pa.float32(), None),
    "capacity_kg": (pa.float32(), None),
    "push_capacity_kg": (pa.float32(), None),
    "required_kg": (pa.float32(), None),
    "analytic_capacity_kg": (pa.float32(), None),
}
"""The certificate's columns (schema version 3): whether the record's certificate holds; the checks
that failed, in the order checked, comma-separated ("" when certified; the first is the first that
failed); whether ``forces`` are the certificate's squeeze at the pads' real contacts (else the
internal-force QP's at the stored contacts); the certified pre-grasp (22,); each grasping pad geom's real contact point (3 x 3, m,
world) and the object's outward normal there; the pads' penetration depths (3,) m and distances to
the planned contacts (3,) m; the pads' support gaps against the observed cloud (3,) m (NaN: the
true model); the hand's smallest clearance at the grasp (m); the smallest friction coefficient at which
the real contacts are wrench-feasible; the largest normal force (N) and joint torque (N m) over
the analytic load cases; the approach path's worst clearance margin (m); the simulated payload
capacities (kg) through ``lift`` and ``six_direction`` (NaN: not simulated); the payload (kg) a
certified record holds; the point-contact model's payload estimate (kg). Version 3 (the simulated
certificate) added failed, squeezed, pad_offsets, support_gaps, hand_clearance and the four
payload columns."""

SCHEMA: Final = pa.schema(
    [
        ("object", pa.string()),
        ("rest_pose", pa.list_(pa.float32(), 7)),
        ("rest_pose_index", pa.int32()),
        ("point_cloud", pa.list_(pa.list_(pa.float32(), 3))),
        ("q", pa.list_(pa.float32(), Q_SIZE)),
        ("contacts", pa.list_(pa.float32(), 9)),
        ("normals", pa.list_(pa.float32(), 9)),
        ("forces", pa.list_(pa.float32(), 9)),
        ("assignment", pa.list_(pa.int16(), 3)),
        ("residual", pa.float32()),
        *[(name, pa.list_(t, w) if w else t) for name, (t, w) in CERTIFICATE_COLUMNS.items()],
    ]
)
"""Columns: object name; rest pose (position m, quaternion w x y z); its index; the stored point
cloud (world frame, m); q (22, design convention); contacts, normals, forces (3 x 3 flattened row
per finger thumb, index, middle; world frame; m, unit, N); point indices; QP residual."""


CLOUDS_SCHEMA: Final = pa.schema(
    [
        ("object", pa.string()),
        ("rest_pose_index", pa.int32()),
        ("cloud_index", pa.int32()),
        ("rest_pose", pa.list_(pa.float64(), 7)),
        ("object_pose", pa.list_(pa.float64(), 7)),
        ("yaw", pa.float64()),
        ("shift", pa.list_(pa.float64(), 2)),
        ("reset_seed", pa.int64()),
        ("point_cloud", pa.list_(pa.list_(pa.float32(), 3))),
        ("model_cloud", pa.list_(pa.list_(pa.float32(), 3))),
        ("model_digest", pa.string()),
    ]
)
"""Camera clouds (``clouds-<object>-<pose>.parquet``, one row per cloud): object name; rest pose
index; cloud index 0..K-1; the dataset's rest pose (7,) the shard's records are stored at
(position m, quaternion w x y z, world); ``object_pose`` (7,) the object pose the cloud was
rendered at: the rest pose turned by ``yaw`` (rad) about the vertical through its position and
shifted by ``shift`` (2,) m in x, y; the env ``reset`` seed of the cloud's resampling; the fused
camera cloud (n, 3) (world frame, m); what the planners' perception
(:func:`dexgrasp_env.perception.perceive`) made of it: ``model_cloud`` (m, 3), the segmented,
denoised object points the planner's CVAE receives (world frame, m), and ``model_digest``, the
:attr:`~dexgrasp_env.perception.ObjectModel.digest` of the object model (empty cloud and digest
where perception refused the cloud). Files written before the model columns lack them. A record's point ``x`` (rest-pose frame) is at
``R_o R_r^T (x - p_r) + p_o`` in the cloud's scene (``_r``: rest pose, ``_o``: object pose)."""


def clouds_table(object_name: str, rest_pose_index: int, rest_pose: np.ndarray,
                 object_poses: np.ndarray, yaws: np.ndarray, shifts: np.ndarray,
                 reset_seeds: np.ndarray, clouds: list[np.ndarray], model_clouds: list[np.ndarray],
                 model_digests: list[str]) -> pa.Table:
    """The camera-cloud table of one (object, rest pose): ``K`` rows (see :data:`CLOUDS_SCHEMA`).

    Shapes: rest_pose (7,), object_poses (K, 7), yaws (K,) rad, shifts (K, 2) m, reset_seeds
    (K,), clouds and model_clouds K arrays (n_k, 3) and (m_k, 3) m (world frame), model_digests
    K strings."""
    k = len(clouds)
    if not len(model_clouds) == len(model_digests) == k:
        raise InvalidArgumentError(f"need one model cloud and digest per cloud ({k}), got "
                                   f"{len(model_clouds)} and {len(model_digests)}")
    columns = [
        pa.array([object_name] * k, pa.string()),
        pa.array(np.full(k, rest_pose_index, np.int32)),
        pa.array(np.arange(k, dtype=np.int32)),
        _fixed(np.tile(np.asarray(rest_pose, float), (k, 1)), 7, pa.float64()),
        _fixed(np.asarray(object_poses, float).reshape(k, 7), 7, pa.float64()),
        pa.array(np.asarray(yaws, float)),
        _fixed(np.asarray(shifts, float).reshape(k, 2), 2, pa.float64()),
        pa.array(np.asarray(reset_seeds, np.int64)),
        _cloud_rows(clouds),
        _cloud_rows(model_clouds),
        pa.array([str(d) for d in model_digests], pa.string()),
    ]
    return pa.Table.from_arrays(columns, schema=CLOUDS_SCHEMA)


def _cloud_rows(clouds: list[np.ndarray]) -> pa.Array:
    """One list of (x, y, z) float32 rows per cloud (K arrays (n_k, 3))."""
    offsets = pa.array(np.cumsum([0] + [len(c) for c in clouds]).astype(np.int32))
    pts = np.concatenate([np.asarray(c, np.float32).reshape(-1, 3) for c in clouds]) if clouds else \
        np.zeros((0, 3), np.float32)
    rows = pa.ListArray.from_arrays(offsets, _fixed(pts, 3, pa.float32()))
    return rows.cast(CLOUDS_SCHEMA.field("point_cloud").type)


def _fixed(values: np.ndarray, width: int, dtype: pa.DataType) -> pa.FixedSizeListArray:
    flat = pa.array(np.ascontiguousarray(values, dtype=dtype.to_pandas_dtype()).reshape(-1))
    return pa.FixedSizeListArray.from_arrays(flat, width)


def records_table(
    object_name: str,
    rest_pose: np.ndarray,
    rest_pose_index: int,
    point_cloud: np.ndarray,
    q: np.ndarray,
    contacts: np.ndarray,
    normals: np.ndarray,
    forces: np.ndarray,
    assignment: np.ndarray,
    residual: np.ndarray,
    certificate: dict[str, np.ndarray] | None = None,
) -> pa.Table:
    """Build the table for one shard: ``B`` rows of one (object, rest pose).

    Shapes: rest_pose (7,), point_cloud (n, 3), q (B, 22), contacts/normals/forces (B, 3, 3),
    assignment (B, 3), residual (B,); ``certificate`` maps the names of
    :data:`CERTIFICATE_COLUMNS` to (B, ...) arrays (missing ones: False / NaN).
    """
    b = len(q)
    cloud = _fixed(np.asarray(point_cloud), 3, pa.float32())
    offsets = pa.array(np.arange(b + 1, dtype=np.int32) * len(point_cloud))
    cloud_rows = pa.ListArray.from_arrays(offsets, pa.concat_arrays([cloud] * b) if b else cloud[:0])
    columns = [
        pa.array([object_name] * b, pa.string()),
        _fixed(np.tile(np.asarray(rest_pose, float), (b, 1)), 7, pa.float32()),
        pa.array(np.full(b, rest_pose_index, np.int32)),
        cloud_rows.cast(SCHEMA.field("point_cloud").type),
        _fixed(q, Q_SIZE, pa.float32()),
        _fixed(contacts, 9, pa.float32()),
        _fixed(normals, 9, pa.float32()),
        _fixed(forces, 9, pa.float32()),
        _fixed(assignment, 3, pa.int16()),
        pa.array(np.asarray(residual, np.float32)),
        *_certificate_columns(certificate or {}, b),
    ]
    return pa.Table.from_arrays(columns, schema=SCHEMA)


def _certificate_columns(values: dict[str, np.ndarray], rows: int) -> list[pa.Array]:
    out = []
    for name, (dtype, width) in CERTIFICATE_COLUMNS.items():
        if dtype == pa.bool_():
            out.append(pa.array(np.asarray(values.get(name, np.zeros(rows, bool)), bool)))
            continue
        if dtype == pa.string():
            out.append(pa.array([str(v) for v in values.get(name, [""] * rows)], pa.string()))
            continue
        shape = (rows, width) if width else (rows,)
        data = np.asarray(values.get(name, np.full(shape, np.nan)), np.float32).reshape(shape)
        out.append(_fixed(data, width, dtype) if width else pa.array(data))
    return out


__all__ = ["CERTIFICATE_COLUMNS", "CLOUDS_SCHEMA", "Q_SIZE", "SCHEMA", "SCHEMA_VERSION", "clouds_table",
           "records_table"]
