"""Dataset integrity: the manifest, resume that heals broken shards, ``check``, and readers that
refuse what they cannot read or replay faithfully (each a CLI case of docs/cli.md: exit 2, one
line naming the file, no traceback)."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import pyarrow.parquet as pq
import pytest
import trimesh

from conftest import TINY
from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.io.manifest import file_sha256, read_manifest
from dexgrasp_dataset.run import validate as validate_module
from dexgrasp_dataset.run.cli import main
from dexgrasp_dataset.run.generation import generate

GEN = ["generate", "--objects", "sugar_box", "--rest-poses", "2", "--points", "48",
       "--max-grasps-per-pose", "12", "--seed", "3", "--no-certify", "--no-certificates", "--workers", "1",
       "--no-progress"]  # = TINY


@pytest.fixture
def copy(tiny_dataset, tmp_path: Path) -> Path:
    out = tmp_path / "grasps"
    shutil.copytree(tiny_dataset[0], out)
    return out


def _one_error_line(capsys, *names: str) -> str:
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and "Traceback" not in err, err
    assert lines[0].startswith("dexgrasp-dataset: error: ") and all(n in lines[0] for n in names), err
    return lines[0]


def test_the_manifest_lists_every_shard_with_its_rows_and_hash(tiny_dataset):
    out, summary = tiny_dataset
    listed = read_manifest(out)
    assert sorted(listed) == sorted(p.name for p in summary.written)
    for name, entry in listed.items():
        assert entry["rows"] == pq.ParquetFile(out / name).metadata.num_rows
        assert entry["sha256"] == file_sha256(out / name)
    info = json.loads((out / "meta" / "info.json").read_text())
    assert info["object_models"]["sugar_box"] == {"spec": "sugar_box", "mass": 0.514,
                                                  "mesh_sha256": None}


@pytest.mark.parametrize("command", [["stats", "{d}", "--no-render"],
                                     ["export-dexgraspbench", "{d}", "{d}/../export"],
                                     ["validate", "{d}", "--out", "{d}/../v.parquet"],
                                     [*GEN, "--out", "{d}"], ["check", "{d}"]])
def test_a_corrupt_info_json_is_named_exit_2(copy, capsys, command):
    """Before: a raw JSONDecodeError traceback (stats, export, resumed generate); validate exited
    0 without reading the metadata."""
    (copy / "meta" / "info.json").write_text('{"schema_version": 3, "parame')
    assert main([c.replace("{d}", str(copy)) for c in command]) == 2
    _one_error_line(capsys, str(copy / "meta" / "info.json"), "is not a readable JSON file")


def _truncate(path: Path) -> None:
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])


def test_resume_regenerates_a_truncated_shard_and_check_reports_it(copy, tiny_dataset, capsys):
    """Before: 'skipped 2 finished shards', the half file left in place, and stats / validate /
    export then raised pyarrow's raw ArrowInvalid."""
    shard = sorted(copy.glob("shard-*.parquet"))[0]
    original = shard.read_bytes()
    _truncate(shard)
    assert main(["check", str(copy)]) == 2
    assert f"BROKEN  {shard.name}: not a readable Parquet shard" in capsys.readouterr().err
    for command in (["stats", str(copy), "--no-render"],
                    ["validate", str(copy), "--out", str(copy.parent / "v.parquet")],
                    ["export-dexgraspbench", str(copy), str(copy.parent / "x")]):
        assert main(command) == 2
        _one_error_line(capsys, shard.name, "broken shard", "generate")
    assert main([*GEN, "--out", str(copy)]) == 0
    printed = capsys.readouterr()
    assert f"regenerated broken shard {shard.name}: not a readable Parquet shard" in printed.err
    assert "wrote 1 shards" in printed.out and "skipped 2 finished" in printed.out
    assert shard.read_bytes() == original  # the same records as the uninterrupted run
    assert main(["check", str(copy)]) == 0
    assert "3 shards intact, 0 broken, 0 missing" in capsys.readouterr().out


def test_resume_regenerates_a_shard_whose_content_differs_from_the_manifest(copy):
    shard = sorted(copy.glob("shard-*.parquet"))[1]
    table = pq.read_table(shard)
    pq.write_table(table.slice(0, 3), shard)  # a readable shard with other rows
    summary = generate("sugar_box", copy, TINY, workers=1, progress=False)
    assert summary.repaired == {shard.name: f"holds 3 rows, the manifest lists {table.num_rows}"}
    assert repr(pq.read_table(shard).to_pylist()) == repr(table.to_pylist())  # NaN == NaN
    listed = read_manifest(copy)[shard.name]
    pq.write_table(table, shard, compression="snappy")  # same rows, other bytes
    summary = generate("sugar_box", copy, TINY, workers=1, progress=False)
    assert "content hash" in summary.repaired[shard.name] and file_sha256(shard) == listed["sha256"]


