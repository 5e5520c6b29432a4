"""Independent checks of a DexGraspBench export for the export tests: the forward kinematics of a
DexGraspBench-style hand chain (root pose, then the palm mounted with ``quat="0 1 0 1"``, then our
MJCF's palm-to-pad transforms) and MuJoCo's penetration depths of that hand in our scene."""

from __future__ import annotations

import mujoco
import numpy as np
from conftest import TINY

from dexgrasp_dataset.caches import cached_model
from dexgrasp_env.hand.model import hand_mjspec
from dexgrasp_env.hand.pose import q_wrist_from_palm_pose
from dexgrasp_env.rotations import quat_to_mat
from dexgrasp_env.sim.physics import Physics


class MenagerieChain:
    """FK of a DexGraspBench-style hand: root pose (7,) -> palm at ``quat="0 1 0 1"`` -> our
    MJCF's palm-to-site and palm-to-geom transforms for the finger joints (16,)."""

    def __init__(self) -> None:
        self.model = hand_mjspec("allegro").compile()
        self.data = mujoco.MjData(self.model)
        r = np.zeros(9)
        mujoco.mju_quat2Mat(r, np.array([0.0, 1.0, 0.0, 1.0]) / np.sqrt(2.0))
        self.r_delta = r.reshape(3, 3)
        self.palm = self.model.body("palm").id

    def _frames(self, qpos: np.ndarray):
        self.data.qpos[:] = 0.0
        self.data.qpos[6:] = qpos[7:]
        mujoco.mj_kinematics(self.model, self.data)
        p0, r0 = self.data.xpos[self.palm], self.data.xmat[self.palm].reshape(3, 3)
        r_palm = quat_to_mat(qpos[3:7]) @ self.r_delta
        return lambda x: (np.asarray(x) - p0) @ r0 @ r_palm.T + qpos[:3], r_palm @ r0.T

    def pads(self, qpos: np.ndarray) -> np.ndarray:
        """(4, 3) world pad sites ff, mf, rf, th."""
        to_world, _ = self._frames(qpos)
        return to_world(self.data.site_xpos[[self.model.site(f"{f}_pad").id
                                             for f in ("ff", "mf", "rf", "th")]])

    def capsule_points(self, qpos: np.ndarray, finger: str, n: int = 81):
        """(n, 3) world points along the tip capsule's axis, and its radius (m)."""
        to_world, _ = self._frames(qpos)
        g = self.model.geom(f"{finger}_tip")
        c, axis = self.data.geom_xpos[g.id], self.data.geom_xmat[g.id].reshape(3, 3)[:, 2]
        s = np.linspace(-1.0, 1.0, n)[:, None] * g.size[1]
        return to_world(c + s * axis), float(g.size[0])

    def palm_rotation(self, qpos: np.ndarray) -> np.ndarray:
        return quat_to_mat(qpos[3:7]) @ self.r_delta


def object_frame(points: np.ndarray, pose: np.ndarray) -> np.ndarray:
    """(N, 3) world ``points`` in the object frame of ``pose`` (7,) (position m + quaternion)."""
    return (points - pose[:3]) @ quat_to_mat(pose[3:7])


class SceneCheck:
    """Penetration (m) of our hand (q from a DexGraspBench root pose via the palm mount) into the
    object and the table, by MuJoCo's collision detection in our scene."""

    def __init__(self) -> None:
        self.physics = Physics(cached_model("sugar_box", TINY.mesh_density, "builtin", "default"))
        self.chain = MenagerieChain()

    def depths(self, qpos: np.ndarray, obj_pose: np.ndarray) -> tuple[float, float]:
        m, d, idx = self.physics.model, self.physics.data, self.physics.index
        hand, obj, table = idx.masks["hand"], idx.masks["object"], idx.masks["table"]
        r_palm = self.chain.palm_rotation(qpos)
        d.qpos[idx.hand_qpos] = np.r_[q_wrist_from_palm_pose(qpos[:3], r_palm), qpos[7:]]
        d.qpos[idx.object_qpos] = obj_pose
        mujoco.mj_kinematics(m, d)
        mujoco.mj_collision(m, d)
        c = d.contact[:d.ncon]
        ho = (hand[c.geom1] & obj[c.geom2]) | (obj[c.geom1] & hand[c.geom2])
        ht = (hand[c.geom1] & table[c.geom2]) | (table[c.geom1] & hand[c.geom2])
        return float(-c.dist[ho].min(initial=0.0)), float(-c.dist[ht].min(initial=0.0))
