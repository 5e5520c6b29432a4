"""``dexgrasp-dataset stats``: per-object and per-pose record counts, and a summary PNG
(counts per rest pose, and one rendered example grasp per object)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from dexgrasp_dataset.io.meta import list_failures, read_json
from dexgrasp_dataset.io.models import replay_objects
from dexgrasp_dataset.io.reader import load


def counts(dataset_dir: str | Path) -> dict[str, dict[int, int]]:
    """Object name -> {rest pose index: records} of a dataset folder (published shards)."""
    t = load(dataset_dir).table(["object", "rest_pose_index"])
    out: dict[str, dict[int, int]] = {}
    for name, pose in zip(t.column("object").to_pylist(), t.column("rest_pose_index").to_pylist()):
        out.setdefault(name, {})
        out[name][pose] = out[name].get(pose, 0) + 1
    for d in map(read_json, sorted((Path(dataset_dir) / "meta").glob("object-*.json"))):
        for i in range(len(d["poses"])):
            if (Path(dataset_dir) / f"shard-{_safe(d['name'])}-{i:02d}.parquet").exists():
                out.setdefault(d["name"], {}).setdefault(i, 0)
    return out


def _safe(name: str) -> str:
    from dexgrasp_dataset.io.shards import safe_name

    return safe_name(name)


def format_counts(table: dict[str, dict[int, int]]) -> str:
    """A plain-text table: one line per object with per-pose counts and the total."""
    lines = [f"{'object':<24} {'poses':>5} {'records':>9}  per pose"]
    for name, per in table.items():
        poses = " ".join(f"{i}:{n}" for i, n in sorted(per.items()))
        lines.append(f"{name:<24} {len(per):>5} {sum(per.values()):>9}  {poses}")
    lines.append(f"{'total':<24} {sum(len(p) for p in table.values()):>5} "
                 f"{sum(sum(p.values()) for p in table.values()):>9}")
    return "\n".join(lines)


def stats_png(dataset_dir: str | Path, png: str | Path, render: bool = True) -> Path:
    """Write the summary figure: a bar chart of records per (object, pose) and, with ``render``,
    one MuJoCo render of the first stored grasp of each object."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    table = counts(dataset_dir)
    examples = _examples(dataset_dir) if render else {}
    ncols = max(1, len(examples))
    fig = plt.figure(figsize=(max(8, 3.2 * ncols), 7 if examples else 4))
    ax = fig.add_subplot(2 if examples else 1, 1, 1)
    labels = [f"{n}\npose {i}" for n, per in table.items() for i in sorted(per)]
    values = [per[i] for per in table.values() for i in sorted(per)]
    ax.bar(range(len(values)), values, color="tab:blue")
    ax.set_xticks(range(len(values)), labels, fontsize=7)
    ax.set_ylabel("verified grasps")
    ax.set_title(f"{Path(dataset_dir).name}: {sum(values)} grasps")
    for k, (name, image) in enumerate(examples.items()):
        sub = fig.add_subplot(2, ncols, ncols + k + 1)
        sub.imshow(image)
        sub.set_title(name, fontsize=8)
        sub.axis("off")
    fig.tight_layout()
    fig.savefig(png, dpi=100)
    plt.close(fig)
    return Path(png)


def _examples(dataset_dir: str | Path) -> dict[str, np.ndarray]:
    from dexgrasp_dataset.run.render import render_grasp

    reader = load(dataset_dir)
    params = reader.info["parameters"]
    specs = {name: obj.spec for name, obj in replay_objects(dataset_dir).items()}
    t = reader.table(["object", "q", "rest_pose"])
    out: dict[str, np.ndarray] = {}
    for i, name in enumerate(t.column("object").to_pylist()):
        if name in out:
            continue
        q = np.asarray(t.column("q")[i].as_py(), float)
        pose = np.asarray(t.column("rest_pose")[i].as_py(), float)
        out[name] = render_grasp(specs.get(name, name), q, pose, mesh_density=params["mesh_density"],
                                 hand=params["hand"], physics=params["physics"])
    return out


def failures_text(dataset_dir: str | Path) -> str:
    """One line per failed task of a dataset folder (empty string when none)."""
    lines = []
    for f in list_failures(Path(dataset_dir)):
        last = f["error"].strip().splitlines()[-1] if f["error"] else "?"
        lines.append(f"FAILED {f['object']} pose {f['pose_index']}: {last}")
    return "\n".join(lines)


__all__ = ["counts", "failures_text", "format_counts", "stats_png"]
