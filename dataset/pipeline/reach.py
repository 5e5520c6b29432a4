"""Reachability of finger assignments before the IK: a table of the hand's own pad triangles.

The hand's fingers are sampled ``samples`` times uniformly inside their joint limits (wrist at the
origin, seeded); each sample gives the thumb, index and middle pad positions and the pads' outward
normals. A grasp (pad targets ``T`` (3, 3), outward contact normals ``n`` (3, 3)) and a sample
(pads ``P``, object normals ``-u`` facing the pads) are compared by a descriptor that does not
change under a rigid motion of the whole hand: the three side lengths of the triangle (in units of
``1 / length_weight`` m) and the three normals in the triangle's own frame (origin at the thumb,
x towards the index pad, z normal to the triangle; units of ``1 / normal_weight``). The distance of
an assignment to its nearest table entry (Euclidean in the descriptor, ``eps``-approximate k-d tree
query) says how far the hand must deviate from anything it can do with its wrist free.

This is an empirical rule, not a necessary condition: the IK's pad-normal term is soft and the
table is finite, so reachable grasps can lie far from every entry. How the pruning distance was
chosen: docs/dataset.md, "How the pipeline's constants were chosen".
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import torch
from scipy.spatial import cKDTree

from dexgrasp_dataset.caches import cached_kinematics
from dexgrasp_env.kinematics import HandKinematics
from dexgrasp_env.kinematics.seed import mid_range_q

LENGTH_WEIGHT = 100.0  # descriptor units per m of side length (1 unit = 1 cm)
NORMAL_WEIGHT = 3.0  # descriptor units per unit of normal-vector difference (1 unit ~ 19 deg)
QUERY_EPS = 1.0  # relative slack of the approximate nearest-neighbour query
_FK_BATCH = 4096


def grasp_descriptor(points: np.ndarray, normals: np.ndarray) -> np.ndarray:
    """Rigid-motion invariant descriptors (B, 12) of (thumb, index, middle) points (B, 3, 3) m and
    their outward unit normals (B, 3, 3): the side lengths |th-ff|, |th-mf|, |ff-mf| times
    ``LENGTH_WEIGHT`` and the normals in the triangle frame times ``NORMAL_WEIGHT``."""
    p, n = np.asarray(points, float), np.asarray(normals, float)
    x = p[:, 1] - p[:, 0]
    x /= np.linalg.norm(x, axis=1, keepdims=True) + 1e-12
    z = np.cross(x, p[:, 2] - p[:, 0])
    z /= np.linalg.norm(z, axis=1, keepdims=True) + 1e-12
    frame = np.stack([x, np.cross(z, x), z], axis=1)  # (B, 3, 3) rows: world -> triangle
    local = np.einsum("bij,bkj->bki", frame, n).reshape(len(p), 9)
    sides = np.stack([np.linalg.norm(p[:, 0] - p[:, 1], axis=1),
                      np.linalg.norm(p[:, 0] - p[:, 2], axis=1),
                      np.linalg.norm(p[:, 1] - p[:, 2], axis=1)], axis=1)
    return np.concatenate([LENGTH_WEIGHT * sides, NORMAL_WEIGHT * local], axis=1)


def sample_pad_triangles(kin: HandKinematics, samples: int,
                         rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Finger configurations (S, 22) (wrist at zero, thumb/index/middle joints uniform in their
    limits, the rest mid-range), their pads (S, 3, 3) m and outward pad normals (S, 3, 3)."""
    lo, hi = kin.lower.numpy(), kin.upper.numpy()
    q = np.tile(mid_range_q(kin).numpy(), (samples, 1))
    q[:, :6] = 0.0
    hand = kin.hand
    for f in hand.grasp_fingers:
        s = hand.finger_slices[f]
        q[:, s] = rng.uniform(lo[s], hi[s], (samples, s.stop - s.start))
    pads, dirs = [], []
    order = list(hand.grasp_finger_index)
    with torch.no_grad():
        for start in range(0, samples, _FK_BATCH):
            qb = torch.as_tensor(q[start:start + _FK_BATCH], dtype=kin.dtype)
            pads.append(kin.fingertips(qb)[:, order].numpy())
            dirs.append(kin.pad_normals(qb)[:, order].numpy())
    return q, np.concatenate(pads), np.concatenate(dirs)


@dataclass
class ReachTable:
    """Nearest-sample distances of grasps to the hand's sampled pad triangles.

    Build with :meth:`build`; :meth:`distance` answers for pad targets and contact normals.
    """

    tree: cKDTree
    samples: int

    @classmethod
    def build(cls, kin: HandKinematics, samples: int, seed: int) -> "ReachTable":
        """Sample ``samples`` finger configurations with ``np.random.default_rng(seed)``."""
        _, pads, dirs = sample_pad_triangles(kin, samples, np.random.default_rng(seed))
        return cls(tree=cKDTree(grasp_descriptor(pads, -dirs)), samples=samples)

    def distance(self, targets: np.ndarray, normals: np.ndarray,
                 upper: float = np.inf) -> np.ndarray:
        """(B,) descriptor distance of pad targets (B, 3, 3) m with outward contact normals
        (B, 3, 3) to the nearest table entry; ``inf`` where it exceeds ``upper``."""
        if len(targets) == 0:
            return np.zeros(0)
        d, _ = self.tree.query(grasp_descriptor(targets, normals), k=1, eps=QUERY_EPS,
                               distance_upper_bound=upper)
        return np.asarray(d, float)


@lru_cache(maxsize=1)
def cached_reach(hand: str, samples: int, seed: int) -> ReachTable:
    """The hand's table, built once per process (a worker reuses it for all its tasks)."""
    return ReachTable.build(cached_kinematics(hand), samples, seed)


__all__ = ["cached_reach", "LENGTH_WEIGHT", "NORMAL_WEIGHT", "QUERY_EPS", "ReachTable", "grasp_descriptor",
           "sample_pad_triangles"]
