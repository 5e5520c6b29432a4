"""J(q): the wrench residual composed with the hand's forward kinematics (pad points)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import torch

from dexgrasp_env.errors import unknown_name
from dexgrasp_env.grasp.lower_level import cached_wrench_residual, wrench_residual_envelope
from dexgrasp_env.hand import resolve_hand
from dexgrasp_env.kinematics.protocol import KinematicModel

METHODS = ("cvxpylayers", "envelope")


def residual_of_q(kinematics: KinematicModel, q: torch.Tensor, normals: torch.Tensor | np.ndarray,
                  fingers: Sequence[str] = ("th", "ff", "mf"), method: str = "envelope",
                  mu: float = 0.5, f_min: float = 1.0, length_scale: float | None = None,
                  tangents: torch.Tensor | np.ndarray | None = None) -> torch.Tensor:
    """J(q) (B,) N^2 with the pads of ``fingers`` as contact points; differentiable in q.

    Args:
        kinematics: e.g. :class:`dexgrasp_env.kinematics.HandKinematics`.
        q: (B, nq) hand configurations (the kinematics' hand's layout). normals: (B, 3, 3) object normals at the
            contacts, in the order of ``fingers`` (constants).
        fingers: three of the hand's fingers (default the placement order thumb, index, middle).
        method: ``"envelope"`` (daqp + envelope gradient) or ``"cvxpylayers"``.
        mu, f_min, length_scale, tangents: as in :func:`wrench_residual_envelope`.
    """
    if method not in METHODS:
        raise unknown_name("residual method", method, METHODS)
    hand = getattr(kinematics, "hand", None)  # a user's model without a spec: the default hand's
    known = (hand if hand is not None else resolve_hand(None)).fingers
    for f in fingers:
        if f not in known:
            raise unknown_name("finger", f, known)
    idx = [known.index(f) for f in fingers]
    points = kinematics.fingertips(q)[:, idx, :]
    if method == "envelope":
        return wrench_residual_envelope(points, normals, mu, f_min, tangents, length_scale)
    return cached_wrench_residual(mu, f_min, length_scale)(points, normals, tangents)
