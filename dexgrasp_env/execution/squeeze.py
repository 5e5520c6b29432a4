"""The paper's squeeze: ``theta <- theta + k J_i^T f_i`` for the three grasp fingers."""

from __future__ import annotations

import mujoco
import numpy as np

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
    """Finger targets (nq,) after the squeeze, from the pad Jacobians at the current state.

    Args:
        targets: (nq,) current actuator targets (the planned q).
        forces: (3, 3) forces (N, world) the hand applies on the object at (th, ff, mf).
        gain_kp: k x kp (unitless); each joint's k is ``gain_kp`` divided by its servo's kp
            (read from the model), so ``gain_kp = 1`` would produce f against a rigid contact.
    """
    hand = physics.hand
    jac = physics.pad_jacobians()  # (n_fingers, 3, nq)
    kp = physics.servo_gains()
    out = np.array(targets, float)
    for row, finger in enumerate(hand.grasp_fingers):
        cols = hand.finger_slices[finger]
        out[cols] += gain_kp / kp[cols] * (jac[hand.fingers.index(finger)][:, cols].T @ forces[row])
    return out


def grip_scale(physics: Physics, forces: np.ndarray, fraction: float) -> float:
    """The factor s >= 1 that scales a balanced squeeze ``forces`` (3, 3) N (th, ff, mf, world)
    until its largest finger joint torque ``|J_i^T s f_i|`` reaches ``fraction`` of that joint
    actuator's force range (N m, read from the model). ``J_i`` is the Jacobian of the point
    where pad i touches the object now (the deepest contact of its tip geom; the pad site when
    it touches nothing): the force acts there, so that is the torque the servo must hold.

    Scaling keeps a balanced squeeze balanced and inside every friction cone, and for any load
    whose totals ``f + d`` lie inside the cones so do ``s f + d = (s - 1) f + (f + d)`` (cones
    are convex): the grip only gains friction margin. 1 when ``fraction`` is 0, the forces are
    zero, or the squeeze already uses that much of the range.
    """
    forces = np.asarray(forces, float)
    if fraction <= 0 or not np.any(forces):
        return 1.0
    jac = contact_jacobians(physics)
    act = physics.index.hand_act
    limited = physics.model.actuator_forcelimited[act].astype(bool)
    limit = np.where(limited, np.abs(physics.model.actuator_forcerange[act]).min(axis=1), np.inf)
    scale = np.inf
    for row, finger in enumerate(physics.hand.grasp_fingers):
        cols = physics.hand.finger_slices[finger]
        tau = np.abs(jac[row][:, cols].T @ forces[row])
        with np.errstate(divide="ignore"):
            scale = min(scale, float(np.min(np.where(tau > 1e-12, fraction * limit[cols] / tau, np.inf))))
    return max(1.0, scale) if np.isfinite(scale) else 1.0


def contact_jacobians(physics: Physics) -> np.ndarray:
    """(3, 3, nq) positional Jacobians (th, ff, mf) of the point where each grasp pad's tip geom
    touches the object most deeply, w.r.t. ``q``; the pad site's where it has no contact."""
    model, data = physics.model, physics.data
    sites = physics.pad_jacobians()
    obj = physics.index.masks["object"]
    out = np.empty((3, 3, sites.shape[2]))
    full = np.zeros((3, model.nv))
    n = data.ncon
    g1, g2, dist = data.contact.geom1[:n], data.contact.geom2[:n], data.contact.dist[:n]
    hand = physics.hand
    for row, finger in enumerate(hand.grasp_fingers):
        tip = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, hand.tip_geoms[hand.fingers.index(finger)])
        rows = np.flatnonzero(((g1 == tip) & obj[g2]) | ((g2 == tip) & obj[g1]))
        if len(rows) == 0:
            out[row] = sites[hand.fingers.index(finger)]
            continue
        point = data.contact.pos[rows[np.argmin(dist[rows])]]
        mujoco.mj_jac(model, data, full, None, np.asarray(point, float), int(model.geom_bodyid[tip]))
        out[row] = full[:, physics.index.hand_dof]
    return out


def grasp_pads(physics: Physics) -> np.ndarray:
    """World positions (3, 3) of the grasp fingers' pad sites, order (th, ff, mf)."""
    tips = physics.fingertip_positions()
    return tips[list(physics.hand.grasp_finger_index)]


__all__ = ["contact_jacobians", "default_forces", "grasp_pads", "grip_scale", "squeeze_targets"]
