"""Shared fixtures of the kinematics tests: one hand, the MuJoCo model it was read from."""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402
import pytest  # noqa: E402
import torch  # noqa: E402

from dexgrasp_env.hand import FINGER_SLICES, RING_CLEAR, builtin_hand_xml_path  # noqa: E402
from dexgrasp_env.kinematics import HandKinematics  # noqa: E402


@pytest.fixture(scope="session")
def kin() -> HandKinematics:
    return HandKinematics(dtype=torch.float64)


@pytest.fixture(scope="session")
def mj_model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(builtin_hand_xml_path()))


def _random_q(kin: HandKinematics, n: int, seed: int, *, ring_clear: bool = False) -> torch.Tensor:
    """(n, 22) uniform within the joint limits (torch.Generator seeded)."""
    g = torch.Generator().manual_seed(seed)
    q = kin.lower + (kin.upper - kin.lower) * torch.rand(n, 22, generator=g, dtype=kin.dtype)
    if ring_clear:
        q[:, FINGER_SLICES["rf"]] = torch.as_tensor(RING_CLEAR, dtype=kin.dtype)
    return q


@pytest.fixture(scope="session")
def random_q(kin: HandKinematics):
    """``random_q(n, seed, ring_clear=False)`` -> (n, 22) configurations within the limits."""
    return lambda n, seed, **kw: _random_q(kin, n, seed, **kw)
