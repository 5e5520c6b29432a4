"""The projected Levenberg-Marquardt loop behind :func:`dexgrasp_env.kinematics.ik.solve_ik`.

Residuals are in millimetres (``SCALE``); each sample has its own damping ``lam``; see the
:mod:`dexgrasp_env.kinematics.ik` docstring for the objective.
"""

from __future__ import annotations

from dataclasses import dataclass
import torch
from dexgrasp_env.kinematics.protocol import KinematicModel


SCALE = 1e3  # residuals in millimetres
LEVER = 0.02  # m: the pad-normal residual compares points this far along the pad and object normals
LAM_MIN, LAM_MAX = 1e-6, 1e10


@dataclass
class LMProblem:
    """One batch of pad-IK problems (see :func:`dexgrasp_env.kinematics.ik.solve_ik`)."""

    kin: KinematicModel
    targets: torch.Tensor  # (B, k, 3) m
    fingers: list[int]
    q0: torch.Tensor  # (B, 22)
    free: torch.Tensor  # (22,) bool, joints the solver may move
    rest_weight: float
    normals: torch.Tensor | None = None  # (B, k, 3) outward object normals at the targets
    normal_weight: float = 0.0

    @property
    def n_position(self) -> int:
        """Number of position residual rows (3k); orientation rows, if any, follow them."""
        return 3 * len(self.fingers)

    def evaluate(self, q: torch.Tensor, rows: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """For samples ``rows`` (n,) at q (n, 22): scaled residuals (n, 3k or 6k), Jacobian
        (n, rows, m) over the m free joints, and E (n,)."""
        if self.normals is None:
            p, jac = self.kin.fingertips_and_jacobians(q)
        else:
            p, jac, ahead, jac_ahead = self.kin.pads_and_normal_points(q, LEVER)
        r = (self.targets[rows] - p[:, self.fingers]).flatten(1) * SCALE
        j = jac[:, self.fingers][..., self.free].flatten(1, 2) * SCALE
        if self.normals is not None:
            w = self.normal_weight * SCALE
            lever = (ahead - p)[:, self.fingers]  # LEVER * pad normal, (n, k, 3)
            r_dir = (-LEVER * self.normals[rows] - lever).flatten(1) * w
            j_dir = (jac_ahead - jac)[:, self.fingers][..., self.free].flatten(1, 2) * w
            r, j = torch.cat([r, r_dir], 1), torch.cat([j, j_dir], 1)
        rest = (q - self.q0[rows])[:, self.free]
        return r, j, r.square().sum(1) + self.rest_weight * rest.square().sum(1)


def _step(prob: LMProblem, rows: torch.Tensor, q: torch.Tensor, r: torch.Tensor, j: torch.Tensor,
          lam: torch.Tensor) -> torch.Tensor:
    """Candidate configurations (n, 22) of samples ``rows`` from one projected, damped GN step."""
    lo, hi = prob.kin.lower[prob.free], prob.kin.upper[prob.free]
    qa = q[:, prob.free]
    g = (j.transpose(1, 2) @ r[..., None])[..., 0] + prob.rest_weight * (prob.q0[rows][:, prob.free] - qa)
    stuck = ((qa <= lo) & (g < 0)) | ((qa >= hi) & (g > 0))
    j = j * ~stuck[:, None, :]
    g = g * ~stuck
    a = j.transpose(1, 2) @ j
    a = a + (lam + prob.rest_weight)[:, None, None] * torch.eye(a.shape[-1], dtype=a.dtype, device=a.device)
    dq = torch.cholesky_solve(g[..., None], torch.linalg.cholesky(a))[..., 0]
    out = q.clone()
    out[:, prob.free] = torch.minimum(torch.maximum(qa + dq, lo), hi)
    return out


def iterate(prob: LMProblem, q: torch.Tensor, lam0: float, max_iters: int,
             tol: float) -> tuple[torch.Tensor, torch.Tensor, int]:
    """The LM loop; returns the final q (B, 22), scaled residuals (B, 3k) and iterations run.

    A sample leaves the working set once polished (every residual <= tol / 100) or stalled (its
    damping reached LAM_MAX); the loop ends when the set is empty or all of it is within tol.
    """
    rows = torch.arange(q.shape[0], device=q.device)
    r, j, e = prob.evaluate(q, rows)
    lam = torch.full_like(e, lam0)
    it = 0
    while it < max_iters and len(rows) > 0:
        it += 1
        cand = _step(prob, rows, q[rows], r[rows], j, lam[rows])
        r2, j2, e2 = prob.evaluate(cand, rows)
        ok = e2 < e[rows]
        q[rows] = torch.where(ok[:, None], cand, q[rows])
        r[rows] = torch.where(ok[:, None], r2, r[rows])
        e[rows] = torch.where(ok, e2, e[rows])
        j = torch.where(ok[:, None, None], j2, j)
        lam[rows] = torch.where(ok, lam[rows] / 3.0, lam[rows] * 4.0).clamp(LAM_MIN, LAM_MAX)
        worst = r[rows][:, :prob.n_position].reshape(len(rows), -1, 3).norm(dim=-1).amax(1)
        if bool((worst <= tol * SCALE).all()):
            break
        keep = (worst > 1e-2 * tol * SCALE) & (lam[rows] < LAM_MAX)
        rows, j = rows[keep], j[keep]
    return q, r, it


__all__ = ["LAM_MAX", "LAM_MIN", "SCALE", "LMProblem", "iterate"]
