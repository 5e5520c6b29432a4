"""The dataset's Parquet schema (docs/dataset.md): one row per verified grasp."""

from __future__ import annotations

from typing import Final

import numpy as np
import pyarrow as pa

SCHEMA_VERSION: Final = 1

SCHEMA: Final = pa.schema(
    [
        ("object", pa.string()),
        ("rest_pose", pa.list_(pa.float32(), 7)),
        ("rest_pose_index", pa.int32()),
        ("point_cloud", pa.list_(pa.list_(pa.float32(), 3))),
        ("q", pa.list_(pa.float32(), 22)),
        ("contacts", pa.list_(pa.float32(), 9)),
        ("normals", pa.list_(pa.float32(), 9)),
        ("forces", pa.list_(pa.float32(), 9)),
        ("assignment", pa.list_(pa.int16(), 3)),
        ("residual", pa.float32()),
    ]
)
"""Columns: object name; rest pose (position m, quaternion w x y z); its index; the stored point
cloud (world frame, m); q (22, design convention); contacts, normals, forces (3 x 3 flattened row
per finger thumb, index, middle; world frame; m, unit, N); point indices; QP residual."""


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
) -> pa.Table:
    """Build the table for one shard: ``B`` rows of one (object, rest pose).

    Shapes: rest_pose (7,), point_cloud (n, 3), q (B, 22), contacts/normals/forces (B, 3, 3),
    assignment (B, 3), residual (B,).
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
        _fixed(q, 22, pa.float32()),
        _fixed(contacts, 9, pa.float32()),
        _fixed(normals, 9, pa.float32()),
        _fixed(forces, 9, pa.float32()),
        _fixed(assignment, 3, pa.int16()),
        pa.array(np.asarray(residual, np.float32)),
    ]
    return pa.Table.from_arrays(columns, schema=SCHEMA)


__all__ = ["SCHEMA", "SCHEMA_VERSION", "records_table"]
