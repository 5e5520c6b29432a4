"""The pipeline's two cloud steps around the perception package: neighbour-mean denoising and
closing the unseen underside on the table plane."""

from __future__ import annotations

import numpy as np
import pytest

from dexgrasp_env.perception import convex_hull_model
from dexgrasp_env.perception.denoise import smooth_cloud
from dexgrasp_env.errors import InvalidArgumentError


def test_smoothing_shrinks_noise_across_a_face_and_keeps_the_face_in_place():
    rng = np.random.default_rng(0)
    face = np.c_[rng.uniform(-0.05, 0.05, (4000, 2)), np.full(4000, 0.1)]
    noisy = face + rng.normal(0.0, 0.002, face.shape)
    smooth = smooth_cloud(noisy, k=16)
    # measured: std 2.0 -> 0.94 mm; the spread a hull would take, 14.8 -> 5.8 mm
    assert np.std(smooth[:, 2]) < 0.5 * np.std(noisy[:, 2])
    assert np.ptp(smooth[:, 2]) < 0.5 * np.ptp(noisy[:, 2])
    assert np.mean(smooth[:, 2]) == pytest.approx(0.1, abs=2e-4)
    np.testing.assert_allclose(smooth_cloud(noisy, k=1), noisy)


def test_the_model_closes_a_floating_hull_down_to_the_table():
    rng = np.random.default_rng(1)
    # the visible part of a 6 x 4 x 10 cm box standing on z = 0: sides from 1 cm up, and the top
    sides = np.c_[rng.uniform(-0.03, 0.03, 3000), rng.choice([-0.02, 0.02], 3000),
                  rng.uniform(0.01, 0.1, 3000)]
    top = np.c_[rng.uniform(-0.03, 0.03, 1000), rng.uniform(-0.02, 0.02, 1000),
                np.full(1000, 0.1)]
    seen = np.concatenate([sides, top])
    floating, grounded = convex_hull_model(seen, table_height=None), convex_hull_model(seen)
    assert floating.mesh.bounds[0, 2] == pytest.approx(0.01, abs=1e-3)
    assert grounded.mesh.bounds[0, 2] == pytest.approx(0.0, abs=1e-12)
    assert grounded.mesh.volume == pytest.approx(0.06 * 0.04 * 0.1, rel=0.03)
    raised = convex_hull_model(seen + [0, 0, 0.2], table_height=0.2)
    assert raised.mesh.bounds[0, 2] == pytest.approx(0.2, abs=1e-12)
    with pytest.raises(InvalidArgumentError, match="cloud"):
        convex_hull_model(np.zeros((0, 3)))
