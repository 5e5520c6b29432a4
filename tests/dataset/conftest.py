"""Shared fixtures of the dataset tests: one tiny generated dataset for the whole session."""

from __future__ import annotations

from pathlib import Path

import pytest

from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.run.generation import RunSummary, generate

TINY = GenerateConfig(rest_poses=2, points=48, max_grasps_per_pose=12, seed=3, certify=False,
                      certificates=False)
"""The kinematic pipeline without the certificate (fast); the certified pipeline has its own tests."""


@pytest.fixture(scope="session")
def tiny_dataset(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, RunSummary]:
    """sugar_box, 2 rest poses, 48 points, <= 12 grasps per pose (one worker)."""
    out = tmp_path_factory.mktemp("tiny") / "grasps"
    summary = generate("sugar_box", out, TINY, workers=1, progress=False)
    assert not summary.failures, summary.failures
    return out, summary
