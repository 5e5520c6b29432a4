"""Name -> id lookups of a dexgrasp scene, resolved once per model (used by :class:`Physics`).

The names come from the scene's :class:`~dexgrasp_env.hand.HandSpec`: the one given, else the
hand the model names in its custom text :data:`HAND_TAG` (written by the scene builder), else the
default hand.
"""

from __future__ import annotations

import mujoco
import numpy as np

from dexgrasp_env.errors import unknown_name
from dexgrasp_env.hand import HandSpec, resolve_hand

HAND_TAG = "dexgrasp_hand"
"""Name of the custom text element in which a scene model names its hand."""
OBJECT_BODY = "object"
TABLE_GEOM = "table"


def model_hand(model: mujoco.MjModel) -> HandSpec:
    """The hand a scene model names (:data:`HAND_TAG`; the default hand when it names none)."""
    i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TEXT, HAND_TAG)
    if i < 0:
        return resolve_hand(None)
    start, size = int(model.text_adr[i]), int(model.text_size[i])
    return resolve_hand(bytes(model.text_data[start:start + size]).rstrip(b"\x00").decode())


class SceneIndex:
    """Index arrays (qpos/dof/actuator/site ids) and boolean geom masks (ngeom,) of a scene.

    Attributes:
        hand: the scene's hand. hand_joints, hand_qpos, hand_dof, hand_act: (nq,) ids in ``q``
            order. pad_sites: (n_fingers,) site ids in the hand's finger order.
    """

    def __init__(self, model: mujoco.MjModel, hand: HandSpec | None = None) -> None:
        self.model = model
        self.hand = hand if hand is not None else model_hand(model)
        joints = [_id(model, mujoco.mjtObj.mjOBJ_JOINT, n) for n in self.hand.joint_names]
        self.hand_joints = np.array(joints)
        self.hand_qpos = model.jnt_qposadr[joints].copy()
        self.hand_dof = model.jnt_dofadr[joints].copy()
        self.hand_act = np.array([_actuator_of(model, j) for j in joints])
        self.pad_sites = np.array([_id(model, mujoco.mjtObj.mjOBJ_SITE, s) for s in self.hand.pad_sites])
        self.object_body = _id(model, mujoco.mjtObj.mjOBJ_BODY, OBJECT_BODY)
        free = model.body_jntadr[self.object_body]
        self.object_qpos = np.arange(model.jnt_qposadr[free], model.jnt_qposadr[free] + 7)
        self.object_dof = np.arange(model.jnt_dofadr[free], model.jnt_dofadr[free] + 6)
        self.table_geom = _id(model, mujoco.mjtObj.mjOBJ_GEOM, TABLE_GEOM)
        self.masks = self._group_masks()
        self.finger_masks = {f: self._finger_mask(g) for f, g in zip(self.hand.fingers, self.hand.contact_geoms)}

    def _subtree_geoms(self, root: int) -> np.ndarray:
        m = self.model
        in_tree = np.zeros(m.nbody, bool)
        for b in range(m.nbody):  # bodies are ordered parents first
            in_tree[b] = b == root or (b > 0 and in_tree[m.body_parentid[b]])
        return in_tree[m.geom_bodyid]

    def _group_masks(self) -> dict[str, np.ndarray]:
        m = self.model
        collides = (m.geom_contype != 0) | (m.geom_conaffinity != 0)
        hand = self._subtree_geoms(_id(m, mujoco.mjtObj.mjOBJ_BODY, self.hand.root_body)) & collides
        pads = np.zeros(m.ngeom, bool)
        pads[[_id(m, mujoco.mjtObj.mjOBJ_GEOM, g) for g in self.hand.tip_geoms]] = True
        obj = (m.geom_bodyid == self.object_body) & collides
        table = np.zeros(m.ngeom, bool)
        table[self.table_geom] = True
        return {"hand": hand, "pads": pads, "hand_non_pad": hand & ~pads, "object": obj,
                "table": table, "object_or_table": obj | table}

    def _finger_mask(self, geoms: tuple[str, ...]) -> np.ndarray:
        mask = np.zeros(self.model.ngeom, bool)
        for name in geoms:
            mask[_id(self.model, mujoco.mjtObj.mjOBJ_GEOM, name)] = True
        return mask

    def geom_mask(self, name: str) -> np.ndarray:
        """Boolean mask (ngeom,) of a group (hand, object, table, pads) or of a body's geoms."""
        if name in self.masks:
            return self.masks[name]
        body = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, name)
        if body < 0:
            bodies = [self.model.body(i).name for i in range(self.model.nbody)]
            raise unknown_name("geom group or body", name, [*self.masks, *bodies])
        return self.model.geom_bodyid == body


def _id(model: mujoco.MjModel, kind: mujoco.mjtObj, name: str) -> int:
    idx = mujoco.mj_name2id(model, kind, name)
    if idx < 0:
        raise unknown_name(f"{kind.name[6:].lower()} in the scene", name, _names(model, kind))
    return idx


def _names(model: mujoco.MjModel, kind: mujoco.mjtObj) -> list[str]:
    count = {mujoco.mjtObj.mjOBJ_JOINT: model.njnt, mujoco.mjtObj.mjOBJ_SITE: model.nsite,
             mujoco.mjtObj.mjOBJ_BODY: model.nbody, mujoco.mjtObj.mjOBJ_GEOM: model.ngeom}[kind]
    return [mujoco.mj_id2name(model, kind, i) or "" for i in range(count)]


def _actuator_of(model: mujoco.MjModel, joint: int) -> int:
    hits = np.flatnonzero((model.actuator_trnid[:, 0] == joint)
                          & (model.actuator_trntype == mujoco.mjtTrn.mjTRN_JOINT))
    if hits.size != 1:
        raise unknown_name("actuator for joint", model.joint(joint).name, [])
    return int(hits[0])


__all__ = ["HAND_TAG", "SceneIndex", "model_hand"]
