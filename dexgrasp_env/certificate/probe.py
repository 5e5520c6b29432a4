"""``SceneProbe``: MuJoCo's own collision geometry of a hand configuration against one object.

The probe compiles the scene the simulator runs (same hand, object collision parts and table) and
answers, for a hand configuration ``q`` (22,) with the object at a given pose, what MuJoCo's
narrow phase sees: each grasping pad geom's deepest penetration into the object, the contact point
and the object's outward normal there, and the smallest distance of every other hand geom to the
object and the table. Hand geoms get a collision margin of ``reach`` m in the probe's own model
copy, so near misses within ``reach`` are reported with their (positive) distance; the model is
never stepped.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from dexgrasp_env.hand import DEFAULT_HAND, HandSpec, resolve_hand
from dexgrasp_env.objects import ObjectAsset
from dexgrasp_env.sim.physics import Physics
from dexgrasp_env.sim.scene import SceneConfig, build_scene


@dataclass(frozen=True)
class PadContact:
    """One grasping pad against the object (world frame).

    Attributes:
        depth: deepest penetration (m, positive inside; negative = the gap to the object when
            it is within the probe's reach, ``-reach`` when farther).
        point: (3,) the contact point (the middle of the penetration), m; NaN without contact.
        normal: (3,) the object's outward unit normal there (MuJoCo's contact normal); NaN
            without contact.
    """

    depth: float
    point: np.ndarray
    normal: np.ndarray


@dataclass(frozen=True)
class ProbeResult:
    """What MuJoCo's collision detection reports for one configuration.

    Attributes:
        pads: per grasping finger (thumb, index, middle), a :class:`PadContact`.
        object_clearance: smallest distance (m) of any non-grasping hand geom to the object.
        table_clearance: smallest distance (m) of any hand geom to the table.
        pad_object_clearance: smallest distance (m) of the grasping pads to the object.
        self_penetration: deepest penetration (m, >= 0) between two hand geoms.
    """

    pads: tuple[PadContact, PadContact, PadContact]
    object_clearance: float
    table_clearance: float
    pad_object_clearance: float
    self_penetration: float


class SceneProbe:
    """Collision queries of hand configurations against ``asset`` (one compiled model per probe).

    Args:
        asset: the object model (its convex collision parts are what MuJoCo collides).
        hand: the hand (a registered name or a spec); reach: the collision margin (m) of the hand
            geoms in the probe.
    """

    def __init__(self, asset: ObjectAsset, hand: str | HandSpec = DEFAULT_HAND, reach: float = 0.01) -> None:
        self.hand = resolve_hand(hand)
        self.model = build_scene(asset, SceneConfig(hand=self.hand))
        self.reach = float(reach)
        self.physics = Physics(self.model, hand=self.hand)
        self.data = self.physics.data
        masks = self.physics.index.masks
        self.model.geom_margin[masks["hand"]] = self.reach
        self._hand, self._obj, self._table = masks["hand"], masks["object"], masks["table"]
        h = self.hand
        pad_ids = [self.model.geom(h.tip_geoms[i]).id for i in h.grasp_finger_index]
        self._pad_ids = np.array(pad_ids)
        self._grasp_pad = np.zeros(self.model.ngeom, bool)
        self._grasp_pad[self._pad_ids] = True
        self._tip_bodies = self.model.geom_bodyid[self._pad_ids]
        self._all_tips = np.array([self.model.geom(g).id for g in h.tip_geoms])

    def set_object_pose(self, pose: np.ndarray) -> None:
        """Place the object: ``pose`` (7,) position (m) + quaternion (w, x, y, z), world."""
        pose = np.asarray(pose, float)
        self.data.qpos[self.physics.index.object_qpos] = np.r_[pose[:3], pose[3:] / np.linalg.norm(pose[3:])]

    def _collide(self, q: np.ndarray) -> int:
        self.data.qpos[self.physics.index.hand_qpos] = q
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_collision(self.model, self.data)
        return int(self.data.ncon)

    def probe(self, q: np.ndarray) -> ProbeResult:
        """Collision geometry of ``q`` (22,) with the object at the pose last set."""
        n = self._collide(np.asarray(q, float))
        con = self.data.contact
        g1, g2, dist = con.geom1[:n], con.geom2[:n], con.dist[:n]
        obj_pair = (self._obj[g1] & self._hand[g2]) | (self._hand[g1] & self._obj[g2])
        hand_geom = np.where(self._hand[g1], g1, g2)
        pads = tuple(self._pad(i, obj_pair, hand_geom, dist) for i in range(3))
        grasp = self._grasp_pad[hand_geom]
        table_pair = (self._table[g1] & self._hand[g2]) | (self._hand[g1] & self._table[g2])
        self_pair = self._hand[g1] & self._hand[g2]
        return ProbeResult(
            pads=pads,  # type: ignore[arg-type]
            object_clearance=_min(dist[obj_pair & ~grasp], self.reach),
            table_clearance=_min(dist[table_pair], self.reach),
            pad_object_clearance=_min(dist[obj_pair & grasp], self.reach),
            self_penetration=max(0.0, -_min(dist[self_pair], 0.0)),
        )

    def _pad(self, i: int, obj_pair: np.ndarray, hand_geom: np.ndarray, dist: np.ndarray) -> PadContact:
        rows = np.flatnonzero(obj_pair & (hand_geom == self._pad_ids[i]))
        if len(rows) == 0:
            nan = np.full(3, np.nan)
            return PadContact(-self.reach, nan, nan)
        k = int(rows[np.argmin(dist[rows])])
        c = self.data.contact[k]
        normal = np.array(c.frame[:3])  # points from geom1 to geom2
        if not self._obj[c.geom1]:
            normal = -normal  # make it point out of the object, towards the pad
        return PadContact(float(-c.dist), np.array(c.pos), normal)

    def pad_jacobians(self, q: np.ndarray, points: np.ndarray) -> np.ndarray:
        """(3, 3, 22) d point / d q of points (3, 3) (m, world) fixed to the grasping fingertips,
        at configuration ``q`` (22,) (hand columns only)."""
        self.data.qpos[self.physics.index.hand_qpos] = np.asarray(q, float)
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_comPos(self.model, self.data)
        jac = np.zeros((3, self.model.nv))
        out = np.empty((3, 3, len(self.physics.index.hand_dof)))
        for i, body in enumerate(self._tip_bodies):
            mujoco.mj_jac(self.model, self.data, jac, None, np.asarray(points[i], float), int(body))
            out[i] = jac[:, self.physics.index.hand_dof]
        return out

    def torque_limits(self) -> np.ndarray:
        """(22,) actuator force limits of the hand joints (N for slides, N m for hinges)."""
        act = self.physics.index.hand_act
        limited = self.model.actuator_forcelimited[act].astype(bool)
        hi = np.where(limited, np.abs(self.model.actuator_forcerange[act]).min(axis=1), np.inf)
        return hi


def _min(values: np.ndarray, default: float) -> float:
    return float(values.min()) if len(values) else float(default)


__all__ = ["PadContact", "ProbeResult", "SceneProbe"]
