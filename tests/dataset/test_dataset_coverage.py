"""Coverage of a dataset: every pose's records, the spread of their contacts, and the report of
the task that made them (kept in meta/, so an empty pose says why it is empty)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq

from conftest import TINY
from dexgrasp_dataset.io.meta import list_task_reports, task_report_path
from dexgrasp_dataset.run.coverage import format_coverage, pose_coverage
from dexgrasp_dataset.run.generation import generate


def test_every_task_leaves_its_report_and_coverage_counts_the_shards(tiny_dataset) -> None:
    out, summary = tiny_dataset
    reports = list_task_reports(out)
    assert len(reports) == len(summary.written) >= 2
    for task in summary.tasks:
        stored = task_report_path(out, task["object"], task["pose_index"])
        assert stored.exists(), stored
    rows = pose_coverage(out)
    for row in rows:
        shard = out / f"shard-{row.object}-{row.pose_index:02d}.parquet"
        table = pq.read_table(shard)
        assert row.records == table.num_rows
        report = next(r for r in reports if r["pose_index"] == row.pose_index)
        assert row.kinematic == report["counts"]["kinematic_records"] >= row.records
        assert row.stopped_by == report["counts"]["stopped_by"]
        # the spread is measured in the object's frame, from the stored contacts
        contacts = np.asarray(table.column("contacts").to_pylist(), float).reshape(-1, 3)
        assert 0.0 < row.spread_cm < 100 * np.ptp(contacts, axis=0).max()
        assert 0.0 < row.points_used <= 1.0
    assert "EMPTY" not in format_coverage(rows)


def test_a_pose_without_records_is_listed_with_its_reason(tmp_path: Path) -> None:
    """One candidate only: the task ends with no record, and coverage says it found no
    kinematically feasible one (not a silent empty shard)."""
    cfg = replace(TINY, rest_poses=1, max_candidates=1)
    generate("sugar_box", tmp_path / "d", cfg, workers=1, progress=False)
    rows = pose_coverage(tmp_path / "d")
    assert rows and all(r.records == 0 for r in rows)  # one pose, and the evaluation pose
    text = format_coverage(rows)
    for r in rows:
        assert f"EMPTY sugar_box pose {r.pose_index}: no kinematically feasible record" in text
