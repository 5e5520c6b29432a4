"""dexgrasp-train cvae --use-camera-clouds: deterministic, recorded in the checkpoint (resume and the
data fingerprint follow it), the FPS cache keeps camera clouds apart, held-out camera scores."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
import torch

from cvae_testdata import TEST_CFG, make_tiny_dataset, train_config
from dexgrasp_agents.models.checkpoint import CheckpointMismatchError, read_checkpoint
from dexgrasp_agents.training.batches import FPSCache, data_fingerprint, prepare
from dexgrasp_agents.training.loop import train
from dexgrasp_dataset import load
from dexgrasp_dataset.io.shards import list_clouds
from dexgrasp_dataset.run.camera_clouds import add_camera_clouds
from dexgrasp_env.errors import InvalidArgumentError

K = 2


@pytest.fixture(scope="module")
def data(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """gelatin_box, 3 rest poses, with K = 2 camera clouds each."""
    out = make_tiny_dataset(tmp_path_factory.mktemp("cvae_cam") / "grasps")
    assert not add_camera_clouds(out, K, progress=False).failures
    return out


def test_camera_training_is_deterministic_and_recorded(data: Path, tmp_path: Path) -> None:
    a = train(TEST_CFG, train_config(data, tmp_path / "a", epochs=2, camera_clouds=True))
    b = train(TEST_CFG, train_config(data, tmp_path / "b", epochs=2, camera_clouds=True))
    assert a == {**b, "seconds": a["seconds"]}
    wa, wb = read_checkpoint(tmp_path / "a" / "last.pt"), read_checkpoint(tmp_path / "b" / "last.pt")
    for k in wa["model"]:
        assert torch.equal(wa["model"][k], wb["model"][k]), k
    assert wa["train"]["camera_clouds"] is True
    assert {"test_camera_loss", "test_camera_point_error"} <= set(a)
    plain = train(TEST_CFG, train_config(data, tmp_path / "plain", epochs=2))
    wp = read_checkpoint(tmp_path / "plain" / "last.pt")
    assert wp["train"]["camera_clouds"] is False and "test_camera_loss" not in plain
    assert plain["train_loss"] != a["train_loss"]  # the camera clouds reached the model
    assert plain["test_loss"] != a["test_loss"]
    # the data fingerprint covers the clouds only for a run that reads them
    shards, clouds = load(data).shards, list_clouds(data)
    assert wp["data_fingerprint"] == data_fingerprint(data, shards)
    assert wa["data_fingerprint"] == data_fingerprint(data, shards, clouds) != wp["data_fingerprint"]
    # resume: same flag continues (nothing left to do), the other flag is refused
    again = train(TEST_CFG, train_config(data, tmp_path / "a", epochs=2, camera_clouds=True))
    assert again == {**a, "seconds": again["seconds"]}
    with pytest.raises(CheckpointMismatchError, match="camera_clouds: True != False"):
        train(TEST_CFG, train_config(data, tmp_path / "a", epochs=3))
    with pytest.raises(CheckpointMismatchError, match="camera_clouds: False != True"):
        train(TEST_CFG, train_config(data, tmp_path / "plain", epochs=3, camera_clouds=True))


def test_resume_of_a_camera_run_replays_the_same_epochs(data: Path, tmp_path: Path,
                                                         monkeypatch: pytest.MonkeyPatch) -> None:
    from dexgrasp_agents.training import loop

    full = train(TEST_CFG, train_config(data, tmp_path / "full", epochs=3, camera_clouds=True))
    real, calls = loop.train_epoch, []

    def killed_in_epoch_2(*args, **kw):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt("killed")
        return real(*args, **kw)

    monkeypatch.setattr(loop, "train_epoch", killed_in_epoch_2)
    with pytest.raises(KeyboardInterrupt):
        train(TEST_CFG, train_config(data, tmp_path / "part", epochs=3, camera_clouds=True))
    assert read_checkpoint(tmp_path / "part" / "last.pt")["epoch"] == 1
    monkeypatch.setattr(loop, "train_epoch", real)
    resumed = train(TEST_CFG, train_config(data, tmp_path / "part", epochs=3, camera_clouds=True))
    assert resumed == {**full, "seconds": resumed["seconds"]}
    a, b = read_checkpoint(tmp_path / "full" / "last.pt"), read_checkpoint(tmp_path / "part" / "last.pt")
    assert b["epoch"] == 2 and len(b["history"]) == 3
    for k in a["model"]:
        assert torch.equal(a["model"][k], b["model"][k]), k


def test_fps_cache_keeps_the_camera_clouds_of_a_pose_apart(data: Path) -> None:
    reader = load(data)
    batch = next(reader.batches(48, shuffle=True, camera_clouds=True,
                                rng=np.random.default_rng(3)))
    assert len(set(batch["cloud_index"].tolist())) == K + 1
    gen = lambda: torch.Generator().manual_seed(5)  # noqa: E731
    cached = prepare(batch, TEST_CFG, gen(), 0.0, cache=FPSCache(TEST_CFG.num_points))
    direct = prepare(batch, TEST_CFG, gen(), 0.0)
    for x, y in zip(cached, direct):
        assert torch.allclose(x, y, atol=1e-6)
    # evaluation (FPS from point 0 for every row): same again; without the cloud index the K
    # camera clouds of a pose would share one FPS order
    direct = prepare(batch, TEST_CFG, None)
    cached = prepare(batch, TEST_CFG, None, cache=FPSCache(TEST_CFG.num_points))
    assert torch.allclose(cached[0], direct[0], atol=1e-6)
    blind = {k: v for k, v in batch.items() if k != "cloud_index"}
    wrong = prepare(blind, TEST_CFG, None, cache=FPSCache(TEST_CFG.num_points))
    assert not torch.allclose(wrong[0], direct[0], atol=1e-6)


def test_camera_clouds_need_the_files(data: Path, tmp_path: Path) -> None:
    bare = tmp_path / "bare"
    shutil.copytree(data, bare)
    for f in list_clouds(bare):
        f.unlink()
    with pytest.raises(InvalidArgumentError, match="add-camera-clouds"):
        train(TEST_CFG, train_config(bare, tmp_path / "run", epochs=1, camera_clouds=True))


def test_each_camera_cloud_carries_what_the_planner_perceives(data: Path) -> None:
    """The dataset's camera clouds go through the planners' perception: the stored model cloud
    is the cloud a planner's CVAE receives for that observation (``PlanningScene.cloud``) and
    the stored digest names the model it plans on (same settings, same rng)."""
    from dexgrasp_agents.planners.context import SceneOptions, observation_model
    from dexgrasp_dataset.io.camera_clouds import read_pose_clouds
    from dexgrasp_dataset.run.camera_clouds import STREAM, CloudSettings
    from dexgrasp_dataset.seeding import stream_rng

    assert CloudSettings(k=1, seed=0).perception == SceneOptions().perception
    seed = int(load(data).info["parameters"]["seed"])
    files = list_clouds(data)
    assert files
    for f in files:
        pc = read_pose_clouds(f)
        name, pose = f.stem.split("-")[1], int(f.stem.split("-")[2])
        assert pc.model_clouds is not None and len(pc.model_digests) == len(pc.clouds) == K
        for k, raw in enumerate(pc.clouds):
            rng = stream_rng(seed, name, pose, STREAM, "perceive", k)
            model, cloud = observation_model({"point_cloud": raw}, SceneOptions(), rng)
            assert pc.model_digests[k] == model.digest
            np.testing.assert_allclose(pc.model_clouds[k], cloud, atol=1e-6)
            assert 16 <= len(cloud) <= len(raw)  # segmented: the env's cloud minus outliers
