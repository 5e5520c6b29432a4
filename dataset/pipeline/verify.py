"""Re-verification of stored records: every physical claim of a row, recomputed from the row.

For each record (float32 values as stored):
- ``wrench``: ``|sum f|`` and ``|sum (p - c) x f| / L`` (``L`` the object size) at most ``rel``
  times the grasp's force scale ``sum |f_i|``;
- ``cone``: ``-f_i . n_i >= f_min (1 - rel)`` and ``|f_i . t_ij| <= mu (-f_i . n_i) + rel sum |f|``,
  the tangents being the object-fixed ones rotated by the stored rest pose; a record whose forces
  are its certificate's squeeze (``squeezed``) is checked at the pads' real contacts instead, with
  the certificate's ``pyramid_mu`` and a third of its ``squeeze_min`` (the squeeze's smallest
  fallback);
- ``ik``: FK of ``q`` puts each pad within ``ik_tol`` of its target ``p_i - pad_depth n_i``;
- ``band``: each pad's signed distance to the object lies in ``pad_band``;
- ``limits``: ``q`` within the joint limits;
- ``approach``: where the certificate gates on the approach, the pre-grasp's path is clear;
- ``collision``: MuJoCo finds no hand-object contact outside the three pads, no hand-table
  contact and no hand-hand contact (:class:`~dexgrasp_dataset.pipeline.collision.CollisionChecker`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from dexgrasp_dataset.caches import cached_asset, cached_kinematics, cached_model
from dexgrasp_dataset.pipeline.collision import CollisionChecker
from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.pipeline.ik_filter import KinematicFilter
from dexgrasp_env.grasp import friction_tangents
from dexgrasp_env.rotations import quat_to_mat

CHECKS = ("wrench", "cone", "ik", "band", "limits", "collision", "approach")


def _as(rows: dict[str, Any], key: str, shape: tuple[int, ...]) -> np.ndarray:
    return np.asarray(rows[key], dtype=np.float32).astype(np.float64).reshape(-1, *shape)


def verify_shard(rows: dict[str, Any], spec: str, config: GenerateConfig,
                 rel: float = 1e-5) -> dict[str, np.ndarray]:
    """Per-record results ``{check: (B,) bool}`` for one shard's columns (``Table.to_pydict()``).

    Args:
        rows: the shard's columns; spec: the object spec it was generated from;
        config: the run's parameters (``GenerateConfig(**info['parameters'])``).
        rel: relative tolerance of the equilibrium and cone tests (see :func:`mechanics`).
    """
    asset = cached_asset(spec, config.mesh_density)
    pose = _as(rows, "rest_pose", (7,))[0] if len(rows["q"]) else np.r_[0, 0, 0, 1.0, 0, 0, 0]
    rot = quat_to_mat(pose[3:])
    q = _as(rows, "q", (config.hand_spec.nq,))
    p, n, f = (_as(rows, k, (3, 3)) for k in ("contacts", "normals", "forces"))
    n = n / np.linalg.norm(n, axis=2, keepdims=True)
    out = mechanics(p, n, f, rot, config, float(np.linalg.norm(asset.extents)), rel)
    certified = np.asarray(rows.get("certified", [False] * len(q)), bool)
    squeezed = np.asarray(rows.get("squeezed", certified), bool)
    if squeezed.any():  # a certificate's squeeze balances at the pads' real contacts (world tangents)
        pc, nc = _as(rows, "pad_contacts", (3, 3)), _as(rows, "pad_normals", (3, 3))
        nc = nc / np.linalg.norm(nc, axis=2, keepdims=True)
        cert = mechanics(pc, nc, f, None, config, float(np.linalg.norm(asset.extents)) / 2.0, 1e-4,
                         mu=config.certificate.pyramid_mu, f_min=config.certificate.squeeze_min / 3.0)
        for key in ("wrench", "cone"):
            out[key] = np.where(squeezed, cert[key], out[key])
    out["approach"] = _approach_ok(rows, q, certified, asset, pose, config)
    checker = CollisionChecker(cached_model(spec, config.mesh_density, config.hand, config.physics))
    checker.set_object(pose[:3], pose[3:])
    kf = KinematicFilter(cached_kinematics(config.hand), checker, asset.sdf_mesh, rot, pose[:3], config)
    pads = kf.pads(q) if len(q) else np.zeros((0, 3, 3))
    out["ik"] = (np.linalg.norm(pads - (p - config.pad_depth * n), axis=2) <= config.ik_tol).all(1)
    sd = kf.pad_signed_distance(pads) if len(q) else np.zeros((0, 3))
    out["band"] = ((sd >= config.pad_band[0]) & (sd <= config.pad_band[1])).all(1)
    out["limits"] = ((q >= kf.lower) & (q <= kf.upper)).all(1)
    out["collision"] = checker.check(q)
    return out


def _approach_ok(rows: dict[str, Any], q: np.ndarray, certified: np.ndarray, asset, pose: np.ndarray,
                 config: GenerateConfig) -> np.ndarray:
    """(B,) bool: the stored pre-grasp's approach path is clear (swept again with MuJoCo) where
    the certificate gates on it (``"approach"`` in its ``gates``); records without a certificate,
    or whose certificate only warns about the approach (the simulated lift then executes the
    approach itself), pass: their sweep was never claimed."""
    out = np.ones(len(q), bool)
    if not certified.any() or "approach" not in config.certificate.gates:
        return out
    from dexgrasp_env.certificate.approach import path_clearance
    from dexgrasp_env.certificate.probe import SceneProbe

    probe = SceneProbe(asset, config.hand)
    probe.set_object_pose(pose)
    pre = _as(rows, "pregrasp_q", (config.hand_spec.nq,))
    for k in np.flatnonzero(certified):
        out[k] = path_clearance(probe, pre[k], q[k], config.certificate) >= 0
    return out


def mechanics(p: np.ndarray, n: np.ndarray, f: np.ndarray, rot: np.ndarray | None,
              cfg: GenerateConfig, length: float, rel: float = 1e-5, *, mu: float | None = None,
              f_min: float | None = None) -> dict[str, np.ndarray]:
    """``{"wrench", "cone"}`` (B,) bool for contacts, unit normals, forces (B, 3, 3) (m, N) at an
    object rotation ``rot`` (3, 3) (the tangents are object-fixed; None = tangents of the world
    normals, as the certificate uses); ``length`` scales the moments (m); ``mu`` and ``f_min``
    default to the run's.

    Tolerances are relative to the grasp's force scale ``F = sum |f_i|`` (float32 storage rounds
    forces by ~6e-8 relative): ``|sum f| <= rel F``, ``|sum (p - c) x f| / L <= rel F``,
    ``|f_i . t_ij| <= mu (-f_i . n_i) + rel F`` and ``-f_i . n_i >= f_min (1 - rel)``.
    """
    c = p.mean(1, keepdims=True)
    scale = np.linalg.norm(f, axis=2).sum(1)  # (B,) N
    f_ok = np.linalg.norm(f.sum(1), axis=1) <= rel * scale
    m_ok = np.linalg.norm(np.cross(p - c, f).sum(1), axis=1) / length <= rel * scale
    mu = cfg.mu if mu is None else mu
    f_min = cfg.f_min if f_min is None else f_min
    if rot is None:
        t = friction_tangents(n.reshape(-1, 3)).reshape(*n.shape[:-1], 2, 3)
    else:
        local = n.reshape(-1, 3) @ rot  # object-frame normals; tangents are object-fixed
        t = (friction_tangents(local) @ rot.T).reshape(*n.shape[:-1], 2, 3)
    normal = -(f * n).sum(2)  # (B, 3)
    tang = np.abs(np.einsum("bkd,bkjd->bkj", f, t))  # (B, 3, 2)
    cone = (normal >= f_min * (1 - rel)).all(1)
    cone &= (tang <= mu * normal[..., None] + rel * scale[:, None, None]).all((1, 2))
    return {"wrench": f_ok & m_ok, "cone": cone}


def mechanics_ok(p: np.ndarray, n: np.ndarray, f: np.ndarray, rot: np.ndarray, cfg: GenerateConfig,
                 length: float) -> np.ndarray:
    """(B,) bool: both :func:`mechanics` checks pass with a 5x margin on the verifier's ``rel``."""
    res = mechanics(p, n, f, rot, cfg, length, rel=2e-6)
    return res["wrench"] & res["cone"]


__all__ = ["CHECKS", "mechanics", "mechanics_ok", "verify_shard"]
