"""Shared helpers of the CVAE tests: a tiny generated dataset, small clouds, a train runner."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from dexgrasp_agents.models.config import preset
from dexgrasp_agents.training.config import TrainConfig
from dexgrasp_dataset import GenerateConfig, generate

TINY = GenerateConfig(rest_poses=3, points=64, max_grasps_per_pose=40, seed=0, certify=False)
TEST_CFG = preset("test")


def make_tiny_dataset(out: Path) -> Path:
    """gelatin_box, 3 rest poses, 64 points, <= 40 grasps per pose (about 10 s)."""
    summary = generate("gelatin_box", out, TINY, workers=1, progress=False)
    assert not summary.failures, summary.failures
    return out


def box_cloud(n: int = 200, seed: int = 0) -> torch.Tensor:
    """(n, 3) points on an asymmetric box surface-ish blob (no symmetry: a unique yaw frame)."""
    rng = np.random.default_rng(seed)
    p = rng.uniform(-1, 1, (n, 3)) * np.array([0.09, 0.04, 0.06])
    p[: n // 3, 0] = np.abs(p[: n // 3, 0]) ** 0.5 * 0.09  # skew along x
    p[:, 2] += 0.08
    return torch.as_tensor(p, dtype=torch.float32)


def train_config(data: Path, out: Path, **kw) -> TrainConfig:
    base = dict(data=str(data), out=str(out), epochs=3, batch_size=16, lr=3e-3, lr_final=1e-3,
                seed=0, threads=1, progress=False)
    return TrainConfig(**{**base, **kw})
