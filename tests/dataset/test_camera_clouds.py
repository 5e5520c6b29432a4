"""Camera clouds per rest pose (generate --camera-clouds K, add-camera-clouds): the stored object
poses put the records' contacts on the camera cloud's object, K = 0 writes what it wrote before,
resume neither redoes nor loses clouds, and everything is seeded."""

from __future__ import annotations

import dataclasses
import shutil
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
import torch
import trimesh
from scipy.spatial import cKDTree

from conftest import TINY
from dexgrasp_dataset import load
from dexgrasp_dataset.io.augment import move_to_pose
from dexgrasp_dataset.io.camera_clouds import read_settings
from dexgrasp_dataset.io.shards import clouds_path, list_clouds, list_shards
from dexgrasp_dataset.run.camera_clouds import CloudSettings, add_camera_clouds, object_poses
from dexgrasp_dataset.run.cli import main as cli_main
from dexgrasp_dataset.run.generation import generate
from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.objects import load_object
from dexgrasp_env.rotations import quat_to_mat

K = 2
CAM = dataclasses.replace(TINY, camera_clouds=K)


@pytest.fixture(scope="module")
def cam_dataset(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The session's tiny dataset generated again with K = 2 camera clouds per rest pose."""
    out = tmp_path_factory.mktemp("cam") / "grasps"
    summary = generate("sugar_box", out, CAM, workers=1, progress=False)
    assert not summary.failures, summary.failures
    assert len(summary.clouds_written) == len(summary.written) > 0
    return out


def _object_frame(points: np.ndarray, pose: np.ndarray) -> np.ndarray:
    return (np.asarray(points, float) - pose[:3]) @ quat_to_mat(pose[3:7] / np.linalg.norm(pose[3:7]))


def _surface_mm(mesh: trimesh.Trimesh, points: np.ndarray, pose: np.ndarray) -> np.ndarray:
    return 1e3 * np.abs(trimesh.proximity.signed_distance(mesh, _object_frame(points, pose)))


def _contact_errors(reader, contacts_of) -> tuple[np.ndarray, np.ndarray]:
    """(mm to the true surface at the cloud's object pose, mm to the nearest camera point) of
    every contact of every (row, camera cloud); ``contacts_of(batch, i)`` gives row i's (3, 3)."""
    mesh = load_object("sugar_box").mesh
    surface, nearest = [], []
    for b in reader.camera_batches(64, dtype=torch.float64):
        for i in range(len(b["q"])):
            c = contacts_of(b, i)
            cloud = b["point_cloud"][i, :int(b["point_count"][i])].numpy()
            surface.append(_surface_mm(mesh, c, b["rest_pose"][i].numpy()))
            nearest.append(1e3 * cKDTree(cloud).query(c)[0])
    return np.concatenate(surface), np.concatenate(nearest)


def _check_on_object(surface_mm: np.ndarray, nearest_mm: np.ndarray) -> None:
    assert surface_mm.max() < 0.05, f"contacts {surface_mm.max():.2f} mm off the surface"
    assert np.median(nearest_mm) < 4.0, f"median {np.median(nearest_mm):.2f} mm to the cloud"


def test_stored_poses_move_the_contacts_onto_the_camera_clouds_object(cam_dataset: Path) -> None:
    reader = load(cam_dataset)
    mesh = load_object("sugar_box").mesh
    for f in list_clouds(cam_dataset):
        t = pq.read_table(f)
        assert t.num_rows == K and t.column("cloud_index").to_pylist() == list(range(K))
        pc = reader.pose_clouds(t.column("object")[0].as_py(), t.column("rest_pose_index")[0].as_py())
        for pose, cloud in zip(pc.object_poses, pc.clouds):
            assert cloud.shape == (1024, 3)  # DexGrasp-v0's point count
            assert _surface_mm(mesh, cloud, pose).max() < 0.5  # the cloud is the object at pose
            assert abs(pose[2] - pc.rest_pose[2]) < 1e-9  # yawed and shifted on the table only
    surface, nearest = _contact_errors(reader, lambda b, i: b["contacts"][i].numpy())
    _check_on_object(surface, nearest)
    # the check can fail: the records' contacts left in the rest pose's frame are off the object
    order = iter(_unmoved_in_camera_order(reader))
    with pytest.raises(AssertionError):
        _check_on_object(*_contact_errors(reader, lambda b, i: next(order)))


def _unmoved_in_camera_order(reader) -> list[np.ndarray]:
    """The stored contacts (rest-pose frame) in :meth:`camera_batches`' row order."""
    out = []
    for f in reader.shards:
        t = pq.read_table(f)
        c = np.array(t.column("contacts").to_pylist(), float).reshape(-1, 3, 3)
        key = (t.column("object")[0].as_py(), t.column("rest_pose_index")[0].as_py())
        out += [row for _ in range(len(reader.pose_clouds(*key))) for row in c]
    return out


def test_move_to_pose_is_the_rigid_motion_between_the_poses(cam_dataset: Path) -> None:
    reader = load(cam_dataset)
    b = next(reader.batches(4, dtype=torch.float64, shards=reader.shards[:1]))
    sample = {k: v[0].numpy() for k, v in b.items() if isinstance(v, torch.Tensor)}
    pose_index = pq.read_table(reader.shards[0]).column("rest_pose_index")[0].as_py()
    pc = reader.pose_clouds(b["object"][0], pose_index)
    moved = move_to_pose(sample, pc.object_poses[0], pc.clouds[0])
    rest, pose = sample["rest_pose"], pc.object_poses[0]
    np.testing.assert_allclose(_object_frame(moved["contacts"], pose),
                               _object_frame(sample["contacts"], rest), atol=1e-9)
    np.testing.assert_allclose(moved["normals"] @ quat_to_mat(pose[3:]),
                               sample["normals"] @ quat_to_mat(rest[3:] / np.linalg.norm(rest[3:])),
                               atol=1e-6)
    np.testing.assert_allclose(moved["q"][6:], sample["q"][6:])  # fingers unchanged
    assert moved["point_cloud"] is not sample["point_cloud"] and moved["point_cloud"].shape == (1024, 3)


def test_k0_writes_what_it_wrote_before(tiny_dataset, cam_dataset: Path) -> None:
    plain, _ = tiny_dataset
    assert list_clouds(plain) == [] and read_settings(plain) is None
    assert "camera_clouds" not in TINY.parameters() and TINY.parameters() == CAM.parameters()
    assert (plain / "meta" / "info.json").read_bytes() == (cam_dataset / "meta" / "info.json").read_bytes()
    names = [s.name for s in list_shards(plain)]
    assert names == [s.name for s in list_shards(cam_dataset)]
    for name in names:  # the grasps do not depend on K
        assert (plain / name).read_bytes() == (cam_dataset / name).read_bytes(), name
    b0 = next(load(plain).batches(8))
    assert "cloud_index" not in b0


def test_resume_keeps_the_clouds_and_redoes_only_missing_ones(cam_dataset: Path,
                                                              tmp_path: Path) -> None:
    out = tmp_path / "grasps"
    shutil.copytree(cam_dataset, out)
    before = {f.name: (f.read_bytes(), f.stat().st_mtime_ns) for f in list_clouds(out)}
    again = generate("sugar_box", out, CAM, workers=1, progress=False)
    assert again.written == [] and again.clouds_written == []
    assert sorted(p.name for p in again.clouds_skipped) == sorted(before)
    assert {f.name: (f.read_bytes(), f.stat().st_mtime_ns) for f in list_clouds(out)} == before
    lost = sorted(before)[0]
    (out / lost).unlink()
    (out / f".{lost}.tmp-1234").write_bytes(b"half a file")  # a killed run's temporary
    third = generate("sugar_box", out, CAM, workers=1, progress=False)
    assert [p.name for p in third.clouds_written] == [lost]
    assert (out / lost).read_bytes() == before[lost][0]  # seeded: the same clouds again
    assert not list(out.glob(".*.tmp-*"))
    with pytest.raises(InvalidArgumentError, match=r"k: 2 -> 3"):
        generate("sugar_box", out, dataclasses.replace(TINY, camera_clouds=3), workers=1,
                 progress=False)


def test_add_camera_clouds_to_an_existing_folder_matches_generate(tiny_dataset, cam_dataset: Path,
                                                                  tmp_path: Path) -> None:
    plain, _ = tiny_dataset
    out = tmp_path / "grasps"
    shutil.copytree(plain, out)
    shards = {s.name: s.read_bytes() for s in list_shards(out)}
    assert cli_main(["add-camera-clouds", str(out), "--camera-clouds", str(K), "--no-progress"]) == 0
    assert {s.name: s.read_bytes() for s in list_shards(out)} == shards  # grasps untouched
    made = [f.name for f in list_clouds(out)]
    assert made == [f.name for f in list_clouds(cam_dataset)] and len(made) == len(shards)
    for name in made:
        assert pq.read_table(out / name).equals(pq.read_table(cam_dataset / name)), name
    assert read_settings(out) == read_settings(cam_dataset)
    s = add_camera_clouds(out, K, progress=False)  # nothing left to do
    assert s.written == [] and len(s.skipped) == len(made)


def test_object_poses_come_from_the_tasks_own_stream() -> None:
    rest = np.r_[0.0, 0.0, 0.03, 1.0, 0.0, 0.0, 0.0]
    s3, s5 = CloudSettings(k=3, seed=0), CloudSettings(k=5, seed=0)
    a, b = object_poses(rest, s3, "sugar_box", 1), object_poses(rest, s3, "sugar_box", 1)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)
    np.random.seed(123)  # global state plays no part
    longer = object_poses(rest, s5, "sugar_box", 1)
    for x, y in zip(a, longer):  # the first 3 of K = 5 are the K = 3 clouds
        np.testing.assert_array_equal(x, y[:3])
    other = object_poses(rest, s3, "sugar_box", 2)[1]
    assert not np.allclose(other, a[1])
    poses, yaws, shifts, _ = a
    assert np.all(np.abs(yaws) <= np.pi) and np.all(np.abs(shifts) <= s3.xy_range)
    for pose, yaw, shift in zip(poses, yaws, shifts):
        np.testing.assert_allclose(pose[:3], rest[:3] + np.r_[shift, 0.0])
        rot = quat_to_mat(pose[3:])
        np.testing.assert_allclose(rot[:, 2], [0, 0, 1], atol=1e-12)  # a yaw of an upright pose
        np.testing.assert_allclose(np.arctan2(rot[1, 0], rot[0, 0]), yaw, atol=1e-12)


