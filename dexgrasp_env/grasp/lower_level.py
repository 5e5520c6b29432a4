"""The differentiable lower level J(p) of the paper's bilevel problem.

``J = min_y ||M(p) y||^2`` over the fixed contact-frame polyhedron ``s >= f_min, |u|, |v| <= mu s``
(see :mod:`dexgrasp_env.grasp.qp`). Two differentiable paths, both returning (B,) J in N^2 with
gradients to the contact points (normals and tangents are treated as constants):

* :class:`WrenchResidual`: cvxpylayers on a DPP cvxpy problem with parameter M (diffcp + Clarabel;
  cvxpylayers' default SCS settings give 15-44% gradient error).
* :func:`wrench_residual_envelope`: daqp solves the QP, and the envelope theorem gives the exact
  gradient ``dJ/dM = 2 (M y*) y*^T`` (the constraints do not depend on M). About 100x faster.
"""

from __future__ import annotations

from functools import lru_cache

import cvxpy as cp
import numpy as np
import torch
from cvxpylayers.torch import CvxpyLayer

from dexgrasp_env.errors import SolverError
from dexgrasp_env.grasp.frame_torch import frame_matrix_t, frames_t
from dexgrasp_env.grasp.qp import solve_qp
from dexgrasp_env.grasp.validate import check_mu
from dexgrasp_env.validation import check_positive

CLARABEL_ARGS = {"solve_method": "Clarabel"}


class WrenchResidual(torch.nn.Module):
    """J(points) through cvxpylayers.

    Args:
        mu: friction coefficient > 0. f_min: normal-force lower bound (N).
        length_scale: L (m) for the moment rows; None = each triplet's max distance from its centroid.
    """

    def __init__(self, mu: float, f_min: float = 1.0, length_scale: float | None = None) -> None:
        super().__init__()
        self.mu, self.f_min = check_mu(mu), check_positive("f_min", f_min)
        self.length_scale = None if length_scale is None else check_positive("length_scale",
                                                                              length_scale)
        m = cp.Parameter((6, 9))
        y = cp.Variable(9)
        cons = []
        for i in range(3):
            s, u, v = y[3 * i], y[3 * i + 1], y[3 * i + 2]
            cons += [s >= self.f_min, cp.abs(u) <= self.mu * s, cp.abs(v) <= self.mu * s]
        problem = cp.Problem(cp.Minimize(cp.sum_squares(m @ y)), cons)
        if not problem.is_dpp():  # cvxpylayers differentiates DPP problems only
            raise SolverError("the wrench-residual problem is not DPP; cvxpylayers cannot differentiate it")
        self.layer = CvxpyLayer(problem, parameters=[m], variables=[y], solver="DIFFCP",
                                solver_args=CLARABEL_ARGS)

    def forward(self, points: torch.Tensor, normals: torch.Tensor | np.ndarray,
                tangents: torch.Tensor | np.ndarray | None = None) -> torch.Tensor:
        """(B,3,3) points (m), (B,3,3) unit normals, optional (B,3,2,3) tangents -> J (B,) N^2."""
        m = frame_matrix_t(points, frames_t(normals, tangents, points), self.length_scale)
        (y,) = self.layer(m)
        return torch.sum(torch.einsum("bij,bj->bi", m, y) ** 2, dim=-1)


@lru_cache(maxsize=16)
def cached_wrench_residual(mu: float, f_min: float = 1.0,
                           length_scale: float | None = None) -> WrenchResidual:
    """A :class:`WrenchResidual` built once per (mu, f_min, length_scale): compiling the cvxpy
    problem and its layer costs about 20 ms, ten times a solve. The layer holds no state between
    calls, so sharing it is safe."""
    return WrenchResidual(mu, f_min, length_scale)


class EnvelopeQP(torch.autograd.Function):
    """J(M) = min_y ||M y||^2 (daqp) with the envelope-theorem backward 2 (M y*) y*^T."""

    @staticmethod
    def forward(ctx, m: torch.Tensor, mu: float, f_min: float) -> torch.Tensor:  # type: ignore[override]
        y, j = solve_qp(m.detach().cpu().numpy().astype(np.float64), mu, f_min)
        y_t = torch.as_tensor(y, dtype=m.dtype, device=m.device)
        ctx.save_for_backward(m, y_t)
        return torch.as_tensor(j, dtype=m.dtype, device=m.device)

    @staticmethod
    def backward(ctx, grad: torch.Tensor):  # type: ignore[override]
        m, y = ctx.saved_tensors
        my = torch.einsum("bij,bj->bi", m, y)
        return 2.0 * grad[:, None, None] * my[:, :, None] * y[:, None, :], None, None


def wrench_residual_envelope(points: torch.Tensor, normals: torch.Tensor | np.ndarray, mu: float,
                             f_min: float = 1.0, tangents: torch.Tensor | np.ndarray | None = None,
                             length_scale: float | None = None) -> torch.Tensor:
    """J (B,) N^2 of (B,3,3) points (m) and unit normals via daqp + the envelope gradient."""
    mu, f_min = check_mu(mu), check_positive("f_min", f_min)
    m = frame_matrix_t(points, frames_t(normals, tangents, points), length_scale)
    return EnvelopeQP.apply(m, mu, f_min)
