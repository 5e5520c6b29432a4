"""Candidate assignments: all 3! orders, and pruning bounds that the hand really cannot exceed."""

from __future__ import annotations

import numpy as np
import torch

from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.pipeline import candidates as c
from dexgrasp_dataset.seeding import stream_int, stream_rng
from dexgrasp_env.kinematics import HandKinematics


def test_six_assignments_per_triplet() -> None:
    asg = c.assignments(np.array([[0, 1, 2], [3, 4, 5]]))
    assert asg.shape == (12, 3)
    assert {tuple(a) for a in asg[:6]} == {(0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0)}


def test_pruning_bounds_hold_for_random_hand_configurations() -> None:
    kin = HandKinematics()
    rng = np.random.default_rng(0)
    lo, hi = kin.lower.numpy(), kin.upper.numpy()
    q = lo + (hi - lo) * rng.random((20000, 22))
    tips = kin.fingertips(torch.as_tensor(q)).numpy()  # ff, mf, rf, th
    ff, mf, th = tips[:, 0], tips[:, 1], tips[:, 3]
    cfg = GenerateConfig()
    assert np.linalg.norm(ff - mf, axis=1).max() <= cfg.max_finger_gap
    assert np.linalg.norm(th - ff, axis=1).max() <= cfg.max_thumb_reach
    assert np.linalg.norm(th - mf, axis=1).max() <= cfg.max_thumb_reach


def test_prune_mask_rules() -> None:
    pts = np.array([[0, 0, 0.05], [0.06, 0, 0.05], [0.06, 0.03, 0.05], [0.06, 0.005, 0.05],
                    [0.06, 0.03, 0.005], [0.4, 0.0, 0.05], [0.4, 0.03, 0.05]])
    asg = np.array([[0, 1, 2], [0, 1, 3], [0, 1, 4], [0, 5, 6]])
    # ok; fingers overlap; a contact at the table; thumb out of reach
    np.testing.assert_array_equal(c.prune_mask(pts, asg, GenerateConfig()), [True, False, False, False])


def test_streams() -> None:
    a = stream_rng(0, "box", 1).random(3)
    np.testing.assert_array_equal(a, stream_rng(0, "box", 1).random(3))
    assert not np.allclose(a, stream_rng(0, "box", 2).random(3))
    assert stream_int(0, "box") != stream_int(1, "box")
