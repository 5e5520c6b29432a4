"""The three hand poses of a DexGraspBench grasp file, from one dataset record.

DexGraspBench's hand vector ``qpos`` (23,) is the pose of the ROOT frame of its ``right_hand.xml``
(position m + quaternion w, x, y, z, world frame) followed by the 16 finger joints ffj0..thj3 (rad).
That model mounts the palm body in its root at position 0 with ``quat="0 1 0 1"``, i.e. the palm
frame is ``R_root @ R_DELTA``; our palm frame (:mod:`dexgrasp_env.hand.pose`) is that palm body's
frame, so ``R_root = R_palm R_DELTA^T`` with the same position.

Its evaluator reads the three poses as:
- ``grasp_qpos``: the CONTACT pose (contact metrics count pad contacts within 2-5 mm there): our
  ``q`` puts the pad sites 3.2-6.8 mm inside the surface and the pad capsules deeper, so the three
  grasping pads are moved out to the surface (:func:`surface_contact_q`);
- ``squeeze_qpos``: the position target the fingers finally servo to, inside the object:
  ``grasp + J^T f / kp`` (:func:`squeeze_q`);
- ``pregrasp_qpos``: the start; a hand-object contact deeper than 1 cm there fails the grasp
  (:func:`pregrasp_q`).
All functions take and return our ``q`` (22,); :func:`root_qpos` converts one to ``qpos`` (23,).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import torch

from dexgrasp_env.hand.approach import palm_normal, pregrasp_configuration
from dexgrasp_env.hand.layout import GRASP_FINGER_INDEX, GRASP_FINGERS
from dexgrasp_env.hand.pose import palm_pose_from_q
from dexgrasp_env.rotations import mat_to_quat, quat_to_mat
from dexgrasp_env.sim.physics import Physics
from dexgrasp_env.sim.presets import preset_finger_kp

R_DELTA = np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])
"""Palm body frame in DexGraspBench's hand root frame (``quat="0 1 0 1"``)."""
FINGER_KP = float(preset_finger_kp("dexgraspbench"))
"""DexGraspBench's Allegro finger servo gain (N m / rad), as its physics preset mirrors it."""
PREGRASP_BACKOFFS = (0.04, 0.06, 0.08)
"""Wrist back-off distances (m) tried for the pre-grasp, in order."""
PREGRASP_PRESHAPES = (0.15, 0.3, 0.6, 1.0)
"""Finger opening fractions (1 = fully open) tried for the pre-grasp, in order: opened only as
far as needed. On 120 records at 4 N, DexGraspBench's fc passed 93 with this order, 86 starting
at 0.3, 56 starting fully open (tabletop 101 / 101 / 100): fingers that close a long way reach
the free object one after another and push it away."""


def root_qpos(q: np.ndarray) -> np.ndarray:
    """DexGraspBench ``qpos`` (23,): the root frame pose (position m, quaternion w, x, y, z) that
    puts its palm body where our palm frame is at ``q`` (22,), then the 16 finger joints (rad)."""
    q = np.asarray(q, float)
    pos, quat = palm_pose_from_q(q)
    return np.concatenate([pos, mat_to_quat(quat_to_mat(quat) @ R_DELTA.T), q[6:]])


