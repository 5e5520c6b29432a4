"""MuJoCo collision check of final grasp configurations (one compiled scene per worker).

A configuration passes when, with the object at its rest pose, MuJoCo's collision detection
(``mj_kinematics`` + ``mj_collision``, margin 0: only penetrating pairs) reports
- no contact between the object and any hand geom other than the three grasping pads
  (thumb, index, middle tip capsules; the ring pad counts as a collision),
- no contact between any hand geom and the table,
- no contact between two hand geoms (fingers crossing each other).
"""

from __future__ import annotations

import mujoco
import numpy as np

from dexgrasp_env.sim.physics import Physics


class CollisionChecker:
    """Checks hand configurations ``q`` (nq,) against one scene (hand + object + table; the
    hand the model names, :func:`dexgrasp_env.sim.index.model_hand`)."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self.physics = Physics(model)
        self.model, self.data = model, self.physics.data
        idx = self.physics.index
        masks = idx.masks
        allowed = np.zeros(model.ngeom, bool)
        hand = self.physics.hand
        for i in hand.grasp_finger_index:
            allowed[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, hand.tip_geoms[i])] = True
        self._hand = masks["hand"]
        self._forbid_obj = masks["hand"] & ~allowed
        self._obj = masks["object"]
        self._table = masks["table"]
        names = [model.geom(i).name for i in range(model.ngeom)]
        self._palm = masks["hand"] & np.array(
            [not any(part in n for part in ("tip", "distal", "medial")) for n in names])

    def set_object(self, position: np.ndarray, quat: np.ndarray) -> None:
        """Place the object (position m, quaternion w, x, y, z) for the following checks."""
        self.data.qpos[self.physics.index.object_qpos] = np.r_[position, quat / np.linalg.norm(quat)]

    def contacts_ok(self, q: np.ndarray) -> bool:
        """True when hand configuration ``q`` (22,) has none of the forbidden contacts."""
        self.data.qpos[self.physics.index.hand_qpos] = q
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_collision(self.model, self.data)
        n = self.data.ncon
        if n == 0:
            return True
        g1 = self.data.contact.geom1[:n]
        g2 = self.data.contact.geom2[:n]
        bad = (self._forbid_obj[g1] & self._obj[g2]) | (self._obj[g1] & self._forbid_obj[g2])
        bad |= (self._hand[g1] & self._table[g2]) | (self._table[g1] & self._hand[g2])
        bad |= self._hand[g1] & self._hand[g2]
        return not bool(bad.any())

    def palm_clear(self, q: np.ndarray, depth: float) -> bool:
        """Seed screen: True unless the palm, finger bases or proximal links of ``q`` (22,)
        penetrate the object or the table deeper than ``depth`` (m)."""
        self.data.qpos[self.physics.index.hand_qpos] = q
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_collision(self.model, self.data)
        n = self.data.ncon
        g1, g2 = self.data.contact.geom1[:n], self.data.contact.geom2[:n]
        other = self._obj | self._table
        hit = (self._palm[g1] & other[g2]) | (other[g1] & self._palm[g2])
        return not bool((hit & (self.data.contact.dist[:n] < -depth)).any())

    def check(self, qs: np.ndarray) -> np.ndarray:
        """(B,) bool: :meth:`contacts_ok` for each row of ``qs`` (B, 22)."""
        return np.fromiter((self.contacts_ok(q) for q in np.asarray(qs, float)), bool, len(qs))


__all__ = ["CollisionChecker"]
