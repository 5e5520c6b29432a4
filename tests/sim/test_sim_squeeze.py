"""The squeeze law and its default forces."""

from __future__ import annotations

import numpy as np
import pytest

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.execution import ExecutionConfig, default_forces, squeeze_targets
from dexgrasp_env.hand.layout import FINGER_SLICES, FINGERS, GRASP_FINGERS


def test_default_forces_balance_force_and_moment():
    pads = np.array([[-0.02, 0.0, 0.1], [0.02, 0.02, 0.1], [0.02, -0.02, 0.1]])  # th, ff, mf
    forces = default_forces(pads, 4.0)
    assert np.linalg.norm(forces[0]) == pytest.approx(4.0)
    # 4 N against 2 x 2 N along lines slanted by atan(0.5): the residual is 4 (1 - cos) = 0.42 N
    assert np.allclose(forces.sum(axis=0), [4 * (1 - 2 / np.sqrt(5)), 0, 0], atol=1e-12)
    moment = np.cross(pads - pads[0], forces).sum(axis=0)
    assert np.allclose(moment, 0.0, atol=1e-12)
    # every pad pushes inwards (towards the others)
    assert np.all(np.einsum("ij,ij->i", forces, pads.mean(axis=0) - pads) > 0)


def test_squeeze_moves_only_grasp_fingers_along_jacobian_transpose(make_physics):
    _, phys = make_physics("sugar_box")
    q = np.zeros(22)
    q[2] = 0.5
    q[6:] = 0.3
    q[18] = 0.8
    phys.set_hand_q(q)
    forces = np.array([[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]])
    out = squeeze_targets(phys, q, forces, gain_kp=3.5)  # the built-in finger servos have kp = 10
    jac = phys.pad_jacobians()
    assert np.array_equal(out[:6], q[:6]) and np.array_equal(out[FINGER_SLICES["rf"]],
                                                            q[FINGER_SLICES["rf"]])
    for row, finger in enumerate(GRASP_FINGERS):
        cols = FINGER_SLICES[finger]
        expect = q[cols] + 0.35 * jac[FINGERS.index(finger)][:, cols].T @ forces[row]
        assert np.allclose(out[cols], expect)
        # a small squeeze moves the pad along +f (first-order: J J^T is positive semidefinite)
        jj = jac[FINGERS.index(finger)][:, cols]
        assert forces[row] @ jj @ (out[cols] - q[cols]) >= 0


@pytest.mark.parametrize("field", ["close_time", "squeeze_gain_kp", "lift_height"])
def test_config_rejects_negative_values(field):
    with pytest.raises(InvalidArgumentError, match=field):
        ExecutionConfig(**{field: -1.0})
    with pytest.raises(InvalidArgumentError, match="push_mass"):
        ExecutionConfig(push_mass=0.0)
