"""Checkpoints: round trip through torch.load(weights_only=True), named mismatch errors, the
shipped checkpoint."""

from __future__ import annotations

from pathlib import Path

import pytest
import torch

from cvae_testdata import TEST_CFG, box_cloud
from dexgrasp_agents import load_cvae
from dexgrasp_agents.models.checkpoint import (DEFAULT_CHECKPOINT, CheckpointMismatchError,
                                               read_checkpoint, save_checkpoint)
from dexgrasp_agents.models.config import CVAEConfig
from dexgrasp_agents.models.cvae import FingertipCVAE
from dexgrasp_env.errors import AssetError


def _save(path: Path, model: FingertipCVAE, **extra) -> Path:
    payload = {"config": model.config.to_dict(), "model": model.state_dict(), "epoch": 4,
               "data_fingerprint": "abc", "metrics": {"test_point_error": 0.01}, "history": [],
               "train": {}, "split": {"train": [["a", 0]], "test": [["a", 1]]}}
    return save_checkpoint(path, payload | extra)


def test_round_trip_gives_the_same_samples(tmp_path: Path) -> None:
    torch.manual_seed(0)
    model = FingertipCVAE(TEST_CFG).eval()
    path = _save(tmp_path / "m.pt", model)
    torch.load(path, weights_only=True)  # plain tensors and values only
    loaded = load_cvae(path)
    cloud = box_cloud(200)
    a = model.sample(cloud, 5, generator=torch.Generator().manual_seed(0))
    b = loaded.sample(cloud, 5, generator=torch.Generator().manual_seed(0))
    assert torch.equal(a.points, b.points) and loaded.config == TEST_CFG
    assert loaded.checkpoint_info["epoch"] == 4
    assert loaded.checkpoint_info["split"]["test"] == [["a", 1]]
    assert not list(tmp_path.glob(".*tmp*"))  # the atomic write left no temporary


def test_mismatches_raise_named_errors(tmp_path: Path) -> None:
    torch.manual_seed(0)
    path = _save(tmp_path / "m.pt", FingertipCVAE(TEST_CFG))
    other = CVAEConfig(**{**TEST_CFG.to_dict(), "latent_dim": 7, "alpha": 0.5})
    with pytest.raises(CheckpointMismatchError, match=r"latent_dim: 4 != 7; .*alpha"):
        load_cvae(path, config=other)
    bad = torch.load(path, weights_only=True)
    bad["format_version"] = 99
    torch.save(bad, tmp_path / "v99.pt")
    with pytest.raises(CheckpointMismatchError, match=r"format \('dexgrasp-cvae', 99\).*expected"):
        read_checkpoint(tmp_path / "v99.pt")
    bad = torch.load(path, weights_only=True)
    bad["config"]["head_widths"] = [32]  # weights no longer fit the stated architecture
    torch.save(bad, tmp_path / "arch.pt")
    with pytest.raises(CheckpointMismatchError, match="weights do not fit"):
        load_cvae(tmp_path / "arch.pt")
    bad["config"]["width"] = 3
    torch.save(bad, tmp_path / "field.pt")
    with pytest.raises(Exception, match=r"unknown CVAEConfig fields \['width'\]"):
        load_cvae(tmp_path / "field.pt")
    with pytest.raises(AssetError, match="does not exist"):
        load_cvae(tmp_path / "missing.pt")


def test_the_shipped_checkpoint_loads_by_default_and_is_small() -> None:
    if not DEFAULT_CHECKPOINT.is_file():
        pytest.fail(f"shipped checkpoint {DEFAULT_CHECKPOINT} is missing")
    assert DEFAULT_CHECKPOINT.stat().st_size <= 5 * 2**20
    model = load_cvae()
    assert "optimizer" not in read_checkpoint(DEFAULT_CHECKPOINT)
    s = model.sample(box_cloud(1024), 64, generator=torch.Generator().manual_seed(0))
    assert s.points.shape == (64, 3, 3) and torch.isfinite(s.points).all()
    # trained on every populated rest pose of issue 22's certified training set (MODEL_CARD.md:
    # the held-out figures come from the same recipe with one pose per object held out): 15 of
    # the 16 poses, every training object (cracker box pose 0 is out of the hand's reach)
    split = model.checkpoint_info["split"]
    assert split["test"] == [] and len(split["train"]) == 15
    assert {o for o, _ in split["train"]} == {"cracker_box", "gelatin_box", "mustard_bottle",
                                               "potted_meat_can", "sugar_box", "tomato_soup_can"}
    assert ["cracker_box", 0] not in [list(p) for p in split["train"]]
    assert model.checkpoint_info["train"]["train_records"] == 20468