def test_reader_draws_clouds_from_the_passed_generator(cam_dataset: Path) -> None:
    reader = load(cam_dataset)

    def run(seed: int) -> list[dict]:
        return list(reader.batches(8, shuffle=True, augment=True, camera_clouds=True,
                                   rng=np.random.default_rng(seed)))

    a, b = run(0), run(0)
    assert len(a) == len(b) > 1
    for x, y in zip(a, b):
        for k, v in x.items():
            assert torch.equal(v, y[k]) if isinstance(v, torch.Tensor) else v == y[k], k
    drawn = torch.cat([x["cloud_index"] for x in a])
    assert set(drawn.tolist()) == set(range(K + 1))  # dataset cloud and every camera cloud
    for x in a:  # camera rows carry the 1,024 camera points, dataset rows their own cloud
        counts = x["point_count"][x["cloud_index"] > 0]
        assert torch.all(counts == 1024) and torch.all(x["point_count"][x["cloud_index"] == 0] < 1024)
    c = run(1)
    assert not torch.equal(torch.cat([x["cloud_index"] for x in c]), drawn)
    with pytest.raises(InvalidArgumentError, match="rng"):
        next(reader.batches(8, camera_clouds=True))


def test_a_pose_without_clouds_is_named(cam_dataset: Path, tmp_path: Path) -> None:
    out = tmp_path / "grasps"
    shutil.copytree(cam_dataset, out)
    shard = list_shards(out)[0]
    t = pq.read_table(shard)
    missing = clouds_path(out, t.column("object")[0].as_py(), t.column("rest_pose_index")[0].as_py())
    missing.unlink()
    with pytest.raises(InvalidArgumentError, match=rf"{missing.name}.*add-camera-clouds"):
        list(load(out).batches(8, camera_clouds=True, rng=np.random.default_rng(0), shards=[shard]))


