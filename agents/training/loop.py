"""The CVAE training loop: seeded, deterministic on CPU, resumable, DDP-aware.

Every epoch e draws its randomness from streams seeded by (seed, e) alone (shuffle and
augmentation: ``np.random.default_rng([seed, e])``; FPS starts, jitter and eps: a torch
generator seeded with ``seed * 1_000_003 + e``), so restarting from the checkpoint written
after epoch e-1 replays epoch e exactly: a killed and resumed run ends with the same weights
as an uninterrupted one. ``RUN/last.pt`` is written atomically after every epoch and
``RUN/best.pt`` whenever the held-out test loss improves.

With ``camera_clouds`` the same shuffle/augmentation generator also draws each row's cloud among
its pose's dataset cloud and its K camera clouds (so the run stays deterministic and resumable),
the data fingerprint covers the camera-cloud files, and every epoch also scores the held-out
poses on all their camera clouds (``test_camera_*``; ``best.pt`` still follows ``test_loss``,
the dataset clouds, so runs with and without camera clouds are selected alike).
"""

from __future__ import annotations

import math
import os
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from dexgrasp_agents.models.checkpoint import (CheckpointMismatchError, check_config,
                                               read_checkpoint, save_checkpoint)
from dexgrasp_agents.models.config import CVAEConfig
from dexgrasp_agents.models.cvae import FingertipCVAE
from dexgrasp_agents.training.batches import FPSCache, data_fingerprint, prepare, shard_rows
from dexgrasp_agents.training.config import TrainConfig
from dexgrasp_agents.training.ddp import DistInfo, init_distributed, shutdown
from dexgrasp_agents.training.logs import write_csv, write_curves
from dexgrasp_agents.training.split import shard_key, split_shards
from dexgrasp_env.errors import InvalidArgumentError

METRICS = ("loss", "rec", "kl", "point_error")
PLOT_EVERY_S = 60.0
_LAST_PLOT = -1e9


class _Loss(nn.Module):
    """Forward = the loss dict, so DDP sees the forward pass it synchronises."""

    def __init__(self, model: FingertipCVAE) -> None:
        super().__init__()
        self.model = model

    def forward(self, local: torch.Tensor, contacts: torch.Tensor, eps: torch.Tensor):
        return self.model.loss(local, contacts, eps)


def resolve_device(name: str) -> torch.device:
    if name == "cuda" and not torch.cuda.is_available():
        raise InvalidArgumentError("--device cuda requested but torch.cuda.is_available() is "
                                   "False; valid here: auto, cpu")
    return torch.device("cuda" if name == "auto" and torch.cuda.is_available() else
                        ("cpu" if name == "auto" else name))


def epoch_lr(tc: TrainConfig, epoch: int) -> float:
    """Cosine from lr (epoch 0) to lr_final (last epoch)."""
    t = epoch / max(tc.epochs - 1, 1)
    return tc.lr_final + 0.5 * (tc.lr - tc.lr_final) * (1 + math.cos(math.pi * t))


def _generators(tc: TrainConfig, epoch: int) -> tuple[np.random.Generator, torch.Generator]:
    return (np.random.default_rng([tc.seed, epoch]),
            torch.Generator().manual_seed(tc.seed * 1_000_003 + epoch))


def train_epoch(loss_mod: nn.Module, opt: torch.optim.Optimizer, reader, shards: list[Path],
                cfg: CVAEConfig, tc: TrainConfig, epoch: int, dist_info: DistInfo,
                device: torch.device, bar=None, cache: FPSCache | None = None
                ) -> dict[str, float]:
    """One pass over the training shards; returns the epoch means of :data:`METRICS`."""
    rng, gen = _generators(tc, epoch)
    for g in opt.param_groups:
        g["lr"] = epoch_lr(tc, epoch)
    sums, steps = torch.zeros(len(METRICS), dtype=torch.float64), 0
    for batch in reader.batches(tc.batch_size, shuffle=True, augment=True, rng=rng,
                                shards=shards, drop_last=True,
                                max_translation=tc.max_translation,
                                camera_clouds=tc.camera_clouds):
        local, contacts = prepare(batch, cfg, gen, tc.jitter, cache=cache)
        eps = torch.randn(len(local), cfg.latent_dim, generator=gen)
        parts = [dist_info.share(x).to(device) for x in (local, contacts, eps)]
        out = loss_mod(*parts)
        opt.zero_grad(set_to_none=True)
        out["loss"].backward()
        opt.step()
        sums += torch.stack([out[k].detach().double().cpu() for k in METRICS])
        steps += 1
        if bar is not None:
            bar.update(1)
            bar.set_postfix(loss=f"{float(out['loss']):.4f}",
                            err_cm=f"{100 * float(out['point_error']):.2f}")
    if steps == 0:
        raise InvalidArgumentError(f"no full training batch: {shard_rows(shards)} training rows "
                                   f"< --batch-size {tc.batch_size}")
    means = dist_info.mean(sums / steps)
    return {f"train_{k}": float(v) for k, v in zip(METRICS, means)}