class HandObjectScene:
    """Our compiled scene (hand + table + object at its record pose), for geometry queries of a
    hand configuration ``q`` (22,): pad-capsule signed distances and penetration depths (m)."""

    def __init__(self, model: mujoco.MjModel, object_pose: np.ndarray) -> None:
        self.physics = Physics(model)
        self.model, self.data = model, self.physics.data
        idx = self.physics.index
        pose = np.asarray(object_pose, float)
        self.data.qpos[idx.object_qpos] = np.r_[pose[:3], pose[3:7] / np.linalg.norm(pose[3:7])]
        self.pads = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"{f}_tip")
                     for f in GRASP_FINGERS]
        self.object_geoms = np.flatnonzero(idx.masks["object"])
        self.hand, self.obj, self.table = idx.masks["hand"], idx.masks["object"], idx.masks["table"]

    def _pose(self, q: np.ndarray) -> None:
        self.data.qpos[self.physics.index.hand_qpos] = q
        mujoco.mj_kinematics(self.model, self.data)

    def pad_gaps(self, q: np.ndarray, distmax: float = 0.05) -> np.ndarray:
        """(3,) signed distance (m, negative = penetration) between each grasping pad capsule
        (thumb, index, middle) and the object's convex parts at ``q``, by ``mj_geomDistance``."""
        self._pose(q)
        return np.array([min(mujoco.mj_geomDistance(self.model, self.data, g, o, distmax, None)
                             for o in self.object_geoms) for g in self.pads])

    def penetration(self, q: np.ndarray) -> tuple[float, float]:
        """Deepest hand-object and hand-table penetration (m, >= 0) at ``q`` (MuJoCo collision
        with the model's margins; only pairs at negative distance count)."""
        self._pose(q)
        mujoco.mj_collision(self.model, self.data)
        n = self.data.ncon
        g1, g2 = self.data.contact.geom1[:n], self.data.contact.geom2[:n]
        depth = np.maximum(-self.data.contact.dist[:n], 0.0)
        ho = (self.hand[g1] & self.obj[g2]) | (self.obj[g1] & self.hand[g2])
        ht = (self.hand[g1] & self.table[g2]) | (self.table[g1] & self.hand[g2])
        return (float(depth[ho].max(initial=0.0)), float(depth[ht].max(initial=0.0)))


def surface_contact_q(kin, scene: HandObjectScene, q: np.ndarray, normals: np.ndarray, *,
                      gap: float = 0.0, tol: float = 2e-4, rounds: int = 5
                      ) -> tuple[np.ndarray, np.ndarray]:
    """``q`` (22,) with the thumb, index and middle pad capsules moved until each just touches the
    object: finger-only IK (wrist fixed, joint limits kept) of each pad site along its outward
    contact normal ``normals`` (3, 3) by the capsule's gap error, repeated up to ``rounds`` times
    until every capsule's signed distance is within ``tol`` (m) of ``gap`` (m).
    Returns the new ``q`` and the residual capsule gaps (3,) (m)."""
    q = np.asarray(q, float).copy()
    n = np.asarray(normals, float) / np.linalg.norm(normals, axis=1, keepdims=True)
    gaps = scene.pad_gaps(q)
    for _ in range(rounds):
        if np.all(np.abs(gaps - gap) <= tol):
            break
        qt = torch.as_tensor(q[None], dtype=kin.dtype)
        pads = kin.fingertips(qt)[0, list(GRASP_FINGER_INDEX)].detach().numpy()
        targets = pads + (gap - gaps)[:, None] * n
        q = kin.solve_ik(torch.as_tensor(targets[None], dtype=kin.dtype), GRASP_FINGERS, qt,
                         max_iters=50, tol=5e-5, fixed_wrist=True).q[0].detach().numpy()
        gaps = scene.pad_gaps(q)
    return q, gaps


def scaled_forces(forces: np.ndarray, normals: np.ndarray, mean_normal_force: float) -> np.ndarray:
    """The record's contact forces (3, 3) (N, applied by the hand on the object, world frame)
    scaled by one factor so that their mean normal component ``-f_i . n_i`` is
    ``mean_normal_force`` (N); the direction of each force and their balance are kept."""
    f, n = np.asarray(forces, float), np.asarray(normals, float)
    n = n / np.linalg.norm(n, axis=1, keepdims=True)
    mean = float(np.mean(-np.sum(f * n, axis=1)))
    return f * (mean_normal_force / mean) if mean > 0 else f


