"""``meta/``: ``info.json`` (schema version, hand, objects, every parameter and seed), one JSON per
object (its rest poses), one JSON per finished task (its counts and stage times: where its
candidates went and why it stopped) and one per failed task. All written atomically."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from dexgrasp_env.errors import DatasetError, InvalidArgumentError
from dexgrasp_dataset.io.shards import atomic_write_bytes, safe_name


def meta_dir(out_dir: Path) -> Path:
    """``<out>/meta`` (created)."""
    path = Path(out_dir) / "meta"
    path.mkdir(parents=True, exist_ok=True)
    return path


def write_json(path: Path, payload: dict[str, Any]) -> None:
    """Atomically write a JSON document (sorted keys, indented)."""
    atomic_write_bytes(path, (json.dumps(payload, indent=2, sort_keys=True) + "\n").encode())


def json_default(value: Any) -> Any:
    """``json.dumps`` default for a task's counts: numpy scalars as plain numbers, else text."""
    return value.item() if hasattr(value, "item") else str(value)


def read_json(path: Path) -> dict[str, Any]:
    """Read a JSON document written by :func:`write_json` (a JSON object).

    Raises:
        DatasetError: the file is unreadable, not JSON, or not a JSON object (naming the file).
    """
    path = Path(path)
    try:
        doc = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
        raise DatasetError(f"{path} is not a readable JSON file ({type(err).__name__}: {err}); "
                           f"{_REPAIR.get(path.name, _REPAIR_OTHER)}") from err
    if not isinstance(doc, dict):
        raise DatasetError(f"{path} must hold a JSON object, got {type(doc).__name__}; "
                           f"{_REPAIR.get(path.name, _REPAIR_OTHER)}")
    return doc


_REPAIR = {"info.json": "it holds the run's parameters and seeds: restore it from a copy, or "
                        "generate the dataset again into a new folder",
           "manifest.json": "delete it: rerunning generate rebuilds it from the shards that read "
                            "correctly and regenerates the others"}
_REPAIR_OTHER = "delete it to recompute it (generate resumes)"


def write_info(out_dir: Path, info: dict[str, Any]) -> None:
    """Write ``meta/info.json``; on resume the generation parameters must match the stored ones."""
    path = meta_dir(out_dir) / "info.json"
    if path.exists():
        old = _canonical({**_BEFORE_FIELDS, **read_info(out_dir)["parameters"]})
        new = _canonical({**_BEFORE_FIELDS, **info.get("parameters", {})})
        diff = sorted(k for k in set(old) | set(new) if old.get(k) != new.get(k))
        if diff:
            changes = ", ".join(f"{k}: {old.get(k)!r} -> {new.get(k)!r}" for k in diff)
            raise InvalidArgumentError(
                f"{out_dir} holds a dataset generated with other parameters ({changes}); "
                "use the same parameters to resume, or a new --out folder"
            )
        merged = read_json(path)
        merged["objects"] = sorted(set(merged.get("objects", [])) | set(info.get("objects", [])))
        models = {**merged.get("object_models", {}), **info.get("object_models", {})}
        info = {**info, "objects": merged["objects"], "object_models": models}
    write_json(path, info)


_BEFORE_FIELDS = {"parts_per_pose": 1}
"""Parameters added later, with the value every dataset written before them was made with (so
that such a dataset resumes; a parameter missing on either side of the comparison has it)."""


def _canonical(params: dict[str, Any]) -> dict[str, Any]:
    """``params`` under today's names, so that a dataset written before a rename resumes: its
    hand under its registered name (``"builtin"``, as datasets written before the hand registry
    say, is the Allegro's alias) and its certificate's fields and gates under today's names
    (:func:`~dexgrasp_env.certificate.current_parameters`: ``f_min`` -> ``squeeze_min`` ...)."""
    from dexgrasp_env.certificate import current_parameters
    from dexgrasp_env.errors import UnknownNameError
    from dexgrasp_env.hand import HANDS

    out = dict(params)
    if isinstance(out.get("certificate"), dict):
        out["certificate"] = current_parameters(out["certificate"])
    try:
        return {**out, "hand": HANDS.canonical(str(out["hand"]))} if "hand" in out else out
    except UnknownNameError:
        return out


