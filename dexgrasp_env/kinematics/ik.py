"""Batched inverse kinematics of the pads: projected Levenberg-Marquardt, one problem per sample.

For each sample, minimise ``E(q) = |s (t - p(q))|^2 + rest_weight |q - q0|^2`` over the free joints,
where ``p`` are the requested pads (m), ``t`` their targets and ``s = 1000`` measures the position
residual in millimetres (metres would make the position rows a thousand times too small next to the rest term). Because the residual term
is in mm^2 and the rest term in rad^2 (m^2 for the slides), ``rest_weight = 1e-4`` selects, among the
configurations reaching the targets, one near ``q0`` (a pull in the task's null space) while moving
the pads by well under a micrometre. Each iteration solves ``(J^T J + (lam + rest_weight) I) dq =
J^T r + rest_weight (q0 - q)``, projects onto the joint limits (joints at a limit whose step points
outward are frozen for that step), and keeps the step only if ``E`` decreased; ``lam`` (starting at
``damping``) shrinks by 3 on success and grows by 4 on failure, per sample.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
import numpy as np
import torch

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.kinematics.checks import as_batch, as_q, finger_indices
from dexgrasp_env.validation import check_positive
from dexgrasp_env.kinematics.lm import LAM_MIN, SCALE, LMProblem, iterate
from dexgrasp_env.kinematics.seed import default_q0
from dexgrasp_env.kinematics.protocol import KinematicModel


@dataclass(frozen=True)
class IKResult:
    """Result of :meth:`HandKinematics.solve_ik`.

    Attributes:
        q: (B, 22) solutions, within the joint limits.
        residuals: (B, k) distance (m) of each requested pad from its target, in ``fingers`` order.
        converged: (B,) bool, all residuals <= tol.
        iterations: LM iterations run (the batch stops early once every sample converged).
    """

    q: torch.Tensor
    residuals: torch.Tensor
    converged: torch.Tensor
    iterations: int


def _initial(kin: KinematicModel, targets: torch.Tensor, fingers: list[int],
             q0: torch.Tensor | np.ndarray | None) -> torch.Tensor:
    """q0 (B, nq) clamped into the limits, idle fingers at their clear pose unless targeted."""
    batch = targets.shape[0]
    if q0 is None:
        q = default_q0(kin, targets, fingers)
    else:
        q = as_q(q0, kin.dtype, kin.device, kin.hand.nq).detach()
        if q.shape[0] not in (1, batch):
            raise InvalidArgumentError(f"q0 has batch {q.shape[0]}, expected 1 or {batch} (targets)")
        q = kin.clamp(q.expand(batch, -1)).clone()
    hand = kin.hand
    for finger, pose in hand.idle.items():
        if hand.fingers.index(finger) not in fingers:
            q[:, hand.finger_slices[finger]] = torch.as_tensor(pose, dtype=q.dtype, device=q.device)
    return q


def _free_mask(kin: KinematicModel, fingers: list[int], fixed_wrist: bool) -> torch.Tensor:
    hand = kin.hand
    free = torch.zeros(hand.nq, dtype=torch.bool, device=kin.device)
    free[:6] = not fixed_wrist
    for f in fingers:
        free[hand.finger_slices[hand.fingers[f]]] = True
    return free


def solve_ik(kin: KinematicModel, targets: torch.Tensor | np.ndarray, fingers: Sequence[str] = ("th", "ff", "mf"),
             q0: torch.Tensor | np.ndarray | None = None, *, max_iters: int = 100, tol: float = 1e-3,
             damping: float = 1e-3, fixed_wrist: bool = False, rest_weight: float = 1e-4,
             normals: torch.Tensor | np.ndarray | None = None, normal_weight: float = 0.1) -> IKResult:
    """Batched pad IK (see the module docstring for the method).

    Args:
        kin: the hand.
        targets: (B, k, 3) or (k, 3) world positions (m) for the pads of ``fingers``.
        fingers: k distinct names among the hand's fingers, in the order of ``targets``.
        q0: (B, nq), (1, nq) or (nq,) initial guesses, clamped into the limits; default
            :func:`dexgrasp_env.kinematics.seed.default_q0` (mid-range fingers, wrist fitted to the
            targets). Fingers not in ``fingers`` stay at q0; the idle fingers (the ring) are set to and
            held at their clear pose unless requested.
        max_iters: iteration limit (>= 1). tol: convergence radius (m) per pad.
        damping: initial LM damping, in the mm^2 units of ``J^T J`` (floored at 1e-6).
        fixed_wrist: hold the 6 wrist entries at q0, move only the fingers.
        rest_weight: weight of ``|q - q0|^2`` (rad^2, m^2) against the mm^2 residual.
        normals: optional (B, k, 3) outward unit object normals at the targets. Adds the soft
            residual ``normal_weight * LEVER * (n_obj + n_pad)`` (in mm, ``LEVER`` = 2 cm) that
            turns each pad's surface normal against the object's, i.e. a fingertip contact made
            with the pad rather than reached through the object; convergence still means the
            position residuals only.
        normal_weight: weight of that residual relative to the position residual.
    """
    idx = finger_indices(fingers, kin.hand)
    t = as_batch(targets, (len(idx), 3), "targets", kin.dtype, kin.device).detach()
    if int(max_iters) < 1:
        raise InvalidArgumentError(f"max_iters must be >= 1, got {max_iters!r}")
    tol = check_positive("tol", tol)
    lam0 = max(check_positive("damping", damping, allow_zero=True), LAM_MIN)
    w = check_positive("rest_weight", rest_weight, allow_zero=True)
    q = _initial(kin, t, idx, q0)
    n = None if normals is None else as_batch(normals, (len(idx), 3), "normals", kin.dtype, kin.device)
    if n is not None and n.shape[0] != t.shape[0]:
        raise InvalidArgumentError(f"normals have batch {n.shape[0]}, expected {t.shape[0]} (targets)")
    prob = LMProblem(kin, t, idx, q.clone(), _free_mask(kin, idx, fixed_wrist), w,
                     normals=n, normal_weight=check_positive("normal_weight", normal_weight, allow_zero=True))
    with torch.no_grad():
        q, r, it = iterate(prob, q, lam0, int(max_iters), tol)
    res = r[:, :prob.n_position].reshape(t.shape[0], len(idx), 3).norm(dim=-1) / SCALE
    return IKResult(q=q, residuals=res, converged=(res <= tol).all(1), iterations=it)


__all__ = ["IKResult", "solve_ik"]