def squeeze_q(kin, q: np.ndarray, forces: np.ndarray, lower: np.ndarray, upper: np.ndarray,
              kp: float = FINGER_KP) -> tuple[np.ndarray, int]:
    """The squeeze target ``q + J^T f / kp`` (22,), fingers only, clipped at the joint limits:
    ``J`` the pad-site Jacobians (3, 3, 22) of thumb, index, middle at ``q``, ``f`` (3, 3) the
    forces (N) the hand applies on the object, ``kp`` the finger servo gain (N m / rad), so a
    position servo at that target pushes with ``f`` while the pads rest at ``q``.
    Returns the target and the number of finger joints clipped."""
    q = np.asarray(q, float)
    jac = kin.fingertip_jacobians(torch.as_tensor(q[None], dtype=kin.dtype))[0]
    jac = jac[list(GRASP_FINGER_INDEX)].detach().numpy()  # (3, 3, 22)
    tau = np.einsum("kij,ki->j", jac, np.asarray(forces, float))  # (22,) N m
    out = q.copy()
    out[6:] = q[6:] + tau[6:] / kp
    clipped = np.clip(out, lower, upper)
    return clipped, int(np.sum(np.abs(clipped[6:] - out[6:]) > 1e-12))


def backoff_directions(q: np.ndarray, normals: np.ndarray) -> list[np.ndarray]:
    """Unit directions (3,) to back the wrist off along, in order of preference: the mean outward
    contact normal (away from the object; skipped when the normals nearly cancel), the palm's
    back side (away from the object), straight up. Downward components are dropped (the table)."""
    n = np.asarray(normals, float)
    mean = np.mean(n / np.linalg.norm(n, axis=1, keepdims=True), axis=0)
    cands = [mean] if np.linalg.norm(mean) > 0.2 else []
    cands += [-palm_normal(q), np.array([0.0, 0.0, 1.0])]
    out = []
    for d in cands:
        d = np.array(d, float)
        d[2] = max(d[2], 0.0)
        if np.linalg.norm(d) > 1e-6:
            out.append(d / np.linalg.norm(d))
    return out


def approach_depth(scene: HandObjectScene, pre: np.ndarray, q: np.ndarray, steps: int = 20
                   ) -> tuple[float, float]:
    """Deepest hand-object and hand-table penetration (m) along the straight joint-space path
    from ``pre`` to ``q`` (22,), end excluded (where the pads touch): DexGraspBench moves the root
    pose and the finger targets together, linearly, and with a pure wrist translation between the
    two that is this path. ``steps`` + 1 samples from ``pre``."""
    obj = table = 0.0
    for s in np.arange(steps) / steps:
        o, t = scene.penetration(pre + s * (np.asarray(q, float) - pre))
        obj, table = max(obj, o), max(table, t)
    return obj, table


@dataclass(frozen=True)
class Pregrasp:
    """A chosen pre-grasp: ``q`` (22,), its back-off direction (3,) and distance (m), finger
    opening fraction, and the deepest hand-object / hand-table penetration (m) in our scene along
    the straight path from it to the grasp (:func:`approach_depth`)."""

    q: np.ndarray
    direction: np.ndarray
    backoff: float
    preshape: float
    object_depth: float
    table_depth: float


def pregrasp_q(scene: HandObjectScene, q: np.ndarray, normals: np.ndarray,
               lower: np.ndarray, upper: np.ndarray, clearance: float = 0.0) -> Pregrasp:
    """The first pre-grasp of ``q`` (22,) whose straight path to ``q`` stays clear of object and
    table (penetration <= ``clearance`` m): fingers opened by each of
    :data:`PREGRASP_PRESHAPES`, the wrist backed off by each of :data:`PREGRASP_BACKOFFS` along
    each of :func:`backoff_directions`; if none is clear, the one with the smallest penetration."""
    best: Pregrasp | None = None
    for preshape in PREGRASP_PRESHAPES:
        for backoff in PREGRASP_BACKOFFS:
            for d in backoff_directions(q, normals):
                pre = np.clip(pregrasp_configuration(q, backoff, preshape, -d), lower, upper)
                obj, table = approach_depth(scene, pre, q)
                cand = Pregrasp(pre, d, backoff, preshape, obj, table)
                if max(obj, table) <= clearance:
                    return cand
                if best is None or max(obj, table) < max(best.object_depth, best.table_depth):
                    best = cand
    assert best is not None
    return best


__all__ = ["FINGER_KP", "HandObjectScene", "approach_depth", "PREGRASP_BACKOFFS", "PREGRASP_PRESHAPES", "Pregrasp",
           "R_DELTA", "backoff_directions", "pregrasp_q", "root_qpos", "scaled_forces",
           "squeeze_q", "surface_contact_q"]