def record_object_models(out_dir: Path, models: dict[str, dict[str, Any]]) -> None:
    """Add ``models`` (object name -> :func:`object_model`) to ``meta/info.json``."""
    info = read_info(out_dir)
    merged = {**info.get("object_models", {}), **models}
    if merged != info.get("object_models"):
        write_json(Path(out_dir) / "meta" / "info.json", {**info, "object_models": merged})


def object_model(spec: str, mass: float, mesh_sha256: str | None) -> dict[str, Any]:
    """What replaying an object's records needs: the spec it was generated from (catalog name,
    ``ycb:`` name or mesh path), the mass (kg) the generator simulated and, for a mesh file, the
    SHA-256 of its bytes (so a changed file is refused, not replayed as something else)."""
    return {"spec": spec, "mass": float(mass), "mesh_sha256": mesh_sha256}


def read_info(out_dir: Path) -> dict[str, Any]:
    """Read ``meta/info.json`` of a dataset folder.

    Raises:
        InvalidArgumentError: no ``meta/info.json`` (not a dataset folder).
        DatasetError: it is corrupt or lacks its ``parameters`` (naming the file).
    """
    path = Path(out_dir) / "meta" / "info.json"
    if not path.is_file():
        raise InvalidArgumentError(f"{out_dir} is not a dataset folder: no meta/info.json")
    info = read_json(path)
    for key, kind in (("parameters", dict), ("objects", list)):
        if not isinstance(info.get(key), kind):
            raise DatasetError(f"{path} lacks its {key!r} ({kind.__name__}); "
                               f"{_REPAIR['info.json']}")
    return info


def object_meta_path(out_dir: Path, object_name: str) -> Path:
    """``meta/object-<name>.json``: the object's rest poses and point sample."""
    return meta_dir(out_dir) / f"object-{safe_name(object_name)}.json"


def object_specs(out_dir: Path) -> dict[str, str]:
    """Object name -> the spec it was generated from (catalog name, ``ycb:`` name or mesh path),
    from the ``meta/object-*.json`` files of a dataset folder."""
    out = {}
    for path in sorted((Path(out_dir) / "meta").glob("object-*.json")):
        doc = read_json(path)
        if not isinstance(doc.get("name"), str) or not isinstance(doc.get("spec"), str):
            raise DatasetError(f"{path} lacks the object's 'name' and 'spec'; {_REPAIR_OTHER}")
        out[doc["name"]] = doc["spec"]
    return out


def failure_path(out_dir: Path, object_name: str, pose_index: int | None) -> Path:
    """``meta/failed-<name>[-<pose>].json``: why a task failed (removed once it succeeds)."""
    tag = "" if pose_index is None else f"-{pose_index:02d}"
    return meta_dir(out_dir) / f"failed-{safe_name(object_name)}{tag}.json"


def task_report_path(out_dir: Path, object_name: str, pose_index: int) -> Path:
    """``meta/task-<name>-<pose>.json``: the counts and stage times of the task that wrote the
    shard of (object, pose): how many candidates, IK attempts and records, where the others were
    lost, and why it stopped (``stopped_by``)."""
    return meta_dir(out_dir) / f"task-{safe_name(object_name)}-{pose_index:02d}.json"


def list_task_reports(out_dir: Path) -> list[dict[str, Any]]:
    """Every task report of a dataset folder (``object``, ``pose_index``, ``counts``, ``times``)."""
    return [read_json(p) for p in sorted(meta_dir(out_dir).glob("task-*.json"))]


def list_failures(out_dir: Path) -> list[dict[str, Any]]:
    """All failure records of a dataset folder."""
    return [read_json(p) for p in sorted(meta_dir(out_dir).glob("failed-*.json"))]


__all__ = [
    "failure_path",
    "json_default",
    "list_failures",
    "meta_dir",
    "object_meta_path",
    "object_model",
    "object_specs",
    "read_info",
    "read_json",
    "record_object_models",
    "write_info",
    "write_json",
]
