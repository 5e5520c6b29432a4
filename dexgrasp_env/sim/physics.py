"""Named accessors over a scene's ``MjModel`` / ``MjData``: the one view of the simulation that
the env, the dataset tools and the benchmark share (as dm_control's per-domain ``Physics``).

Frames: world (z up, table top at z = 0). Hand configurations ``q`` are (nq,) in the scene's
hand's layout (:attr:`Physics.hand`, a :class:`~dexgrasp_env.hand.HandSpec`; 22 for the Allegro
and the LEAP hand). Geom sets are resolved once, at construction, by name:
the hand is every geom under body ``wrist_mount``, the object every colliding geom of body
``object``, the table the geom ``table``.
"""

from __future__ import annotations

from typing import NamedTuple

import mujoco
import numpy as np

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.hand import HandSpec, resolve_hand
from dexgrasp_env.hand.pose import palm_pose_from_q
from dexgrasp_env.sim.index import SceneIndex
from dexgrasp_env.sim.mocap_root import hand_mocap_index


class Contact(NamedTuple):
    """One active contact: geom ids, position (3,) m, normal (3,) from geom1 to geom2, distance
    (m, negative = penetration)."""

    geom1: int
    geom2: int
    pos: np.ndarray
    normal: np.ndarray
    dist: float


