"""End-to-end generation: every stored record re-verifies; resume; a broken object is reported."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import trimesh

from conftest import TINY
from dexgrasp_dataset.io import meta
from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.run.generation import generate
from dexgrasp_dataset.io.shards import list_shards
from dexgrasp_dataset.pipeline.verify import CHECKS, verify_shard


def test_every_record_reverifies(tiny_dataset) -> None:
    out, summary = tiny_dataset
    assert summary.records > 0
    for shard in list_shards(out):
        rows = pq.read_table(shard).to_pydict()
        result = verify_shard(rows, "sugar_box", TINY)
        assert set(result) == set(CHECKS)
        for check, ok in result.items():
            assert ok.all(), f"{shard.name}: {check} fails for rows {np.flatnonzero(~ok)}"


def test_verifier_catches_broken_records(tiny_dataset) -> None:
    """The re-verification is not vacuous: corrupting each stored quantity makes it fail."""
    out, _ = tiny_dataset
    rows = pq.read_table(list_shards(out)[0]).to_pydict()
    bad = {k: [list(v) for v in rows[k]] for k in ("q", "forces", "contacts")}
    bad["forces"][0][0] += 1.0  # unbalanced force
    bad["q"][1][2] -= 0.05  # whole hand 5 cm lower: pads off target, hand in the table/object
    bad["q"][2][8] = 10.0  # beyond the joint limit
    result = verify_shard({**rows, **bad}, "sugar_box", TINY)
    assert not result["wrench"][0]
    assert not result["ik"][1] and not result["band"][1]
    assert not result["limits"][2]


def test_records_are_consistent_with_the_cloud(tiny_dataset) -> None:
    out, _ = tiny_dataset
    for shard in list_shards(out):
        t = pq.read_table(shard)
        cloud = np.array(t.column("point_cloud")[0].as_py())
        asg = np.array(t.column("assignment").to_pylist())
        contacts = np.array(t.column("contacts").to_pylist()).reshape(-1, 3, 3)
        np.testing.assert_allclose(cloud[asg], contacts, atol=1e-7)
        assert len(set(map(tuple, asg))) == len(asg)  # each assignment once
        assert t.num_rows <= TINY.max_grasps_per_pose
        assert cloud[:, 2].min() > TINY.table_tol


def test_info_and_resume(tiny_dataset) -> None:
    out, summary = tiny_dataset
    info = meta.read_info(out)
    assert info["schema_version"] == 3
    assert info["parameters"] == TINY.parameters()
    assert info["parameters"]["mu"] == TINY.mu and info["parameters"]["pad_band"] == list(TINY.pad_band)
    again = generate("sugar_box", out, TINY, workers=1, progress=False)
    assert again.written == [] and sorted(again.skipped) == sorted(summary.written)


def test_broken_object_is_reported_and_others_continue(tmp_path: Path) -> None:
    broken = tmp_path / "broken.obj"
    broken.write_text("this is not a mesh\nf 1 2 3\n")
    good = tmp_path / "brick.obj"  # a user mesh path works like a catalog name
    trimesh.creation.box((0.05, 0.08, 0.06)).export(good)
    cfg = GenerateConfig(rest_poses=1, points=32, max_grasps_per_pose=3, seed=1, certify=False)
    s = generate(f"{broken},{good}", tmp_path / "out", cfg, workers=1, progress=False)
    assert [f["object"] for f in s.failures] == [str(broken)]
    assert (tmp_path / "out" / "meta" / "failed-broken.json").exists()
    names = [p.name for p in s.written]  # its first rest pose, plus its evaluation pose if another
    assert names[0] == "shard-brick-00.parquet" and all(n.startswith("shard-brick-") for n in names)
    assert len(names) <= 2 and all(pq.read_table(p).num_rows == 3 for p in s.written)


def test_uncertified_records_keep_their_certificates(tmp_path: Path) -> None:
    """``certify=False`` keeps every kinematic record, each with its whole certificate: the
    verdict, the checks that failed, and both simulated capacities, even where an earlier check
    failed (the calibration data of benchmarks/bench_certificate.py)."""
    cfg = GenerateConfig(rest_poses=1, points=48, max_grasps_per_pose=3, seed=3, certify=False)
    generate("sugar_box", tmp_path / "d", cfg, workers=1, progress=False)
    rows = pq.read_table(list_shards(tmp_path / "d")[0]).to_pydict()
    assert len(rows["q"]) == 3
    for k in range(3):  # the first shard (the evaluation pose's, if another, is the second)
        assert rows["certified"][k] == (rows["failed"][k] == "")
        assert np.isfinite(rows["capacity_kg"][k]) and np.isfinite(rows["push_capacity_kg"][k])
        # the true mass, at most max_payload_kg, x the certificate's margin
        required = cfg.certificate.payload_margin * min(load_sugar_mass(), cfg.max_payload_kg)
        assert cfg.max_payload_kg < load_sugar_mass()
        assert abs(rows["required_kg"][k] - required) < 1e-6
        if rows["certified"][k]:
            assert rows["capacity_kg"][k] >= rows["required_kg"][k]
    for check, ok in verify_shard(rows, "sugar_box", cfg).items():
        assert ok.all(), f"{check} fails for rows {np.flatnonzero(~ok)}"
    # validate carries each record's certificate beside its replayed outcome
    from dexgrasp_dataset.run.validate import validate

    table = validate(tmp_path / "d", tmp_path / "v.parquet", progress=False).to_pydict()
    first = [i for i, p in enumerate(table["rest_pose_index"]) if p == rows["rest_pose_index"][0]]
    assert [table["row"][i] for i in first] == [0, 1, 2]
    assert [table["failed"][i] for i in first] == rows["failed"]
    np.testing.assert_allclose([table["capacity_kg"][i] for i in first], rows["capacity_kg"])
    np.testing.assert_allclose(table["support_gap_max"], np.nan)  # the true model: no cloud
    assert all(isinstance(v, bool) for v in table["is_success"])


def load_sugar_mass() -> float:
    from dexgrasp_env.objects import load_object

    return load_object("sugar_box").mass
