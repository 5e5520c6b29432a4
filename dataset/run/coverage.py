"""Coverage of a dataset folder: per (object, rest pose), how many records, how spread their
contacts are over the object, and why the task that made them stopped.

The spread answers "did the records explore the object or pile up on one grasp": ``points_used``
is the fraction of the pose's cloud points that some record's finger took, ``spread_cm`` the RMS
distance (cm) of all contact points from their mean, in the object's frame. The task side comes
from ``meta/task-<object>-<pose>.json`` (:func:`dexgrasp_dataset.io.meta.task_report_path`): a
pose with no record says there whether the IK found nothing kinematically feasible or the
certificate rejected what it found.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dexgrasp_dataset.io.meta import list_task_reports
from dexgrasp_dataset.io.reader import load
from dexgrasp_dataset.run.stats import counts as shard_counts
from dexgrasp_env.rotations import quat_to_mat


@dataclass(frozen=True)
class PoseCoverage:
    """One (object, rest pose) of a dataset.

    Attributes:
        object, pose_index: the shard's object and rest-pose index.
        records: records stored; kinematic: kinematically feasible records the task found
            (-1: no task report); ik_attempts: IK attempts the task ran (-1: unknown).
        stopped_by: why the task stopped (:data:`dexgrasp_dataset.run.task.STOP_REASONS`; "?"
            without a report); rejected_by: the certificate's first failed check -> records.
        points_used: fraction of the pose's cloud points some record's finger took (0..1).
        spread_cm: RMS distance (cm) of the records' contact points from their mean, object frame.
    """

    object: str
    pose_index: int
    records: int
    kinematic: int
    ik_attempts: int
    stopped_by: str
    rejected_by: dict[str, int]
    points_used: float
    spread_cm: float


def pose_coverage(dataset_dir: str | Path) -> list[PoseCoverage]:
    """Coverage of every pose with a published shard or a task report, sorted by object, pose."""
    reports = {(r["object"], int(r["pose_index"])): r for r in list_task_reports(Path(dataset_dir))}
    t = load(dataset_dir).table(["object", "rest_pose_index", "rest_pose", "contacts",
                                 "assignment", "point_cloud"])
    groups: dict[tuple[str, int], list[int]] = {}
    for i, key in enumerate(zip(t.column("object").to_pylist(), t.column("rest_pose_index").to_pylist())):
        groups.setdefault((key[0], int(key[1])), []).append(i)
    shards = {(name, int(i)) for name, per in shard_counts(dataset_dir).items() for i in per}
    out = []
    for key in sorted(set(groups) | set(reports) | shards):
        rows = groups.get(key, [])
        used, spread = _spread(t, rows) if rows else (0.0, 0.0)
        counts = reports.get(key, {}).get("counts", {})
        out.append(PoseCoverage(object=key[0], pose_index=key[1], records=len(rows),
                                kinematic=int(counts.get("kinematic_records", -1)),
                                ik_attempts=int(counts.get("ik_attempts", -1)),
                                stopped_by=str(counts.get("stopped_by", "?")),
                                rejected_by=dict(counts.get("certificate_first_failure", {})),
                                points_used=used, spread_cm=spread))
    return out


def _spread(t, rows: list[int]) -> tuple[float, float]:
    """(points used, RMS spread cm) of the records ``rows`` of one pose."""
    pose = np.asarray(t.column("rest_pose")[rows[0]].as_py(), float)
    rot = quat_to_mat(pose[3:7] / np.linalg.norm(pose[3:7]))
    contacts = np.concatenate([np.asarray(t.column("contacts")[i].as_py(), float).reshape(3, 3)
                               for i in rows])
    local = (contacts - pose[:3]) @ rot
    spread = float(np.sqrt(np.mean(np.sum((local - local.mean(0)) ** 2, axis=1)))) * 100.0
    taken = {int(k) for i in rows for k in t.column("assignment")[i].as_py()}
    n_points = len(t.column("point_cloud")[rows[0]].as_py())
    return len(taken) / max(n_points, 1), spread


def format_coverage(rows: list[PoseCoverage]) -> str:
    """A plain-text table, one line per pose, then the poses without a record and why."""
    lines = [f"{'object':<20}{'pose':>5}{'records':>9}{'kinematic':>11}{'IK att':>9}"
             f"{'pts used':>10}{'spread cm':>11}  stopped by / rejected first by"]
    for r in rows:
        rejected = ", ".join(f"{k} {v}" for k, v in sorted(r.rejected_by.items(), key=lambda kv: -kv[1]))
        lines.append(f"{r.object:<20}{r.pose_index:>5}{r.records:>9}{r.kinematic:>11}{r.ik_attempts:>9}"
                     f"{100 * r.points_used:>9.0f}%{r.spread_cm:>11.1f}  {r.stopped_by}"
                     + (f" / {rejected}" if rejected else ""))
    empty = [r for r in rows if r.records == 0]
    for r in empty:
        why = ("no kinematically feasible record" if r.kinematic == 0 else
               f"the certificate rejected all {r.kinematic} kinematic records" if r.kinematic > 0
               else "no task report")
        lines.append(f"EMPTY {r.object} pose {r.pose_index}: {why} ({r.stopped_by})")
    return "\n".join(lines)


__all__ = ["PoseCoverage", "format_coverage", "pose_coverage"]
