"""The load capacity C(q): how much of the certificate's load cases a grasp carries, with its gradient.

The certificate's ``load`` check (:mod:`dexgrasp_env.certificate.load`) asks for a squeeze ``f``
(3 x 3 N, applied by the hand on the object) with ``G f = 0``, inside the squeeze pyramid
(``pyramid_mu``), normal forces in ``[squeeze_min, squeeze_max]`` and finger joint torques ``|J_i^T f_i|`` within the limits,
such that for every load case ``c`` (external force ``F_c`` at the centre of mass, wrench
``w_c``) the total ``f + d_c``, ``d_c = -G^+ w_c``, is inside that case's pyramid, with normal
forces in ``[0, squeeze_max]`` and the torques within the limits. Its answer is yes or no; the
refinement needs a number that moves with q. Here every load is scaled by ``s`` and

    C = max_{f, s} s - (eps / 2)(|f|^2 + s^2)   over those constraints with ``s d_c`` for ``d_c``,
    s <= S_CAP,

a linear program in ``(f, s)`` (the small ``eps`` makes it a strictly convex QP that daqp solves
exactly, as the certificate's QP is solved; C is within ``eps (|f|^2 + s^2) / 2`` of the largest
scale, and below it). ``C >= 1`` means the certificate's QP is feasible at these contacts
(its squeeze exists: ``f*`` with ``s* >= 1`` carries the loads at scale 1 too, as every load
constraint is convex in ``s`` and holds at ``s = 0`` by the squeeze's own rows). The loads
enter only the matrix (``s`` multiplies ``d_c``), so by the envelope theorem

    dC/dtheta = -sum_i lam_i (dA_i/dtheta) x*,

``lam`` daqp's multipliers, ``theta`` the contact points, normals (through the pyramid
tangents, the rule of :func:`dexgrasp_env.grasp.tangents.friction_tangents`) and the pad
Jacobians ``J_i`` (d contact point / d q of the point fixed to the fingertip). Autograd of
that Lagrangian in torch gives ``dC/dpoints``, ``dC/dnormals`` and ``dC/dJ``. When even the
squeeze alone is infeasible (no ``s`` helps) C is ``C_INFEASIBLE`` with a zero gradient.
"""

from __future__ import annotations

from dataclasses import dataclass

import daqp
import numpy as np
import torch

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.grasp.frame_torch import skew_t
from dexgrasp_agents.planners.bilevel.lower_level import frames_of_normals

S_CAP = 4.0  # the largest load scale sought: far beyond the row's target, so the cap is inactive near it
EPS = 1e-5  # regularisation of the LP (per N^2 of squeeze): C is within ~1e-3 of the largest scale
C_INFEASIBLE = -S_CAP  # C where the squeeze alone is infeasible
EQUALITY = 5  # daqp sense flag: equality (active + immutable)


