"""Candidate finger placements: the exhaustive wrench-closure filter, the 3! finger assignments,
cheap necessary-condition pruning, and a seeded processing order.

Pruning, cheap tests before the IK:
- thumb within ``max_thumb_reach`` of both fingers and index-middle gap at most
  ``max_finger_gap``: the largest pad distances over the joint ranges (a necessary condition,
  checked against random joint samples in the tests);
- every contact higher than ``min_contact_height`` above the table (necessary: a pad capsule of
  radius 12 mm with its site 5 mm inside the object would otherwise enter the table);
- index and middle pads at least ``min_finger_gap`` apart: a rule, not a necessity (two pad
  sites on non-overlapping capsules may come closer); with it off, the 600 verified records of a
  measurement (sugar box and soup can, 2 poses each, 150 per pose) had gaps of 24 mm or more.
The thresholds are :class:`~dexgrasp_dataset.config.GenerateConfig` fields (so they are recorded
in ``meta/info.json``). A further rule, "the thumb opposes the fingers" (``n_th . (n_ff + n_mf) <= 0``), would cut 16%
of the soup can's candidates but also 2 of its 300 verified records, so it is not used.
"""

from __future__ import annotations

import itertools

import numpy as np

from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_env.grasp.triplets import feasible_triplets

PERMUTATIONS = np.array(list(itertools.permutations(range(3))), dtype=np.int64)  # (6, 3)


def assignments(triplets: np.ndarray) -> np.ndarray:
    """All 3! (thumb, index, middle) orders (6M, 3) of point triplets (M, 3)."""
    return triplets[:, PERMUTATIONS].reshape(-1, 3)


def prune_mask(points: np.ndarray, asg: np.ndarray, cfg: GenerateConfig) -> np.ndarray:
    """(A,) True where assignment ``asg`` (A, 3) passes the necessary conditions above."""
    p = points[asg]  # (A, 3, 3)
    gap = np.linalg.norm(p[:, 1] - p[:, 2], axis=1)
    ok = (gap >= cfg.min_finger_gap) & (gap <= cfg.max_finger_gap)
    ok &= np.linalg.norm(p[:, 0] - p[:, 1], axis=1) <= cfg.max_thumb_reach
    ok &= np.linalg.norm(p[:, 0] - p[:, 2], axis=1) <= cfg.max_thumb_reach
    return ok & (p[:, :, 2].min(1) > cfg.min_contact_height)


def filter_mu(cfg: GenerateConfig) -> float:
    """The friction coefficient of the exhaustive filter: the run's ``mu``, or the certificate's
    (smaller) pyramid coefficient when records must be certified. The certificate tests the pads'
    real contacts, which lie within millimetres of the planned ones, at that mu; filtering the
    planned contacts with it first removed most records the certificate rejects as ``wrench``
    before paying for their IK."""
    return min(cfg.mu, cfg.certificate.pyramid_mu) if cfg.certify else cfg.mu


def candidate_assignments(points: np.ndarray, normals: np.ndarray, tangents: np.ndarray,
                          cfg: GenerateConfig, rng: np.random.Generator) -> tuple[np.ndarray, int]:
    """Pruned assignments (A, 3) in a seeded random order, and the number of feasible triplets.

    Args:
        points, normals: (N, 3) stored point cloud and outward normals, world frame.
        tangents: (N, 2, 3) friction tangents (object-frame tangents rotated into the world).
        cfg: the run's parameters (``mu`` and the pruning thresholds).
        rng: generator for the processing order.
    """
    tri = feasible_triplets(points, normals, filter_mu(cfg), tangents)
    asg = assignments(tri)
    asg = asg[prune_mask(points, asg, cfg)]
    return asg[rng.permutation(len(asg))], len(tri)


__all__ = ["assignments", "candidate_assignments", "filter_mu", "prune_mask"]
