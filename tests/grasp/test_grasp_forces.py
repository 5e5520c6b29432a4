"""solve_contact_forces satisfies every constraint; force/torque ratios have their known values."""

from __future__ import annotations

import numpy as np
import pytest
from grasp_samplers import SAMPLERS, random_triplets

from dexgrasp_env.errors import InvalidArgumentError, UnknownNameError
from dexgrasp_env.grasp import (force_ratio, friction_tangents, is_wrench_feasible,
                                solve_contact_forces, torque_ratio)


@pytest.mark.parametrize("shape", sorted(SAMPLERS))
@pytest.mark.parametrize("mu", [0.5, 1.0])
def test_forces_satisfy_constraints(shape: str, mu: float) -> None:
    p, n = random_triplets(np.random.default_rng(5), shape, 300)
    t = friction_tangents(n)
    res = solve_contact_forces(p, n, mu, f_min=2.0, tangents=t)
    assert np.array_equal(res.feasible, is_wrench_feasible(p, n, mu, tangents=t))
    f = res.forces
    normal = -np.sum(f * n, axis=-1)
    tang = np.abs(np.einsum("bij,bikj->bik", f, t))  # (B,3,2)
    scale = np.maximum(1.0, np.abs(f).max(axis=(1, 2)))[:, None]
    assert np.all(normal >= 2.0 - 1e-6 * scale)
    assert np.all(tang <= mu * normal[..., None] + 1e-6 * scale[..., None])
    ok = res.feasible
    assert ok.any() and (~ok).any()
    assert np.abs(f[ok].sum(axis=1)).max() <= 1e-6 * scale[ok].max()
    assert np.abs(np.cross(p[ok], f[ok]).sum(axis=1)).max() <= 1e-6 * scale[ok].max()
    assert np.all(res.objective[ok] <= 1e-12 * scale[ok, 0] ** 2)
    assert np.all(res.objective[~ok] > 0)


def test_infeasible_same_face_objective() -> None:
    # three pushes on one face: best is all forces at f_min along -n, J = (3 f_min)^2 exactly
    p = np.array([[[0, 0, 0.1], [0.02, 0, 0.1], [0, 0.03, 0.1]]])
    n = np.tile([0.0, 0, 1], (1, 3, 1))
    res = solve_contact_forces(p, n, 0.5, f_min=1.0)
    assert not res.feasible[0]
    assert res.objective[0] == pytest.approx(9.0, rel=1e-9)


def test_ratio_known_values() -> None:
    p = np.array([[0.05, 0, 0], [-0.05, 0, 0], [0, 0.05, 0]])
    f = np.array([[-1.0, 0, 0], [1, 0, 0], [0, 0, 0]])
    assert force_ratio(f) == pytest.approx(0.0)
    single = np.array([[0.0, 0, 2.0], [0, 0, 0], [0, 0, 0]])
    assert force_ratio(single) == pytest.approx(300.0)
    lifted = p + [0, 0, 1.0]  # balanced pinch far from the world origin: still 0 torque ratio
    assert torque_ratio(lifted, f) == pytest.approx(0.0, abs=1e-12)
    assert torque_ratio(p, single) == pytest.approx(300.0)
    assert torque_ratio(p + 5.0, single, origin="centroid") == pytest.approx(
        torque_ratio(p, single, origin="centroid"))


def test_ratio_errors() -> None:
    with pytest.raises(InvalidArgumentError, match="all forces are zero"):
        force_ratio(np.zeros((3, 3)))
    with pytest.raises(UnknownNameError, match="unknown moment origin 'com'; valid choices: centroid"):
        torque_ratio(np.ones((3, 3)), np.ones((3, 3)), origin="com")
    with pytest.raises(InvalidArgumentError, match="f_min must be finite and > 0, got 0"):
        solve_contact_forces(np.ones((1, 3, 3)), np.tile([0.0, 0, 1], (1, 3, 1)), 0.5, f_min=0)
