"""All wrench-feasible contact triplets of a point set (the exhaustive dataset filter)."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
from numpy.typing import ArrayLike

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.grasp.exact_kernel import (
    FEASIBLE,
    UNDECIDED,
    emit_rows,
    label_rows,
    soa,
)
from dexgrasp_env.grasp.lp import lp_feasible
from dexgrasp_env.grasp.tangents import resolve_tangents
from dexgrasp_env.grasp.validate import check_mu, check_normals
from dexgrasp_env.validation import as_array

CHUNK_TRIPLETS = 1 << 22
"""Triplets labelled per compiled call (one int8 each: bounded memory for any N)."""


def _row_blocks(n: int, budget: int) -> Iterator[tuple[int, np.ndarray, int]]:
    """Yield (i0, row_start (R,) int64, size): consecutive first indices i0 .. i0 + R - 1 with at
    most ``budget`` triplets (at least one row); row i0 + r's triplets start at row_start[r]."""
    m = np.arange(max(n - 2, 0), dtype=np.int64)
    work = (n - 1 - m) * (n - 2 - m) // 2  # triplets (i, j > i, k > j) of row i
    i0 = 0
    while i0 < n - 2:
        cum = np.cumsum(work[i0:])
        rows = max(1, int(np.searchsorted(cum, budget, "right")))
        yield i0, np.concatenate([[0], cum[:rows - 1]]).astype(np.int64), int(cum[rows - 1])
        i0 += rows


def feasible_triplets(points: ArrayLike, normals: ArrayLike, mu: float,
                      tangents: ArrayLike | None = None) -> np.ndarray:
    """Index triplets ``(i < j < k)`` of all wrench-feasible contact triples, lexicographic order.

    The same exact test as :func:`is_wrench_feasible`, bit for bit (same compiled arithmetic):
    numba, parallel over first indices ``i``, pair constants computed once per ``(i, j)``, and the
    loop over ``k`` branch-free so it runs as SIMD code (see :mod:`exact_kernel`). Labels go to an
    int8 buffer per block of rows with per-row counts, then a second compiled pass writes the
    triplets in order; collinear / rank-deficient triplets (rare) go to the exact LP.

    Args:
        points: (N, 3) candidate contact points, m.
        normals: (N, 3) outward unit normals.
        mu: friction coefficient > 0.
        tangents: (N, 2, 3) orthonormal tangents; default :func:`friction_tangents`.

    Returns:
        (M, 3) int64 array of feasible triplets.
    """
    p = np.ascontiguousarray(as_array("points", points, (3,), lead=1))
    n = np.ascontiguousarray(check_normals("normals", as_array("normals", normals, (3,), lead=1)))
    if n.shape != p.shape:
        raise InvalidArgumentError(f"normals must have the shape of points {p.shape}, got {n.shape}")
    t = np.ascontiguousarray(resolve_tangents(n, tangents))
    mu = check_mu(mu)
    found = [_block(p, n, t, mu, *blk) for blk in _row_blocks(len(p), CHUNK_TRIPLETS)]
    if not found:
        return np.zeros((0, 3), dtype=np.int64)
    return found[0] if len(found) == 1 else np.concatenate(found)


def _block(p, n, t, mu, i0: int, row_start: np.ndarray, size: int) -> np.ndarray:
    """(M, 3) feasible triplets whose first index is in the block's rows."""
    labels = np.empty(size, dtype=np.int8)
    counts = np.zeros((len(row_start), 2), dtype=np.int64)
    label_rows(*soa(p, n, t), mu, i0, row_start, labels, counts)
    if counts[:, 1].any():
        _resolve_undecided(p, n, t, mu, i0, row_start, labels, counts)
    out_start = np.concatenate([[0], np.cumsum(counts[:-1, 0])]).astype(np.int64)
    out = np.empty((int(counts[:, 0].sum()), 3), dtype=np.int64)
    emit_rows(labels, len(p), i0, row_start, FEASIBLE, out_start, out, np.empty(0, np.int64))
    return out


def _resolve_undecided(p, n, t, mu, i0, row_start, labels, counts) -> None:
    """Replace UNDECIDED labels (collinear / rank-deficient triplets) by the exact LP's answer."""
    start = np.concatenate([[0], np.cumsum(counts[:-1, 1])]).astype(np.int64)
    idx = np.empty((int(counts[:, 1].sum()), 3), dtype=np.int64)
    flat = np.empty(len(idx), dtype=np.int64)
    emit_rows(labels, len(p), i0, row_start, UNDECIDED, start, idx, flat)
    for tri, pos in zip(idx, flat):
        ok = lp_feasible(p[tri], n[tri], t[tri], mu)[0]
        labels[pos] = FEASIBLE if ok else 0
        counts[tri[0] - i0, 0] += int(ok)
