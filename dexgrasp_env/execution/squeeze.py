"""The paper's squeeze: ``theta <- theta + k J_i^T f_i`` for the three grasp fingers."""

from __future__ import annotations

import numpy as np

from dexgrasp_env.hand.layout import FINGER_SLICES, FINGERS, GRASP_FINGERS
from dexgrasp_env.sim.physics import Physics


def default_forces(pads: np.ndarray, magnitude: float) -> np.ndarray:
    """A balanced default squeeze (3, 3) N for pads (3, 3) at (th, ff, mf), world frame.

    The thumb pushes towards the midpoint of the index and middle pads with ``magnitude`` N;
    index and middle each push towards the thumb pad with half of it. Every line of action
    passes through the thumb pad or the finger midpoint, so the net moment about the thumb pad
    is zero and the net force vanishes when both fingers are equally far from the thumb.
    """
    pads = np.asarray(pads, float)
    thumb, fingers = pads[0], pads[1:]
    to_mid = fingers.mean(axis=0) - thumb
    to_thumb = thumb - fingers
    out = np.empty((3, 3))
    out[0] = magnitude * _unit(to_mid)
    out[1:] = 0.5 * magnitude * np.array([_unit(v) for v in to_thumb])
    return out


def _unit(v: np.ndarray) -> np.ndarray:
    return v / max(float(np.linalg.norm(v)), 1e-9)


def squeeze_targets(physics: Physics, targets: np.ndarray, forces: np.ndarray,
                    gain_kp: float) -> np.ndarray:
    """Finger targets (22,) after the squeeze, from the pad Jacobians at the current state.

    Args:
        targets: (22,) current actuator targets (the planned q).
        forces: (3, 3) forces (N, world) the hand applies on the object at (th, ff, mf).
        gain_kp: k x kp (unitless); each joint's k is ``gain_kp`` divided by its servo's kp
            (read from the model), so ``gain_kp = 1`` would produce f against a rigid contact.
    """
    jac = physics.pad_jacobians()  # (4, 3, 22)
    kp = physics.servo_gains()
    out = np.array(targets, float)
    for row, finger in enumerate(GRASP_FINGERS):
        cols = FINGER_SLICES[finger]
        out[cols] += gain_kp / kp[cols] * (jac[FINGERS.index(finger)][:, cols].T @ forces[row])
    return out


def grasp_pads(physics: Physics) -> np.ndarray:
    """World positions (3, 3) of the grasp fingers' pad sites, order (th, ff, mf)."""
    tips = physics.fingertip_positions()
    return tips[[FINGERS.index(f) for f in GRASP_FINGERS]]


__all__ = ["default_forces", "grasp_pads", "squeeze_targets"]
