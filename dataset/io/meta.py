"""``meta/``: ``info.json`` (schema version, hand, objects, every parameter and seed), one JSON per
object (its rest poses), and one JSON per failed task. All written atomically."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_dataset.io.shards import atomic_write_bytes, safe_name


def meta_dir(out_dir: Path) -> Path:
    """``<out>/meta`` (created)."""
    path = Path(out_dir) / "meta"
    path.mkdir(parents=True, exist_ok=True)
    return path


def write_json(path: Path, payload: dict[str, Any]) -> None:
    """Atomically write a JSON document (sorted keys, indented)."""
    atomic_write_bytes(path, (json.dumps(payload, indent=2, sort_keys=True) + "\n").encode())


def read_json(path: Path) -> dict[str, Any]:
    """Read a JSON document written by :func:`write_json`."""
    return json.loads(Path(path).read_text())


def write_info(out_dir: Path, info: dict[str, Any]) -> None:
    """Write ``meta/info.json``; on resume the generation parameters must match the stored ones."""
    path = meta_dir(out_dir) / "info.json"
    if path.exists():
        old = read_json(path).get("parameters", {})
        new = info.get("parameters", {})
        diff = sorted(k for k in set(old) | set(new) if old.get(k) != new.get(k))
        if diff:
            changes = ", ".join(f"{k}: {old.get(k)!r} -> {new.get(k)!r}" for k in diff)
            raise InvalidArgumentError(
                f"{out_dir} holds a dataset generated with other parameters ({changes}); "
                "use the same parameters to resume, or a new --out folder"
            )
        merged = read_json(path)
        merged["objects"] = sorted(set(merged.get("objects", [])) | set(info.get("objects", [])))
        info = {**info, "objects": merged["objects"]}
    write_json(path, info)


def read_info(out_dir: Path) -> dict[str, Any]:
    """Read ``meta/info.json`` of a dataset folder."""
    path = Path(out_dir) / "meta" / "info.json"
    if not path.is_file():
        raise InvalidArgumentError(f"{out_dir} is not a dataset folder: no meta/info.json")
    return read_json(path)


def object_meta_path(out_dir: Path, object_name: str) -> Path:
    """``meta/object-<name>.json``: the object's rest poses and point sample."""
    return meta_dir(out_dir) / f"object-{safe_name(object_name)}.json"


def object_specs(out_dir: Path) -> dict[str, str]:
    """Object name -> the spec it was generated from (catalog name, ``ycb:`` name or mesh path),
    from the ``meta/object-*.json`` files of a dataset folder."""
    return {d["name"]: d["spec"]
            for d in map(read_json, sorted((Path(out_dir) / "meta").glob("object-*.json")))}


def failure_path(out_dir: Path, object_name: str, pose_index: int | None) -> Path:
    """``meta/failed-<name>[-<pose>].json``: why a task failed (removed once it succeeds)."""
    tag = "" if pose_index is None else f"-{pose_index:02d}"
    return meta_dir(out_dir) / f"failed-{safe_name(object_name)}{tag}.json"


def list_failures(out_dir: Path) -> list[dict[str, Any]]:
    """All failure records of a dataset folder."""
    return [read_json(p) for p in sorted(meta_dir(out_dir).glob("failed-*.json"))]


__all__ = [
    "failure_path",
    "list_failures",
    "meta_dir",
    "object_meta_path",
    "object_specs",
    "read_info",
    "read_json",
    "write_info",
    "write_json",
]