def test_check_reports_missing_and_unlisted_shards(copy, capsys):
    first, second, _ = sorted(copy.glob("shard-*.parquet"))
    first.unlink()
    manifest = json.loads((copy / "meta" / "manifest.json").read_text())
    del manifest["shards"][second.name]  # as written before manifests existed
    (copy / "meta" / "manifest.json").write_text(json.dumps(manifest))
    assert main(["check", str(copy)]) == 2
    err = capsys.readouterr().err
    assert f"MISSING {first.name}: sugar_box rest pose 0; not on disk (rerun generate)" in err
    assert f"unlisted {second.name}" in err
    summary = generate("sugar_box", copy, TINY, workers=1, progress=False)
    assert [p.name for p in summary.written] == [first.name] and not summary.repaired
    assert sorted(read_manifest(copy)) == sorted(p.name for p in copy.glob("shard-*"))  # adopted


@pytest.fixture(scope="module")
def mesh_dataset(tmp_path_factory) -> tuple[Path, Path]:
    root = tmp_path_factory.mktemp("mesh")
    mesh = root / "block.obj"
    trimesh.creation.box((0.06, 0.04, 0.12)).export(mesh)
    out = root / "grasps"
    cfg = GenerateConfig(rest_poses=1, points=48, max_grasps_per_pose=4, seed=3, certify=False)
    summary = generate(str(mesh), out, cfg, workers=1, progress=False)
    assert summary.records > 0 and not summary.failures
    return out, mesh


def test_a_dataset_of_a_mesh_file_replays_with_the_generators_mass(mesh_dataset, tmp_path, capsys):
    """Before: validate failed with 'object_mass (kg) is required with object_path=...'."""
    out, mesh = mesh_dataset
    model = json.loads((out / "meta" / "info.json").read_text())["object_models"]["block"]
    assert model == {"spec": str(mesh), "mass": pytest.approx(500.0 * 0.06 * 0.04 * 0.12),
                     "mesh_sha256": file_sha256(mesh)}
    assert main(["validate", str(out), "--out", str(tmp_path / "v.parquet"), "--no-progress"]) == 0
    printed = capsys.readouterr().out
    assert "lift (default):" in printed
    rows = pq.read_table(tmp_path / "v.parquet")
    assert rows.num_rows == sum(e["rows"] for e in read_manifest(out).values())
    won = sum(rows.column("is_success").to_pylist())  # the per-object summary line
    assert re.search(rf"block\s+{won}/{rows.num_rows}\s+succeeded; certified \d+/\d+", printed), printed


def test_a_changed_or_missing_mesh_file_is_refused(mesh_dataset, tmp_path, capsys):
    out, mesh = mesh_dataset
    copy = tmp_path / "grasps"
    shutil.copytree(out, copy)
    info = json.loads((copy / "meta" / "info.json").read_text())
    moved = tmp_path / "block.obj"
    trimesh.creation.box((0.06, 0.04, 0.13)).export(moved)  # another object at another path
    info["object_models"]["block"]["spec"] = str(moved)
    (copy / "meta" / "info.json").write_text(json.dumps(info))
    for command in (["validate", str(copy), "--out", str(tmp_path / "v.parquet")],
                    ["export-dexgraspbench", str(copy), str(tmp_path / "x")]):
        assert main(command) == 2
        _one_error_line(capsys, "the mesh file", "changed since the dataset was generated")
    moved.unlink()
    assert main(["check", str(copy)]) == 2
    assert "OBJECT  block: object 'block' was generated from the mesh file" in capsys.readouterr().err


def test_validate_replays_in_the_datasets_own_scene(copy, monkeypatch):
    """The hand, the physics preset and each object's mass come from meta/info.json (before:
    the default physics and hand and the catalog mass, whatever the dataset said)."""
    info = json.loads((copy / "meta" / "info.json").read_text())
    info["parameters"]["physics"] = "dexgraspbench"
    info["object_models"]["sugar_box"]["mass"] = 0.3
    (copy / "meta" / "info.json").write_text(json.dumps(info))
    calls = []
    monkeypatch.setattr(validate_module, "replay_shard", lambda *a: calls.append(a) or [])
    validate_module.validate(copy, copy.parent / "v.parquet", progress=False)
    assert len(calls) == 3
    for shard, obj, protocol, physics, hand, replay, scene in calls:
        assert (protocol, physics, hand) == ("lift", "dexgraspbench", "allegro")
        assert obj.env_kwargs() == {"object_name": "sugar_box", "object_mass": 0.3}
        assert replay == "exported" and scene["mesh_density"] == 500.0
    calls.clear()
    validate_module.validate(copy, copy.parent / "v.parquet", physics="default", progress=False)
    assert {c[3] for c in calls} == {"default"} and {c[5] for c in calls} == {"record"}
