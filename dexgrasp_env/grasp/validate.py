"""Argument checks shared by the grasp-mechanics functions.

Every check raises :class:`dexgrasp_env.errors.InvalidArgumentError` naming the argument, the bad
value (or shape) and what was expected. Checks run once at the public entry points, never inside
the compiled loops.
"""

from __future__ import annotations

import numpy as np

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.validation import as_array

NORMAL_UNIT_TOL = 1e-6
"""Maximum allowed deviation of a normal's length from 1 before it is rejected (normals are unit)."""


def check_mu(mu: float) -> float:
    """Return ``mu`` as a float; it must be a finite number > 0 (Coulomb coefficient, unitless)."""
    try:
        value = float(mu)
    except (TypeError, ValueError) as exc:
        raise InvalidArgumentError(f"mu must be a positive finite number, got {mu!r}") from exc
    if not np.isfinite(value) or value <= 0.0:
        raise InvalidArgumentError(f"mu must be a positive finite number, got mu={mu!r}")
    return value


def check_normals(name: str, normals: np.ndarray) -> np.ndarray:
    """Reject zero-length or non-unit normals (outward unit vectors, shape (..., 3))."""
    norms = np.linalg.norm(normals, axis=-1)
    bad = np.abs(norms - 1.0) > NORMAL_UNIT_TOL
    if np.any(bad):
        idx = np.argwhere(bad)[0]
        kind = "zero-length" if norms[tuple(idx)] < 1e-12 else "non-unit"
        raise InvalidArgumentError(
            f"{name} must be unit vectors; {kind} normal {normals[tuple(idx)].tolist()} "
            f"(length {norms[tuple(idx)]:.3g}) at index {tuple(idx.tolist())}"
        )
    return normals


def check_tangents(tangents: object, normals: np.ndarray) -> np.ndarray:
    """Tangents (..., 2, 3) must be unit, mutually orthogonal and orthogonal to their normal."""
    t = as_array("tangents", tangents, (2, 3))
    if t.shape[:-2] != normals.shape[:-1]:
        raise InvalidArgumentError(
            f"tangents must have shape {normals.shape[:-1] + (2, 3)} to match normals, got {t.shape}"
        )
    frame = np.concatenate([t, normals[..., None, :]], axis=-2)  # (..., 3, 3) rows t1, t2, n
    gram = frame @ np.swapaxes(frame, -1, -2)
    err = np.abs(gram - np.eye(3)).max(axis=(-1, -2)) if gram.size else np.zeros(0)
    if np.any(err > NORMAL_UNIT_TOL):
        idx = np.argwhere(err > NORMAL_UNIT_TOL)[0]
        raise InvalidArgumentError(
            "tangents must be orthonormal and orthogonal to the normal; frame at index "
            f"{tuple(idx.tolist())} deviates from orthonormal by {err[tuple(idx)]:.3g}"
        )
    return t
