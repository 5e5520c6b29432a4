"""Determinism across worker counts and crash safety under SIGKILL (the CLI as subprocesses)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

ARGS = ["--objects", "sugar_box,gelatin_box,potted_meat_can", "--rest-poses", "2", "--points",
        "40", "--max-grasps-per-pose", "8", "--seed", "11", "--no-progress",
        "--no-certify"]


def _cli(out: Path, workers: int) -> list[str]:
    return [sys.executable, "-m", "dexgrasp_dataset.run.cli", "generate", *ARGS, "--workers",
            str(workers), "--out", str(out)]


def _shards(out: Path) -> dict[str, object]:
    return {p.name: pq.read_table(p) for p in sorted(out.glob("shard-*.parquet"))}


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> dict[str, object]:
    out = tmp_path_factory.mktemp("ref") / "one_worker"
    done = subprocess.run(_cli(out, 1), capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert str(out.resolve()) in done.stdout  # tells the user where the data went
    shards = _shards(out)
    assert len(shards) >= 4 and sum(t.num_rows for t in shards.values()) > 0
    return shards


def _assert_same(got: dict[str, object], want: dict[str, object]) -> None:
    assert sorted(got) == sorted(want)
    for name, table in want.items():  # repr compares floats exactly and NaN (not computed) as equal
        assert got[name].schema == table.schema, f"{name}: schema differs"
        assert repr(got[name].to_pylist()) == repr(table.to_pylist()), f"{name} differs"


def test_two_workers_give_the_same_records(reference, tmp_path: Path) -> None:
    done = subprocess.run(_cli(tmp_path / "two", 2), capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    _assert_same(_shards(tmp_path / "two"), reference)


def test_sigkill_then_resume_gives_the_uninterrupted_records(reference, tmp_path: Path) -> None:
    out = tmp_path / "killed"
    proc = subprocess.Popen(_cli(out, 2), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    deadline = time.monotonic() + 240
    while not list(out.glob("shard-*.parquet")) and time.monotonic() < deadline:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)  # the run and its workers, mid-way
    proc.wait(timeout=30)
    partial = _shards(out)  # every visible shard is complete and readable
    assert 1 <= len(partial) < len(reference), "the kill came too late to test anything"
    for name, table in partial.items():
        assert repr(table.to_pylist()) == repr(reference[name].to_pylist()), f"{name} differs"
    done = subprocess.run(_cli(out, 2), capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert f"skipped {len(partial)} finished" in done.stdout
    _assert_same(_shards(out), reference)
    assert not list(out.glob(".*tmp*")) and not list((out / "meta").glob(".*tmp*"))
