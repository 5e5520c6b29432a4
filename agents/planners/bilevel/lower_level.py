"""The lower level J(c, n) with its gradient in the contact points AND the contact normals.

``J = min_y ||M(c, n) y||^2`` over the fixed pyramid polyhedron (see
:mod:`dexgrasp_env.grasp.qp`). The project's :mod:`dexgrasp_env.grasp.lower_level` treats the
normals as constants; in the refinement they follow q, so here the contact frames
``(-n, t1, t2)`` are built in torch from the normals: ``t1 = normalize(e - (e . n) n)``,
``t2 = n x t1`` with ``e`` the world axis least aligned with ``n`` (the rule of
:func:`dexgrasp_env.grasp.tangents.friction_tangents`; ``e`` is piecewise constant in ``n``), so
``dM/dn`` flows by autograd. Two ways to get ``dJ/dM``:

* ``"envelope"``: daqp solves the QP and the envelope theorem gives ``dJ/dM = 2 (M y*) y*^T``
  (:class:`dexgrasp_env.grasp.lower_level.EnvelopeQP`);
* ``"cvxpylayers"``: the same problem as a differentiable convex layer (the paper's OptNet role;
  diffcp with Clarabel, :class:`dexgrasp_env.grasp.lower_level.WrenchResidual`'s layer). It is
  also the fallback of ``"envelope"`` when daqp fails on a degenerate triple (seen once, exit
  flag -4, at a wild SNOPT trial point).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from dexgrasp_env.errors import SolverError, unknown_name
from dexgrasp_env.grasp.frame_torch import frame_matrix_t
from dexgrasp_env.grasp.lower_level import EnvelopeQP, cached_wrench_residual

LOWER_LEVELS = ("envelope", "cvxpylayers")


@dataclass(frozen=True)
class LowerLevelValue:
    """J and its gradients for B contact triples.

    Attributes:
        j: (B,) residual, N^2 (the wrench residual at normal forces >= f_min).
        d_points: (B, 3, 3) dJ / d contact points (N^2 / m). d_normals: (B, 3, 3) dJ / d normals.
    """

    j: np.ndarray
    d_points: np.ndarray
    d_normals: np.ndarray


def frames_of_normals(normals: torch.Tensor) -> torch.Tensor:
    """(B, 3, 3) unit normals -> (B, 3, 3, 3) contact frames, rows (-n, t1, t2); differentiable."""
    axis = torch.argmin(normals.detach().abs(), dim=-1)  # first index among ties, as numpy's
    e = torch.nn.functional.one_hot(axis, 3).to(normals.dtype)
    t1 = e - torch.sum(e * normals, dim=-1, keepdim=True) * normals
    t1 = t1 / torch.linalg.norm(t1, dim=-1, keepdim=True)
    t2 = torch.linalg.cross(normals, t1)
    return torch.stack([-normals, t1, t2], dim=-2)


def lower_level(points: np.ndarray, normals: np.ndarray, mu: float, f_min: float,
                method: str = "envelope", length_scale: float | None = None) -> LowerLevelValue:
    """J and its gradients at (B, 3, 3) contact points (m) with (B, 3, 3) outward unit normals.

    Args:
        mu: pyramid friction coefficient. f_min: smallest normal force (N).
        method: one of :data:`LOWER_LEVELS`.
        length_scale: moment-row length L (m); None = each triple's largest distance from its
            centroid (differentiable almost everywhere).
    """
    if method not in LOWER_LEVELS:
        raise unknown_name("lower level", method, LOWER_LEVELS)
    c = torch.tensor(np.asarray(points, dtype=np.float64), requires_grad=True)
    n = torch.tensor(np.asarray(normals, dtype=np.float64), requires_grad=True)
    m = frame_matrix_t(c, frames_of_normals(n), length_scale)
    try:
        j = EnvelopeQP.apply(m, mu, f_min) if method == "envelope" else None
    except SolverError:  # daqp stalls on rare degenerate frames (e.g. two contacts coinciding)
        j = None
    if j is None:
        (y,) = cached_wrench_residual(mu, f_min, length_scale).layer(m)
        j = torch.sum(torch.einsum("bij,bj->bi", m, y) ** 2, dim=-1)
    d_c, d_n = torch.autograd.grad(j.sum(), (c, n))
    return LowerLevelValue(j.detach().numpy(), d_c.numpy(), d_n.numpy())


__all__ = ["LOWER_LEVELS", "LowerLevelValue", "frames_of_normals", "lower_level"]