class Physics:
    """Named views of a dexgrasp scene; ``model`` and ``data`` stay public for MuJoCo calls.

    ``hand``: the scene's :class:`HandSpec` (default: the one the model names, see
    :func:`dexgrasp_env.sim.index.model_hand`).
    """

    GROUPS = ("hand", "object", "table", "pads")

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData | None = None,
                 hand: HandSpec | None = None) -> None:
        self.model = model
        self.data = mujoco.MjData(model) if data is None else data
        self.index = SceneIndex(model, hand)
        self.hand: HandSpec = self.index.hand
        self.hand_mocap = hand_mocap_index(model)
        """Index of the mocap body the palm is welded to (``dexgraspbench`` preset), else -1."""

    # --- hand -------------------------------------------------------------------------------
    def hand_q(self) -> np.ndarray:
        """Current hand configuration (nq,) (m, rad)."""
        return self.data.qpos[self.index.hand_qpos].copy()

    def set_hand_q(self, q: np.ndarray) -> None:
        """Teleport the hand to ``q`` (nq,): qpos and actuator targets (and a welded root's
        mocap body), zero hand velocity."""
        q = validate_q(q, self.hand)
        self.data.qpos[self.index.hand_qpos] = q
        self.data.qvel[self.index.hand_dof] = 0.0
        self.set_hand_ctrl(q)
        mujoco.mj_forward(self.model, self.data)

    def set_hand_ctrl(self, targets: np.ndarray) -> None:
        """Actuator targets (nq,) in ``q`` order (m, rad); with a welded root
        (:mod:`dexgrasp_env.sim.mocap_root`) the mocap body moves to the palm pose of the
        wrist targets."""
        self.data.ctrl[self.index.hand_act] = targets
        if self.hand_mocap >= 0:
            pos, quat = palm_pose_from_q(targets)
            self.data.mocap_pos[self.hand_mocap] = pos
            self.data.mocap_quat[self.hand_mocap] = quat

    def hand_ctrl(self) -> np.ndarray:
        """Current actuator targets (nq,) in ``q`` order."""
        return self.data.ctrl[self.index.hand_act].copy()

    def servo_gains(self) -> np.ndarray:
        """Position-servo stiffness kp (nq,) of the hand actuators in ``q`` order (N/m for the
        wrist slides, N m / rad for the hinges), read from the compiled model."""
        return self.model.actuator_gainprm[self.index.hand_act, 0].copy()

    def fingertip_positions(self) -> np.ndarray:
        """World positions (n_fingers, 3) of the pad sites in the hand's finger order (m)."""
        return self.data.site_xpos[self.index.pad_sites].copy()

    def pad_jacobians(self) -> np.ndarray:
        """Positional Jacobians (n_fingers, 3, nq) of the pad sites w.r.t. ``q`` (finger order)."""
        jac = np.zeros((3, self.model.nv))
        out = np.empty((len(self.index.pad_sites), 3, len(self.index.hand_dof)))
        for i, site in enumerate(self.index.pad_sites):
            mujoco.mj_jacSite(self.model, self.data, jac, None, int(site))
            out[i] = jac[:, self.index.hand_dof]
        return out

    # --- object -----------------------------------------------------------------------------
    def object_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Object COM position (3,) m and orientation quaternion (4,) (w, x, y, z), world."""
        qpos = self.data.qpos[self.index.object_qpos]
        return qpos[:3].copy(), qpos[3:7].copy()

    def set_object_pose(self, pos: np.ndarray, quat: np.ndarray) -> None:
        """Teleport the object (position m, quaternion w,x,y,z), zero its velocity."""
        pos = np.asarray(pos, float).reshape(-1)
        quat = np.asarray(quat, float).reshape(-1)
        if pos.shape != (3,) or quat.shape != (4,) or not np.all(np.isfinite(np.r_[pos, quat])):
            raise InvalidArgumentError(f"object pose needs finite pos (3,), quat (4,); got "
                                       f"{pos.tolist()}, {quat.tolist()}")
        norm = np.linalg.norm(quat)
        if norm < 1e-9:
            raise InvalidArgumentError(f"object quaternion must be non-zero, got {quat.tolist()}")
        self.data.qpos[self.index.object_qpos] = np.r_[pos, quat / norm]
        self.data.qvel[self.index.object_dof] = 0.0
        mujoco.mj_forward(self.model, self.data)

    # --- contacts ---------------------------------------------------------------------------
    def contacts_between(self, a: str, b: str) -> list[Contact]:
        """Active contacts between two geom sets: a group name (``hand``, ``object``, ``table``,
        ``pads``) or a body name (all geoms of that body)."""
        mask_a, mask_b = self.index.geom_mask(a), self.index.geom_mask(b)
        g1, g2, sel = self._pairs(mask_a, mask_b)
        con = self.data.contact
        return [Contact(int(g1[i]), int(g2[i]), con.pos[i].copy(), con.frame[i, :3].copy(),
                        float(con.dist[i])) for i in np.flatnonzero(sel)]

    def _pairs(self, mask_a: np.ndarray, mask_b: np.ndarray):
        n = self.data.ncon
        g1, g2 = self.data.contact.geom1[:n], self.data.contact.geom2[:n]
        sel = (mask_a[g1] & mask_b[g2]) | (mask_b[g1] & mask_a[g2])
        return g1, g2, sel

    def _touching(self, mask_a: np.ndarray, mask_b: np.ndarray) -> bool:
        return bool(np.any(self._pairs(mask_a, mask_b)[2]))

    def finger_object_contacts(self) -> dict[str, bool]:
        """For each finger (the hand's order): does one of its contact geoms (tip, distal) touch
        the object?"""
        obj = self.index.masks["object"]
        return {f: self._touching(mask, obj) for f, mask in self.index.finger_masks.items()}

    def pad_forces(self) -> np.ndarray:
        """(n_grasp, 3) N: the force each grasping finger's tip geom applies on the object now
        (:attr:`HandSpec.grasp_fingers` order: th, ff, mf for the Allegro), world frame, summed
        over its contacts with the object (``mj_contactForce`` gives geom1's force on geom2 in the
        contact frame, whose rows are the frame's axes in the world)."""
        m, d, hand = self.model, self.data, self.hand
        obj = self.index.masks["object"]
        out = np.zeros((len(hand.grasp_fingers), 3))
        local = np.zeros(6)
        for row, finger in enumerate(hand.grasp_fingers):
            pad = m.geom(hand.tip_geoms[hand.fingers.index(finger)]).id
            for i in range(d.ncon):
                g1, g2 = d.contact.geom1[i], d.contact.geom2[i]
                if not ((g1 == pad and obj[g2]) or (g2 == pad and obj[g1])):
                    continue
                mujoco.mj_contactForce(m, d, i, local)
                world = d.contact.frame[i].reshape(3, 3).T @ local[:3]
                out[row] += world if g1 == pad else -world
        return out

    def hand_object_penetration(self) -> float:
        """Largest penetration depth (m, >= 0) over current hand-object contacts."""
        g1, g2, sel = self._pairs(self.index.masks["hand"], self.index.masks["object"])
        if not np.any(sel):
            return 0.0
        return float(max(0.0, -np.min(self.data.contact.dist[: self.data.ncon][sel])))

    def non_pad_hand_object_contact(self) -> bool:
        """True if any hand geom other than a fingertip pad touches the object."""
        return self._touching(self.index.masks["hand_non_pad"], self.index.masks["object"])

    def hand_touches_scene(self) -> bool:
        """True if any hand geom touches the object or the table."""
        return self._touching(self.index.masks["hand"], self.index.masks["object_or_table"])

    def object_table_contact(self) -> bool:
        """True if the object touches the table."""
        return self._touching(self.index.masks["object"], self.index.masks["table"])


def validate_q(q: np.ndarray, hand: HandSpec | None = None) -> np.ndarray:
    """``q`` as a float64 (nq,) array of ``hand`` (default: the default hand); raises
    InvalidArgumentError naming bad shape or entries."""
    names = resolve_hand(hand).joint_names
    arr = np.asarray(q, dtype=float)
    if arr.shape != (len(names),):
        raise InvalidArgumentError(f"q must have shape ({len(names)},) (joints {names[0]}.."
                                   f"{names[-1]}), got shape {arr.shape}")
    bad = [names[i] for i in np.flatnonzero(~np.isfinite(arr))]
    if bad:
        raise InvalidArgumentError(f"q must be finite; non-finite (NaN/inf) entries: {bad}")
    return arr.copy()


__all__ = ["Contact", "Physics", "validate_q"]