@torch.no_grad()
def evaluate(model: FingertipCVAE, reader, shards: list[Path], cfg: CVAEConfig,
             device: torch.device, batch_size: int = 256, cache: FPSCache | None = None
             ) -> dict[str, float]:
    """Held-out metrics with z = mu (posterior mean), no augmentation, FPS from point 0."""
    return _scores(model, reader.batches(batch_size, shards=shards), cfg, device, cache, "test")


@torch.no_grad()
def evaluate_camera(model: FingertipCVAE, reader, shards: list[Path], cfg: CVAEConfig,
                    device: torch.device, batch_size: int = 256, cache: FPSCache | None = None
                    ) -> dict[str, float]:
    """:func:`evaluate` on every camera cloud of the held-out poses (each row moved to each
    cloud's object pose): ``test_camera_*``."""
    return _scores(model, reader.camera_batches(batch_size, shards=shards), cfg, device, cache,
                   "test_camera")


def _scores(model: FingertipCVAE, batches, cfg: CVAEConfig, device: torch.device,
            cache: FPSCache | None, prefix: str) -> dict[str, float]:
    sums, rows = torch.zeros(len(METRICS), dtype=torch.float64), 0
    for batch in batches:
        local, contacts = prepare(batch, cfg, None, device=device, cache=cache)
        out = model.loss(local, contacts, torch.zeros(len(local), cfg.latent_dim, device=device))
        sums += len(local) * torch.stack([out[k].double().cpu() for k in METRICS])
        rows += len(local)
    return {f"{prefix}_{k}": float(v) for k, v in zip(METRICS, sums / max(rows, 1))}


def _start_state(out: Path, cfg: CVAEConfig, tc: TrainConfig, fingerprint: str,
                 model: FingertipCVAE, opt: torch.optim.Optimizer) -> tuple[int, list[dict]]:
    """Resume from RUN/last.pt if it exists (after checking that nothing that changes the
    result differs); returns (first epoch to run, history)."""
    last = out / "last.pt"
    if not last.is_file():
        return 0, []
    ckpt = read_checkpoint(last)
    check_config(ckpt, cfg, f"resuming {last}")
    stored = {k: ckpt["train"].get(k, TrainConfig.default_of(k)) for k in tc.result_args()}
    diffs = [f"{k}: {stored[k]!r} != {v!r}" for k, v in tc.result_args().items()
             if stored[k] != v]
    if ckpt["data_fingerprint"] != fingerprint:
        diffs.append(f"data fingerprint: {ckpt['data_fingerprint']} != {fingerprint}")
    if diffs:
        raise CheckpointMismatchError(f"cannot resume {last}: the run was started with other "
                                      f"settings (checkpoint != requested): {'; '.join(diffs)}; "
                                      "use a new --out folder or the same arguments")
    model.load_state_dict(ckpt["model"])
    opt.load_state_dict(ckpt["optimizer"])
    return int(ckpt["epoch"]) + 1, list(ckpt["history"])


