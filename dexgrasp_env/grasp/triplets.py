"""All wrench-feasible contact triplets of a point set (the exhaustive dataset filter)."""

from __future__ import annotations

import numba
import numpy as np
from numpy.typing import ArrayLike

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.grasp.exact_kernel import decide_pairs
from dexgrasp_env.grasp.exact_kernel import FEASIBLE, UNDECIDED
from dexgrasp_env.grasp.lp import lp_feasible
from dexgrasp_env.grasp.tangents import resolve_tangents
from dexgrasp_env.grasp.validate import as_array, check_mu, check_normals

CHUNK_TRIPLETS = 1 << 22
"""Triplets labelled per compiled call (one int8 each: bounded memory for any N)."""


def _pair_chunks(n: int, budget: int):
    """Yield (pairs (P,2) int64, offsets (P,) int64) blocks of pairs i<j with <= budget triplets."""
    i, j = np.triu_indices(n, k=1)
    work = (n - 1 - j).astype(np.int64)
    start = 0
    while start < len(i):
        stop = start + max(1, int(np.searchsorted(np.cumsum(work[start:]), budget, "right")))
        offsets = np.concatenate([[0], np.cumsum(work[start:stop - 1])])
        yield np.stack([i[start:stop], j[start:stop]], 1).astype(np.int64), offsets, work[start:stop]
        start = stop


def feasible_triplets(points: ArrayLike, normals: ArrayLike, mu: float,
                      tangents: ArrayLike | None = None) -> np.ndarray:
    """Index triplets ``(i < j < k)`` of all wrench-feasible contact triples, lexicographic order.

    The same exact test as :func:`is_wrench_feasible` (numba, parallel over point pairs; cheap
    pruning first: a contact whose pyramid does not reach the contact plane ends the test).

    Args:
        points: (N, 3) candidate contact points, m.
        normals: (N, 3) outward unit normals.
        mu: friction coefficient > 0.
        tangents: (N, 2, 3) orthonormal tangents; default :func:`friction_tangents`.

    Returns:
        (M, 3) int64 array of feasible triplets.
    """
    p = as_array("points", points, (3,), lead=1)
    n = check_normals("normals", as_array("normals", normals, (3,), lead=1))
    if n.shape != p.shape:
        raise InvalidArgumentError(f"normals must have the shape of points {p.shape}, got {n.shape}")
    t = np.ascontiguousarray(resolve_tangents(n, tangents))
    mu = check_mu(mu)
    found = [np.zeros((0, 3), dtype=np.int64)]
    for pairs, offsets, work in _pair_chunks(len(p), CHUNK_TRIPLETS):
        lab = decide_pairs(p, n, t, mu, pairs, offsets, np.empty(int(work.sum()), np.int8))
        _resolve_undecided(lab, p, n, t, mu, pairs, offsets, work)
        hit = np.flatnonzero(lab == FEASIBLE)
        row = np.searchsorted(offsets, hit, side="right") - 1
        k = pairs[row, 1] + 1 + hit - offsets[row]
        found.append(np.stack([pairs[row, 0], pairs[row, 1], k], 1))
    return np.concatenate(found).astype(np.int64)


def _resolve_undecided(lab, p, n, t, mu, pairs, offsets, work) -> None:
    """Replace UNDECIDED labels (collinear / rank-deficient triplets) by the exact LP's answer."""
    for flat in np.flatnonzero(lab == UNDECIDED):
        row = int(np.searchsorted(offsets, flat, side="right") - 1)
        idx = [pairs[row, 0], pairs[row, 1], pairs[row, 1] + 1 + flat - offsets[row]]
        lab[flat] = FEASIBLE if lp_feasible(p[idx], n[idx], t[idx], mu)[0] else 0


def compiled_threads() -> int:
    """Threads numba uses for the parallel loops (both cores on this machine)."""
    return int(numba.get_num_threads())
