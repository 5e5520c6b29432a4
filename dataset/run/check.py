"""``dexgrasp-dataset check DIR``: every shard against the manifest, every expected shard present,
every object replayable.

- **broken**: a shard file whose Parquet footer does not read, or whose row count or content hash
  differs from ``meta/manifest.json`` (:func:`~dexgrasp_dataset.io.manifest.shard_problem`);
- **missing**: a shard the manifest lists, or that an object's rest poses (``meta/object-*.json``)
  call for, that is not on disk (with the task's failure when it failed);
- **unlisted**: a readable shard with no manifest entry (written before manifests; the next
  ``generate`` lists it): not an error;
- **objects**: an object whose replay would not be faithful (:mod:`dexgrasp_dataset.io.models`).

A rerun of the same ``generate`` command regenerates what is broken or missing.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from dexgrasp_dataset.caches import is_mesh_path
from dexgrasp_dataset.io import meta
from dexgrasp_dataset.io.manifest import read_manifest, shard_problem
from dexgrasp_dataset.io.models import object_problems
from dexgrasp_dataset.io.shards import list_shards, shard_path


@dataclass
class CheckReport:
    """What :func:`check_dataset` found; each dict maps a shard (or object) name to the problem."""

    ok: list[str] = field(default_factory=list)
    broken: dict[str, str] = field(default_factory=dict)
    missing: dict[str, str] = field(default_factory=dict)
    unlisted: list[str] = field(default_factory=list)
    objects: dict[str, str] = field(default_factory=dict)

    @property
    def intact(self) -> bool:
        """No broken or missing shard and every object replayable."""
        return not (self.broken or self.missing or self.objects)

    def lines(self) -> list[str]:
        """One line per problem, then a summary line."""
        out = [f"BROKEN  {n}: {w}" for n, w in sorted(self.broken.items())]
        out += [f"MISSING {n}: {w}" for n, w in sorted(self.missing.items())]
        out += [f"OBJECT  {n}: {w}" for n, w in sorted(self.objects.items())]
        out += [f"unlisted {n} (readable; the next generate run lists it)" for n in self.unlisted]
        out.append(f"{len(self.ok) + len(self.unlisted)} shards intact, {len(self.broken)} broken, "
                   f"{len(self.missing)} missing, {len(self.objects)} objects not replayable")
        return out


def _expected(root: Path) -> dict[str, str]:
    """Shard name -> why it should exist (its object's rest pose), from ``meta/object-*.json``."""
    out = {}
    for path in sorted((root / "meta").glob("object-*.json")):
        plan = meta.read_json(path)
        for k, pose in enumerate(plan.get("poses", [])):
            i = int(pose.get("index", k))
            out[shard_path(root, plan["name"], i).name] = f"{plan['name']} rest pose {i}"
    return out


def _failure(root: Path, name: str) -> str | None:
    """The last line of the failure record of the task whose shard is ``name`` (None: none)."""
    for f in meta.list_failures(root):
        spec = str(f.get("object"))
        key = Path(spec).stem if is_mesh_path(spec) else spec
        if f.get("pose_index") is not None and shard_path(root, key, int(f["pose_index"])).name == name:
            lines = str(f.get("error") or "").strip().splitlines()
            return lines[-1] if lines else "?"
    return None


def check_dataset(dataset_dir: str | Path) -> CheckReport:
    """Check a dataset folder (module docstring); reads every shard's bytes once.

    Raises:
        InvalidArgumentError: not a dataset folder; DatasetError: a corrupt ``meta/info.json`` or
            manifest.
    """
    root = Path(dataset_dir)
    meta.read_info(root)
    report = CheckReport()
    listed = read_manifest(root)
    on_disk = {p.name: p for p in list_shards(root)}
    for name, path in on_disk.items():
        problem = shard_problem(path, listed.get(name))
        if problem is not None:
            report.broken[name] = problem
        elif name in listed:
            report.ok.append(name)
        else:
            report.unlisted.append(name)
    wanted = {n: "listed in the manifest" for n in listed} | _expected(root)
    for name, why in wanted.items():
        if name not in on_disk:
            failed = _failure(root, name)
            report.missing[name] = f"{why}; its task failed: {failed}" if failed else \
                f"{why}; not on disk (rerun generate)"
    report.objects = object_problems(root)
    return report


__all__ = ["CheckReport", "check_dataset"]