def test_clouds_written_before_the_perceived_model_still_read(cam_dataset: Path, tmp_path: Path) -> None:
    """A folder whose clouds files lack ``model_cloud`` / ``model_digest`` (written before
    they were stored) reads as before; adding clouds to it is refused with what to do."""
    import json

    from dexgrasp_dataset.io.camera_clouds import read_pose_clouds

    out = tmp_path / "grasps"
    shutil.copytree(cam_dataset, out)
    for f in list_clouds(out):
        new = read_pose_clouds(f)
        assert new.model_clouds is not None and all(len(d) == 16 for d in new.model_digests)
        pq.write_table(pq.read_table(f).drop(["model_cloud", "model_digest"]), f)
        old = read_pose_clouds(f)
        assert old.model_clouds is None and old.model_digests is None
        assert all(np.array_equal(a, b) for a, b in zip(old.clouds, new.clouds))
    settings = json.loads((out / "meta" / "camera_clouds.json").read_text())
    settings.pop("perception")
    (out / "meta" / "camera_clouds.json").write_text(json.dumps(settings))
    b = next(load(out).batches(8, camera_clouds=True, rng=np.random.default_rng(0)))
    assert "cloud_index" in b  # training on the raw clouds works as before
    with pytest.raises(InvalidArgumentError, match="rendered before the clouds carried the planners' "
                                                   "perceived model.*delete its clouds-"):
        add_camera_clouds(out, K, progress=False)
