"""friction_tangents: orthonormal, right-handed, deterministic."""

from __future__ import annotations

import numpy as np
import pytest

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.grasp import friction_tangents


def test_right_handed_orthonormal_frames() -> None:
    n = np.random.default_rng(0).normal(size=(1000, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    t = friction_tangents(n)
    assert t.shape == (1000, 2, 3)
    frame = np.concatenate([t, n[:, None]], axis=1)
    assert np.allclose(frame @ frame.transpose(0, 2, 1), np.eye(3), atol=1e-12)
    assert np.allclose(np.cross(t[:, 0], t[:, 1]), n, atol=1e-12)
    assert np.array_equal(friction_tangents(n), t)


def test_axis_normals_give_world_axes() -> None:
    t = friction_tangents(np.array([[0.0, 0, 1], [1.0, 0, 0]]))
    assert np.allclose(t[0], [[1, 0, 0], [0, 1, 0]])
    assert np.allclose(np.cross(t[1, 0], t[1, 1]), [1, 0, 0])


def test_rejects_zero_normal() -> None:
    with pytest.raises(InvalidArgumentError, match="zero-length normal"):
        friction_tangents(np.zeros((1, 3)))