def _setup_threads(tc: TrainConfig, world: int) -> None:
    n = tc.threads or max(1, min(2, os.cpu_count() or 1) // world)
    torch.set_num_threads(n)


def train(cfg: CVAEConfig, tc: TrainConfig) -> dict[str, Any]:
    """Train (or resume) a run; returns the last epoch's metrics row."""
    from dexgrasp_dataset import load

    device = resolve_device(tc.device)
    saved = (torch.get_num_threads(), torch.are_deterministic_algorithms_enabled())
    _setup_threads(tc, int(os.environ.get("WORLD_SIZE", "1")))
    if device.type == "cpu":
        torch.use_deterministic_algorithms(True)
        torch.set_flush_denormal(True)  # Adam's second moments decay into denormals
    dist_info = init_distributed(device, tc.batch_size)
    try:
        return _run(cfg, tc, device, dist_info, load(tc.data))
    finally:
        shutdown(dist_info)
        # process-wide settings go back as they were: flush-to-zero left on made a later
        # scipy cKDTree build in the same process crash
        torch.set_flush_denormal(False)
        torch.set_num_threads(saved[0])
        torch.use_deterministic_algorithms(saved[1])


def _run(cfg: CVAEConfig, tc: TrainConfig, device: torch.device, dist_info: DistInfo,
         reader) -> dict[str, Any]:
    out = Path(tc.out)
    train_shards, test_shards = split_shards(reader.shards, tc.test_per_object, tc.min_poses,
                                             tc.seed)
    clouds = None
    if tc.camera_clouds:
        clouds = _check_clouds(reader, train_shards + test_shards)
    fingerprint = data_fingerprint(Path(tc.data), list(reader.shards), clouds)
    torch.manual_seed(tc.seed)
    model = FingertipCVAE(cfg).to(device)
    opt = torch.optim.Adam(model.parameters(), lr=tc.lr)
    first, history = _start_state(out, cfg, tc, fingerprint, model, opt)
    loss_mod: nn.Module = _Loss(model)
    if dist_info.world > 1:
        loss_mod = nn.parallel.DistributedDataParallel(loss_mod)
    split = {"train": [list(shard_key(s)) for s in train_shards],
             "test": [list(shard_key(s)) for s in test_shards],
             "train_records": shard_rows(train_shards), "test_records": shard_rows(test_shards)}
    steps = shard_rows(train_shards) // tc.batch_size
    bar = _bar(tc, dist_info, steps, first)
    cache = FPSCache(cfg.num_points)
    for epoch in range(first, tc.epochs):
        t0 = time.perf_counter()
        row = {"epoch": epoch, "lr": epoch_lr(tc, epoch)}
        row |= train_epoch(loss_mod, opt, reader, train_shards, cfg, tc, epoch, dist_info,
                           device, bar, cache)
        row |= evaluate(model, reader, test_shards, cfg, device, cache=cache) if test_shards else {}
        if tc.camera_clouds and test_shards:
            row |= evaluate_camera(model, reader, test_shards, cfg, device, cache=cache)
        row["seconds"] = round(time.perf_counter() - t0, 3)
        history.append(row)
        if dist_info.main:
            _publish(out, model, opt, cfg, tc, fingerprint, split, history)
        dist_info.barrier()
    if bar is not None:
        bar.close()
    return history[-1] if history else {}


def _check_clouds(reader, shards: list[Path]) -> list[Path]:
    """The camera-cloud files of these shards (InvalidArgumentError naming the first missing)."""
    from dexgrasp_dataset.io.shards import clouds_path

    files = []
    for s in shards:
        obj, pose = shard_key(s)
        path = clouds_path(reader.path, obj, pose)
        if not path.is_file():
            raise InvalidArgumentError(
                f"--use-camera-clouds: {s.name} has no camera clouds ({path.name} is missing); add "
                f"them with `dexgrasp-dataset add-camera-clouds {reader.path} --camera-clouds K`")
        files.append(path)
    return files


def _bar(tc: TrainConfig, dist_info: DistInfo, steps: int, first: int):
    if not (tc.progress and dist_info.main):
        return None
    from tqdm import tqdm

    return tqdm(total=steps * tc.epochs, initial=steps * first, unit="step", desc="cvae",
                dynamic_ncols=True)


def _publish(out: Path, model: FingertipCVAE, opt: torch.optim.Optimizer, cfg: CVAEConfig,
             tc: TrainConfig, fingerprint: str, split: dict, history: list[dict]) -> None:
    payload = {"config": cfg.to_dict(), "model": {k: v.detach().cpu() for k, v in
                                                  model.state_dict().items()},
               "optimizer": opt.state_dict(), "epoch": history[-1]["epoch"],
               "data_fingerprint": fingerprint, "metrics": history[-1], "history": history,
               "train": tc.result_args() | {"data": str(tc.data),
                                            "train_records": split["train_records"]},
               "split": split}
    save_checkpoint(out / "last.pt", payload)
    key = "test_loss" if "test_loss" in history[-1] else "train_loss"
    if history[-1][key] <= min(r[key] for r in history):
        save_checkpoint(out / "best.pt", payload)
    write_csv(out / "log.csv", history)
    global _LAST_PLOT
    final = history[-1]["epoch"] == tc.epochs - 1
    if final or time.monotonic() - _LAST_PLOT > PLOT_EVERY_S:  # matplotlib costs ~0.5 s
        write_curves(out / "curves.png", history)
        _LAST_PLOT = time.monotonic()


__all__ = ["epoch_lr", "evaluate", "evaluate_camera", "resolve_device", "train", "train_epoch"]
