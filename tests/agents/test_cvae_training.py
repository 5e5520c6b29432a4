"""dexgrasp-train cvae: split by (object, rest pose), overfitting, determinism, SIGKILL resume,
torchrun/DDP equivalence, the run folder's files."""

from __future__ import annotations

import csv
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import pyarrow.parquet as pq
import torch

from cvae_testdata import TEST_CFG, make_tiny_dataset, train_config
from dexgrasp_agents.models.checkpoint import CheckpointMismatchError, load_cvae, read_checkpoint
from dexgrasp_agents.models.cvae import FingertipCVAE
from dexgrasp_agents.training.batches import prepare
from dexgrasp_agents.training.cli import main as cli_main
from dexgrasp_agents.training.loop import train
from dexgrasp_agents.training.split import shard_key, split_keys, split_shards
from dexgrasp_dataset import load

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def data(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return make_tiny_dataset(tmp_path_factory.mktemp("cvae") / "grasps")


def _cli(data: Path, out: Path, *extra: str) -> list[str]:
    return ["cvae", "--data", str(data), "--out", str(out), "--preset", "test",
            "--batch-size", "16", "--lr", "3e-3", "--threads", "1", "--no-progress", *extra]


def _env() -> dict:
    return {**os.environ, "OMP_NUM_THREADS": "1", "PYTHONPATH": str(REPO)}


def test_split_never_puts_a_pose_on_both_sides(data: Path) -> None:
    keys = [(o, p) for o in ("a", "b", "c") for p in range(4)] + [("d", 0), ("d", 1)]
    train_k, test_k = split_keys(keys, test_per_object=1, min_poses=3, seed=5)
    assert not set(train_k) & set(test_k) and set(train_k) | set(test_k) == set(keys)
    assert sorted(o for o, _ in test_k) == ["a", "b", "c"]  # 'd' has 2 poses: kept for training
    assert split_keys(keys, seed=5) == (train_k, test_k) and split_keys(keys, seed=6) != (train_k, test_k)
    train_s, test_s = split_shards(load(data).shards)
    assert len(test_s) == 1 and len(train_s) == 2

    def poses(shards) -> set:  # (object, stored rest pose) of every row the reader yields
        return {(o, tuple(np.round(r.numpy(), 5))) for b in load(data).batches(64, shards=shards)
                for o, r in zip(b["object"], b["rest_pose"])}

    assert poses(train_s) and poses(test_s) and not poses(train_s) & poses(test_s)
    assert len(poses(test_s)) == 1 and len(poses(train_s)) == 2


def test_a_small_model_overfits_a_small_dataset(data: Path) -> None:
    """Up to 16 grasps of one rest pose (13 with mujoco 4.2.0): the mean contact error falls
    below 1 cm in 400 Adam steps (from about 3.5 cm at initialisation; 0.56 cm measured)."""
    torch.manual_seed(0)
    torch.set_num_threads(1)
    cfg = TEST_CFG.__class__(**{**TEST_CFG.to_dict(), "alpha": 1e-4})
    reader = load(data)
    batch = next(reader.batches(16, shards=reader.shards[:1]))
    local, contacts = prepare(batch, cfg, None)
    assert len(local) >= 8, len(local)
    model = FingertipCVAE(cfg)
    opt = torch.optim.Adam(model.parameters(), 3e-3)
    gen = torch.Generator().manual_seed(0)
    first = None
    for _ in range(400):
        out = model.loss(local, contacts, torch.randn(len(local), cfg.latent_dim, generator=gen))
        first = first if first is not None else out["point_error"].item()
        opt.zero_grad()
        out["loss"].backward()
        opt.step()
    assert first > 0.025 and out["point_error"].item() < 0.010


def test_training_is_deterministic_and_writes_the_run_folder(data: Path, tmp_path: Path) -> None:
    a = train(TEST_CFG, train_config(data, tmp_path / "a"))
    b = train(TEST_CFG, train_config(data, tmp_path / "b"))
    assert a == {**b, "seconds": a["seconds"]}
    wa, wb = read_checkpoint(tmp_path / "a" / "last.pt"), read_checkpoint(tmp_path / "b" / "last.pt")
    for k in wa["model"]:
        assert torch.equal(wa["model"][k], wb["model"][k]), k
    for f in ("last.pt", "best.pt", "log.csv", "curves.png"):
        assert (tmp_path / "a" / f).is_file(), f
    rows = list(csv.DictReader(open(tmp_path / "a" / "log.csv")))
    assert [int(r["epoch"]) for r in rows] == [0, 1, 2]
    assert float(rows[-1]["train_loss"]) < float(rows[0]["train_loss"])
    assert wa["split"]["test"] == [list(shard_key(s)) for s in split_shards(load(data).shards)[1]]
    train_side = split_shards(load(data).shards)[0]
    learned = sum(len(pq.read_table(s)) for s in train_side)
    assert wa["train"]["train_records"] == wa["split"]["train_records"] == learned > 0
    c = train(TEST_CFG, train_config(data, tmp_path / "c", seed=1))
    assert c["train_loss"] != a["train_loss"]
    model = load_cvae(tmp_path / "a" / "last.pt")
    assert model.checkpoint_info["epoch"] == 2 and not model.training


def test_resume_after_sigkill_gives_the_same_weights(data: Path, tmp_path: Path) -> None:
    epochs = "6"
    assert cli_main(_cli(data, tmp_path / "full", "--epochs", epochs)) == 0
    run = tmp_path / "killed"
    cmd = [sys.executable, "-m", "dexgrasp_agents.training.cli", *_cli(data, run, "--epochs", epochs)]
    proc = subprocess.Popen(cmd, env=_env(), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 60
    while not _epochs_done(run) >= 2 and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    done = _epochs_done(run)
    assert 2 <= done < 6, f"kill landed after {done} epochs; the test needs a mid-run kill"
    subprocess.run(cmd, env=_env(), check=True, stdout=subprocess.DEVNULL)
    full, resumed = read_checkpoint(tmp_path / "full" / "last.pt"), read_checkpoint(run / "last.pt")
    assert resumed["epoch"] == 5 and len(resumed["history"]) == 6
    for k in full["model"]:
        assert torch.equal(full["model"][k], resumed["model"][k]), k
    # resuming with other settings is refused, naming what differs
    with pytest.raises(CheckpointMismatchError, match=r"lr: 0\.003 != 0\.001"):
        train(TEST_CFG, train_config(data, run, epochs=6, lr=1e-3))
    bigger = TEST_CFG.__class__(**{**TEST_CFG.to_dict(), "latent_dim": 6})
    with pytest.raises(CheckpointMismatchError, match="latent_dim: 4 != 6"):
        train(bigger, train_config(data, run, epochs=6, lr=3e-3))


def _epochs_done(run: Path) -> int:
    log = run / "log.csv"
    try:
        return max(0, len(log.read_text().strip().splitlines()) - 1) if log.is_file() else 0
    except OSError:
        return 0


def test_torchrun_two_processes_follow_the_one_process_curve(data: Path, tmp_path: Path) -> None:
    """gloo, 2 processes x 8 rows vs 1 process x 16 rows, 2 epochs: every logged loss agrees to
    1e-5 relative (only the gradient all-reduce's summation order differs)."""
    assert cli_main(_cli(data, tmp_path / "one", "--epochs", "2")) == 0
    cmd = [sys.executable, "-m", "torch.distributed.run", "--nproc_per_node", "2",
           "--master_port", str(29500 + os.getpid() % 1000), "-m",
           "dexgrasp_agents.training.cli", *_cli(data, tmp_path / "two", "--epochs", "2")]
    subprocess.run(cmd, env=_env(), check=True, timeout=120, stdout=subprocess.DEVNULL)
    one = list(csv.DictReader(open(tmp_path / "one" / "log.csv")))
    two = list(csv.DictReader(open(tmp_path / "two" / "log.csv")))
    assert len(one) == len(two) == 2
    for r1, r2 in zip(one, two):
        for k in ("train_loss", "train_rec", "train_kl", "test_loss", "test_point_error"):
            assert float(r2[k]) == pytest.approx(float(r1[k]), rel=1e-5), k