@dataclass(frozen=True)
class LoadCases:
    """What the load capacity needs from the certificate (SI units, world frame).

    Attributes:
        forces: (C, 3) external forces (N) at ``com`` of the load cases (load factor included).
        case_mu: (C,) pyramid coefficient of each case's totals. pyramid_mu: the squeeze's
            (``CertificateConfig.pyramid_mu``).
        com: (3,) the assumed centre of mass (m). length: the moment scale of ``G`` (m).
        squeeze_min, squeeze_max: the squeeze's normal force bounds (N, pushing into the object).
        finger_cols: per contact (th, ff, mf), the q indices (22-vector) of its finger's joints.
        torque_limits: per contact, the matching joint torque limits (N m, margin included).
    """

    forces: np.ndarray
    case_mu: np.ndarray
    com: np.ndarray
    length: float
    pyramid_mu: float
    squeeze_min: float
    squeeze_max: float
    finger_cols: tuple[np.ndarray, ...]
    torque_limits: tuple[np.ndarray, ...]

    def __post_init__(self) -> None:
        if np.asarray(self.forces).ndim != 2 or np.asarray(self.forces).shape[1] != 3:
            raise InvalidArgumentError(f"forces must have shape (C, 3), got {np.shape(self.forces)}")
        if len(self.case_mu) != len(self.forces):
            raise InvalidArgumentError(f"case_mu has {len(self.case_mu)} entries for {len(self.forces)} load cases")
        if len(self.finger_cols) != 3 or len(self.torque_limits) != 3:
            raise InvalidArgumentError("finger_cols and torque_limits need one entry per grasping finger (3)")
        if not self.length > 0 or not 0 < self.squeeze_min < self.squeeze_max:
            raise InvalidArgumentError(f"need length > 0 m and 0 < squeeze_min < squeeze_max N, got length "
                                       f"{self.length}, squeeze_min {self.squeeze_min}, squeeze_max "
                                       f"{self.squeeze_max}")

    @classmethod
    def from_certifier(cls, certifier) -> LoadCases:
        """The load cases, friction, force and torque bounds of a
        :class:`~dexgrasp_env.certificate.Certifier` (its assumed mass and pose)."""
        forces, mus = certifier.load_cases()  # the certificate's own list (lift, pushes, ...)
        cfg = certifier.config
        return cls(forces=np.asarray(forces, float), case_mu=np.asarray(mus, float),
                   com=np.asarray(certifier.pose[:3], float), length=float(certifier.length),
                   pyramid_mu=float(cfg.pyramid_mu), squeeze_min=float(cfg.squeeze_min),
                   squeeze_max=float(cfg.squeeze_max),
                   finger_cols=tuple(np.asarray(c, np.int64) for c in certifier.finger_columns),
                   torque_limits=tuple(np.asarray(t, float) for t in certifier.torque_limits))


@dataclass(frozen=True)
class LoadValue:
    """C and its gradients for B contact triples: c (B,); d_points, d_normals (B, 3, 3);
    d_jacobians (B, 3, 3, 22) (zero where C is ``C_INFEASIBLE``)."""

    c: np.ndarray
    d_points: np.ndarray
    d_normals: np.ndarray
    d_jacobians: np.ndarray


def _blocks(coef: torch.Tensor, contact: np.ndarray) -> torch.Tensor:
    """(B, R, 3) coefficient vectors of rows acting on contact ``contact[r]`` -> (B, R, 9)
    rows over the stacked forces (f_th, f_ff, f_mf)."""
    out = coef.new_zeros(coef.shape[0], coef.shape[1], 3, 3)
    out[:, np.arange(coef.shape[1]), contact] = coef
    return out.reshape(coef.shape[0], coef.shape[1], 9)


def _grasp_and_reactions(points: torch.Tensor, cases: LoadCases) -> tuple[torch.Tensor, torch.Tensor]:
    """(B, 6, 9) grasp matrices (net force, moment about the contacts' centroid / length) and
    (B, C, 9) the load cases' reactions ``d_c = -G^+ w_c`` at (B, 3, 3) contact points."""
    dt, bsz, length = points.dtype, points.shape[0], cases.length
    centroid = points.mean(1)  # (B, 3)
    r = (points - centroid[:, None]) / length
    g = torch.cat([torch.eye(3, dtype=dt).repeat(1, 3).expand(bsz, 3, 9),
                   torch.cat([skew_t(r[:, i]) for i in range(3)], 2)], 1)  # (B, 6, 9)
    f_ext = torch.as_tensor(cases.forces, dtype=dt)  # (C, 3)
    lever = torch.as_tensor(cases.com, dtype=dt) - centroid  # (B, 3)
    moment = torch.linalg.cross(lever[:, None].expand(-1, len(f_ext), -1), f_ext.expand(bsz, -1, -1))
    w = torch.cat([f_ext.expand(bsz, -1, -1), moment / length], 2)  # (B, C, 6)
    d = -(g.transpose(1, 2) @ torch.linalg.solve(g @ g.transpose(1, 2), w.transpose(1, 2))
          ).transpose(1, 2)  # (B, C, 9)
    return g, d


