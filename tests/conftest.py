"""Shared test configuration: headless rendering, single-threaded BLAS, the optional YCB folder."""

from __future__ import annotations

import os
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")  # before any test imports mujoco
os.environ.setdefault("OMP_NUM_THREADS", "1")

import pytest  # noqa: E402

REPO_ROOT = Path(__file__).resolve().parents[1]


def _ycb_dir() -> Path | None:
    env = os.environ.get("DEXGRASP_YCB_DIR")
    candidates = [Path(env)] if env else []
    candidates.append(REPO_ROOT.parent / "shared" / "ycb")
    for path in candidates:
        if path.is_dir() and any(path.iterdir()):
            return path
    return None


@pytest.fixture(scope="session")
def ycb_dir() -> Path:
    """The folder of YCB meshes (DEXGRASP_YCB_DIR or ../shared/ycb); skips when absent."""
    path = _ycb_dir()
    if path is None:
        pytest.skip("no YCB folder (set DEXGRASP_YCB_DIR or provide ../shared/ycb)")
    return path
