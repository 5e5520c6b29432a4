"""The hand's collision geometry as spheres fixed to its bodies, read from the MuJoCo hand model.

Every collision geom of the hand (``contype`` or ``conaffinity`` set) becomes spheres:

* a box with half-sizes ``h`` and smallest half-size ``r`` becomes spheres of radius ``r`` centred
  on a grid of its mid-plane spanning ``|y| <= h_y - r, |z| <= h_z - r`` (the two larger axes),
  spacing at most ``r / 2``: the union is the box with every edge rounded by radius ``r``. Its
  faces are nearly exact (between sphere centres the thin faces dip by at most 0.07 r: 0.7 mm on
  the finger links, 1.3 mm on the palm); near an edge it misses up to ``(sqrt(2) - 1) r`` (4 mm on
  the finger links, 8 mm on the palm), which the refinement's ``clearance`` margin (1 mm) partly
  covers and the certificate's exact MuJoCo test checks.
* a capsule of radius ``r`` becomes spheres of radius ``r`` along its segment, spacing <= r / 2.

Sphere centres move with their bodies; their positions and Jacobians come from one FK pass of
:class:`dexgrasp_env.kinematics.HandKinematics` (the chain is built from the same MJCF, so body
frames agree with MuJoCo's).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from dexgrasp_env.errors import AssetError
from dexgrasp_env.kinematics import HandKinematics
from dexgrasp_env.kinematics.tree import FrameTree

SPACING = 0.5  # sphere spacing as a fraction of the sphere radius


@dataclass(frozen=True)
class HandSpheres:
    """K spheres fixed to hand bodies.

    Attributes:
        frames: (K,) int, FrameTree index of each sphere's body. local: (K, 3) centres in the
            body frames (m). radius: (K,) radii (m).
        geom: (K,) name of the MuJoCo geom each sphere approximates.
        pad: (K,) bool, the sphere belongs to a grasping pad's tip capsule (allowed into the
            object down to the pad band's d_min; every other sphere must stay clear of it).
    """

    frames: np.ndarray
    local: np.ndarray
    radius: np.ndarray
    geom: tuple[str, ...]
    pad: np.ndarray

    def subset(self, keep: np.ndarray) -> HandSpheres:
        """The spheres where ``keep`` (K,) bool is true."""
        idx = np.flatnonzero(keep)
        return HandSpheres(self.frames[idx], self.local[idx], self.radius[idx],
                           tuple(self.geom[i] for i in idx), self.pad[idx])

    def centres(self, world: np.ndarray) -> np.ndarray:
        """World centres (B, K, 3), m, from ``FrameTree.forward``'s transforms (F, B, 4, 4)."""
        t = world[self.frames]  # (K, B, 4, 4)
        return np.einsum("kbij,kj->bki", t[..., :3, :3], self.local) + t[..., :3, 3].transpose(1, 0, 2)


def point_jacobians(tree: FrameTree, world: np.ndarray, frames: np.ndarray, points: np.ndarray
                    ) -> np.ndarray:
    """d(world points fixed to ``frames`` (k,)) / d q: (B, k, 3, nq), numpy.

    ``world`` (F, B, 4, 4) from ``tree.forward``, ``points`` (B, k, 3) m. Column j is
    ``a_j x (p - o_j)`` for a hinge and ``a_j`` for a slide (a_j, o_j the world axis and origin of
    joint j), zero where joint j does not move the frame (as ``FrameTree.point_jacobian``, which
    costs 10x more in torch for a few hundred points).
    """
    tj = world[tree.joint_frame.numpy()]  # (nq, B, 4, 4)
    a = np.einsum("nbij,nj->bni", tj[..., :3, :3], tree.axis.numpy())  # (B, nq, 3)
    o = tj[..., :3, 3].transpose(1, 0, 2)  # (B, nq, 3)
    lever = points[:, :, None, :] - o[:, None]  # (B, k, nq, 3)
    a = np.broadcast_to(a[:, None], lever.shape)
    col = np.where(tree.hinge.numpy()[:, None], np.cross(a, lever), a)
    return (col * tree.ancestors.numpy()[frames][None, :, :, None]).transpose(0, 1, 3, 2)