def _pyramid_coef(normals: torch.Tensor, mu: float) -> torch.Tensor:
    """(B, 3, 3) normals -> (B, 3, 4, 3): per contact the pyramid rows' coefficient vectors
    ``+t1, -t1, +t2, -t2`` each ``+ mu n`` (row ``. f_i <= 0``; the certificate's order)."""
    fr = frames_of_normals(normals)  # (B, 3, 3, 3) rows (-n, t1, t2)
    t1, t2 = fr[:, :, 1], fr[:, :, 2]
    return torch.stack([t1, -t1, t2, -t2], dim=2) + mu * normals[:, :, None]


def _lagrangian(points: torch.Tensor, normals: torch.Tensor, jac: torch.Tensor, cases: LoadCases,
                x: np.ndarray, lam: np.ndarray) -> torch.Tensor:
    """``sum_b lam_b . (A_b x_b)``, the part of the QP's Lagrangian that depends on the
    contacts, written without the matrix (its gradient is -dC/dtheta; rows in
    :func:`_matrix`'s order)."""
    dt, bsz = points.dtype, points.shape[0]
    x_t, lam_t = torch.as_tensor(x, dtype=dt), torch.as_tensor(lam, dtype=dt)
    f, s = x_t[:, :9].reshape(bsz, 3, 3), x_t[:, 9]
    contact = np.concatenate([np.full(len(c), i) for i, c in enumerate(cases.finger_cols)])
    joint = np.concatenate(cases.finger_cols)
    k, n_case = len(joint), len(cases.case_mu)
    j_sel = jac[:, contact, :, joint].transpose(0, 1)  # (B, K, 3)
    g, d = _grasp_and_reactions(points, cases)
    total = f[:, None] + s[:, None, None, None] * d.reshape(bsz, n_case, 3, 3)  # (B, C, 3, 3)
    at = 0
    out = (lam_t[:, :6] * (g @ x_t[:, :9, None])[..., 0]).sum()
    at = 6
    coefs = {m: _pyramid_coef(normals, m) for m in {float(m) for m in cases.case_mu} | {cases.pyramid_mu}}

    def forces(force: torch.Tensor, coef: torch.Tensor, start: int) -> tuple[torch.Tensor, int]:
        """Pyramid, normal and torque rows on (B, 3, 3) ``force`` from row ``start``."""
        pyr = torch.einsum("bikx,bix->bik", coef, force).reshape(bsz, 12)
        nrm = -(normals * force).sum(-1)
        tau = (j_sel * force[:, contact]).sum(-1)
        value = torch.cat([pyr, nrm, tau], 1)
        return (lam_t[:, start:start + 15 + k] * value).sum(), start + 15 + k

    part, at = forces(f, coefs[float(cases.pyramid_mu)], at)
    out = out + part
    for c, m in enumerate(cases.case_mu):
        part, at = forces(total[:, c], coefs[float(m)], at)
        out = out + part
    return out


def _pyramid(normals: torch.Tensor, mu: float) -> torch.Tensor:
    """(B, 3, 3) normals -> (B, 12, 9) rows ``(+-t + mu n) . f_i <= 0`` (the certificate's order:
    per contact +t1, -t1, +t2, -t2)."""
    coef = _pyramid_coef(normals, mu)  # (B, 3, 4, 3)
    return _blocks(coef.reshape(-1, 12, 3), np.repeat(np.arange(3), 4))


