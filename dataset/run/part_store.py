"""Finished parts of a pose kept on disk until the pose's shard is published, so that a killed
run loses at most the parts still running.

A pose run in P parts (:mod:`dexgrasp_dataset.run.parts`) is published as one shard when its
last part returns; a run killed before that would otherwise lose every finished part of the
pose (with a cap of 1,450 records a part of a hard pose is an hour of one core). Each part that
returns without error is written to ``meta/parts/part-<object>-<pose:02d>-<j>of<P>.npz``
(atomically, no pickled objects: arrays, plus a JSON header for the counts and stage times); a
resumed run loads them and runs only the missing parts, and the files are deleted once the
shard is published. A part's records depend only on the seed, the pose, ``j``, P and the
parameters (which ``meta/info.json`` pins for the folder), so the shard of a resumed run is the
shard of an uninterrupted one, byte for byte.
"""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any

import numpy as np

from dexgrasp_dataset.io.meta import json_default
from dexgrasp_dataset.io.shards import atomic_write_bytes, safe_name
from dexgrasp_dataset.run.task import PoseResult

_COL, _CERT, _HEADER = "col:", "cert:", "header"


def part_dir(out_dir: Path) -> Path:
    """``<out>/meta/parts`` (created by the first :func:`save_part` only, so that a resumed
    dataset without parts gains no folder)."""
    return Path(out_dir) / "meta" / "parts"


def part_path(out_dir: Path, name: str, pose_index: int, part: int, parts: int) -> Path:
    """``meta/parts/part-<object>-<pose:02d>-<part>of<parts>.npz``."""
    return part_dir(out_dir) / f"part-{safe_name(name)}-{pose_index:02d}-{part}of{parts}.npz"


def save_part(out_dir: Path, res: PoseResult, parts: int) -> Path | None:
    """Write the finished part ``res`` (one of ``parts``); a part that failed (``error`` set or
    no columns) is not kept, so a resumed run retries it. Returns the file written, or None."""
    if res.error is not None or res.columns is None:
        return None
    arrays: dict[str, np.ndarray] = {}
    lists: list[str] = []
    for key, value in res.columns.items():
        if key != "certificate":
            arrays[_COL + key] = np.asarray(value)
    for key, value in (res.columns.get("certificate") or {}).items():
        if isinstance(value, list):
            lists.append(key)
        arrays[_CERT + key] = np.asarray(value, dtype=str) if isinstance(value, list) else np.asarray(value)
    header = {"spec": res.spec, "name": res.name, "pose_index": res.pose_index, "part": res.part,
              "parts": parts, "times": res.times, "counts": res.counts, "list_keys": lists,
              "has_certificate": "certificate" in res.columns,
              "scalars": [k for k, v in res.columns.items() if k != "certificate" and np.ndim(v) == 0]}
    arrays[_HEADER] = np.asarray(json.dumps(header, default=json_default))
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    path = part_path(out_dir, res.name, res.pose_index, res.part, parts)
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_bytes(path, buffer.getvalue())
    return path


def load_parts(out_dir: Path, name: str, pose_index: int, parts: int) -> dict[int, PoseResult]:
    """The stored finished parts of (object ``name``, pose) run in ``parts`` parts, by part
    index. A file that does not read (a disk fault) is deleted and its part runs again."""
    found: dict[int, PoseResult] = {}
    for part in range(parts):
        path = part_path(out_dir, name, pose_index, part, parts)
        if not path.exists():
            continue
        try:
            found[part] = _read(path)
        except (OSError, ValueError, KeyError, json.JSONDecodeError):
            path.unlink(missing_ok=True)
    return found


def clear_parts(out_dir: Path, name: str, pose_index: int) -> None:
    """Delete every stored part of (object ``name``, pose), whatever its part count."""
    # a missing folder globs to nothing
    for path in part_dir(out_dir).glob(f"part-{safe_name(name)}-{pose_index:02d}-*of*.npz"):
        path.unlink(missing_ok=True)


def _read(path: Path) -> PoseResult:
    with np.load(path, allow_pickle=False) as data:
        header = json.loads(str(data[_HEADER]))
        columns: dict[str, Any] = {}
        for key in data.files:
            if key.startswith(_COL):
                col = key[len(_COL):]
                columns[col] = data[key].item() if col in header["scalars"] else data[key]
        if header["has_certificate"]:
            columns["certificate"] = {
                key[len(_CERT):]: (data[key].tolist() if key[len(_CERT):] in header["list_keys"] else data[key])
                for key in data.files if key.startswith(_CERT)}
    return PoseResult(spec=header["spec"], name=header["name"], pose_index=header["pose_index"],
                      part=header["part"], columns=columns, times=header["times"],
                      counts=header["counts"])


__all__ = ["clear_parts", "load_parts", "part_dir", "part_path", "save_part"]