def cross_pairs(spheres: HandSpheres) -> np.ndarray:
    """(P, 2) index pairs i < j of spheres on different chains (palm, ff, mf, rf, th: the geom
    name's prefix), without the palm-finger base pairs, which are parent and child (MuJoCo does
    not collide those either): the self-collision pairs."""
    chain = np.array([g.split("_")[0] for g in spheres.geom])
    base = np.array([g.endswith("_base") for g in spheres.geom])
    i, j = np.triu_indices(len(chain), k=1)
    palm_base = ((chain[i] == "palm") & base[j]) | ((chain[j] == "palm") & base[i])
    keep = (chain[i] != chain[j]) & ~palm_base
    return np.stack([i[keep], j[keep]], axis=1)


def box_centres(half: np.ndarray) -> tuple[np.ndarray, float]:
    """Sphere centres (n, 3) in the box frame and their radius for box half-sizes (3,) (m)."""
    thin = int(np.argmin(half))
    r = float(half[thin])
    axes = []
    for a in range(3):
        extent = 0.0 if a == thin else max(float(half[a]) - r, 0.0)
        n = 1 if extent == 0.0 else math.ceil(2.0 * extent / (SPACING * r)) + 1
        axes.append(np.linspace(-extent, extent, n))
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    return grid, r


def capsule_centres(radius: float, half_length: float) -> np.ndarray:
    """Sphere centres (n, 3) along a capsule's local z segment (m)."""
    n = math.ceil(2.0 * half_length / (SPACING * radius)) + 1
    return np.stack([np.zeros(n), np.zeros(n), np.linspace(-half_length, half_length, n)], axis=1)


def hand_spheres(kinematics: HandKinematics, fingers: Sequence[str] | None = None) -> HandSpheres:
    """Spheres of every collision geom of ``kinematics``'s hand model; the tip capsules of
    ``fingers`` (default: the hand's grasping fingers) are marked ``pad``."""
    hand = kinematics.hand
    model = hand.mjspec().compile()
    fingers = hand.grasp_fingers if fingers is None else fingers
    pad_geoms = {hand.tip_geoms[hand.fingers.index(f)] for f in fingers}
    frames, local, radius, names, pad = [], [], [], [], []
    for g in range(model.ngeom):
        if not (model.geom_contype[g] or model.geom_conaffinity[g]):
            continue
        kind, size = model.geom_type[g], np.asarray(model.geom_size[g], dtype=np.float64)
        if kind == mujoco.mjtGeom.mjGEOM_BOX:
            pts, r = box_centres(size)
        elif kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
            pts, r = capsule_centres(float(size[0]), float(size[1])), float(size[0])
        elif kind == mujoco.mjtGeom.mjGEOM_SPHERE:
            pts, r = np.zeros((1, 3)), float(size[0])
        else:
            raise AssetError(f"hand geom {model.geom(g).name!r} has MuJoCo type {kind}; "
                                      "only boxes, capsules and spheres are approximated")
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, model.geom_quat[g])
        body_pts = pts @ rot.reshape(3, 3).T + model.geom_pos[g]
        name = model.geom(g).name
        frames += [kinematics.tree.index(model.body(model.geom_bodyid[g]).name)] * len(pts)
        local.append(body_pts)
        radius += [r] * len(pts)
        names += [name] * len(pts)
        pad += [name in pad_geoms] * len(pts)
    return HandSpheres(
        frames=np.asarray(frames, dtype=np.int64), local=np.concatenate(local),
        radius=np.asarray(radius), geom=tuple(names), pad=np.asarray(pad, dtype=bool))


__all__ = ["HandSpheres", "box_centres", "capsule_centres", "cross_pairs", "hand_spheres", "point_jacobians"]