def _matrix(points: torch.Tensor, normals: torch.Tensor, jac: torch.Tensor, cases: LoadCases
            ) -> tuple[torch.Tensor, np.ndarray, np.ndarray, np.ndarray]:
    """The QP's constraint matrices (B, m, 10) over x = (f, s) for B triples, their upper and
    lower bounds (m,) (constants) and daqp's sense flags (m,)."""
    dt, bsz = points.dtype, points.shape[0]
    g, d = _grasp_and_reactions(points, cases)
    nrm = _blocks(-normals, np.arange(3))  # (B, 3, 9)
    contact = np.concatenate([np.full(len(c), i) for i, c in enumerate(cases.finger_cols)])
    joint = np.concatenate(cases.finger_cols)
    tau = _blocks(jac[:, contact, :, joint].transpose(0, 1), contact)  # (B, K, 9): J_i[:, j] . f_i
    tau_lim = np.concatenate(cases.torque_limits)
    n_case = len(cases.case_mu)
    pyramids = {m: _pyramid(normals, m) for m in sorted({float(m) for m in cases.case_mu} | {cases.pyramid_mu})}
    squeeze = torch.cat([g, pyramids[float(cases.pyramid_mu)], nrm, tau], 1)  # (B, 21 + K, 9)
    per_case = [torch.cat([pyramids[float(m)], nrm, tau], 1) for m in cases.case_mu]  # (B, R, 9)
    rows_f = torch.stack(per_case, 1)  # (B, C, R, 9)
    s_col = (rows_f @ d[..., None])[..., 0]  # (B, C, R): the load rows' coefficient of s
    a_f = torch.cat([squeeze, rows_f.reshape(bsz, -1, 9), torch.zeros(bsz, 1, 9, dtype=dt)], 1)
    a_s = torch.cat([torch.zeros(bsz, squeeze.shape[1], dtype=dt), s_col.reshape(bsz, -1),
                     torch.ones(bsz, 1, dtype=dt)], 1)
    a = torch.cat([a_f, a_s[..., None]], 2)
    big = 1e30
    case_up = np.concatenate([np.zeros(12), np.full(3, cases.squeeze_max), tau_lim])
    case_lo = np.concatenate([np.full(12, -big), np.zeros(3), -tau_lim])
    up = np.concatenate([np.zeros(6), np.zeros(12), np.full(3, cases.squeeze_max), tau_lim,
                         np.tile(case_up, n_case), [S_CAP]])
    lo = np.concatenate([np.zeros(6), np.full(12, -big), np.full(3, cases.squeeze_min), -tau_lim,
                         np.tile(case_lo, n_case), [-S_CAP]])
    sense = np.zeros(len(up), np.int32)
    sense[:6] = EQUALITY
    return a, up, lo, sense


def load_capacity(points: np.ndarray, normals: np.ndarray, jacobians: np.ndarray,
                  cases: LoadCases) -> LoadValue:
    """C and its gradients at (B, 3, 3) contact points (m), outward unit normals and (B, 3, 3, 22)
    pad Jacobians (d point / d q), contacts in the order th, ff, mf."""
    p = torch.tensor(np.asarray(points, np.float64), requires_grad=True)
    n = torch.tensor(np.asarray(normals, np.float64), requires_grad=True)
    jt = torch.tensor(np.asarray(jacobians, np.float64), requires_grad=True)
    if p.ndim != 3 or p.shape[1:] != (3, 3) or n.shape != p.shape or jt.shape[:3] != p.shape:
        raise InvalidArgumentError(f"points, normals (B, 3, 3) and jacobians (B, 3, 3, nq) expected, got "
                                   f"{tuple(p.shape)}, {tuple(n.shape)}, {tuple(jt.shape)}")
    with torch.no_grad():
        a, up, lo, sense = _matrix(p, n, jt, cases)
    a_np = a.numpy()
    h = EPS * np.eye(10)
    f = np.zeros(10)
    f[9] = -1.0
    values = np.full(len(p), C_INFEASIBLE)
    xs, lams = np.zeros((len(p), 10)), np.zeros(a.shape[:2])
    for b in range(len(p)):
        x, _, flag, info = daqp.solve(h, f, np.ascontiguousarray(a_np[b]), up, lo, sense)
        if flag >= 1:
            values[b] = float(x[9] - 0.5 * EPS * x @ x)
            xs[b], lams[b] = x, np.asarray(info["lam"], float)
    # envelope theorem: dC/dtheta = -sum_i lam_i (dA_i/dtheta) x* (the bounds are constants)
    lagrangian = -_lagrangian(p, n, jt, cases, xs, lams)
    dp, dn, dj = torch.autograd.grad(lagrangian, (p, n, jt), allow_unused=True)
    out = [torch.zeros_like(t) if g is None else g for g, t in ((dp, p), (dn, n), (dj, jt))]
    return LoadValue(values, *(o.numpy() for o in out))


__all__ = ["C_INFEASIBLE", "EPS", "S_CAP", "LoadCases", "LoadValue", "load_capacity"]
