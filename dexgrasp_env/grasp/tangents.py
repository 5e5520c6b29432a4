"""Deterministic friction-pyramid tangents.

``friction_tangents(n)`` returns, for each unit normal ``n``, the pair ``(t1, t2)`` with
``t1 = normalize(e - (e . n) n)`` where ``e`` is the world axis least aligned with ``n`` (smallest
``|n_k|``; ties go to the lowest index x < y < z), and ``t2 = n x t1``, so ``(t1, t2, n)`` is a
right-handed orthonormal frame (``t1 x t2 = n``). For axis-aligned normals the tangents are world
axes: ``n = +z`` gives ``t1 = +x, t2 = +y``. The choice is a pure function of ``n`` (no randomness);
it is discontinuous where the least-aligned axis switches, which is why every function of the
package also accepts explicit tangents (e.g. tangents fixed to the object, which makes labels
independent of the object's rest pose).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from dexgrasp_env.grasp.validate import check_normals, check_tangents
from dexgrasp_env.validation import as_array


def friction_tangents(normals: ArrayLike) -> np.ndarray:
    """Orthonormal tangent pairs for unit normals.

    Args:
        normals: (..., 3) outward unit surface normals (any frame).

    Returns:
        (..., 2, 3) array: ``[..., 0, :] = t1``, ``[..., 1, :] = t2`` with ``t1 x t2 = n``.
    """
    n = check_normals("normals", as_array("normals", normals, (3,)))
    axis = np.argmin(np.abs(n), axis=-1)  # first index among ties
    e = _AXES[axis]
    t1 = e - np.take_along_axis(n, axis[..., None], axis=-1) * n  # e - (e . n) n
    t1 /= np.sqrt(np.add.reduce(t1 * t1, axis=-1, keepdims=True))
    out = np.empty(n.shape[:-1] + (2, 3))
    out[..., 0, :] = t1
    _cross(n, t1, out[..., 1, :])
    return out


_AXES = np.eye(3)


def _cross(a: np.ndarray, b: np.ndarray, out: np.ndarray) -> None:
    """``np.cross(a, b)`` of (..., 3) arrays into ``out``, component by component (the same
    products and differences, without ``np.cross``'s per-call overhead: the load QP calls this
    thousands of times per plan)."""
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def resolve_tangents(normals: np.ndarray, tangents: ArrayLike | None) -> np.ndarray:
    """Validated explicit ``tangents`` (..., 2, 3), or :func:`friction_tangents` of ``normals``."""
    if tangents is None:
        return friction_tangents(normals)
    return check_tangents(tangents, normals)
