"""The last stage of a pose task: contact forces and the grasp certificate of each record.

Each kinematically feasible record first gets the paper's contact forces (the internal-force QP,
re-verified from its float32 values). Then :class:`dexgrasp_env.certificate.Certifier` completes
and certifies it at the task's rest pose, on the true object and its true mass (at most
``config.max_payload_kg``, :meth:`GenerateConfig.payload_kg`): its forces become
the squeeze QP's, it gets a pre-grasp whose approach is clear, and every term of its certificate
(the simulated payload capacities included) is stored with it. With ``config.certify`` only the
certified records are kept; without, every record is kept with its certificate (``certified``,
``failed``), so that the certificate can be measured against the simulator
(``benchmarks/bench_certificate.py``): the capacities are then simulated for every record, even
one an earlier check rejected. Failed checks are counted per name (``failed``, a record may fail
several) and by the first check that failed (``first_failed``, one per record).
"""

from __future__ import annotations

from collections import Counter

import numpy as np

from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.pipeline.sampling import PoseCloud
from dexgrasp_dataset.pipeline.verify import mechanics_ok
from dexgrasp_env.certificate import Certifier
from dexgrasp_env.grasp import friction_tangents, solve_contact_forces, wrench_objective
from dexgrasp_env.hand.approach import pregrasp_configuration
from dexgrasp_env.plan import GraspPlan


def stored_tangents(normals: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """Friction tangents (..., 3, 2, 3) of world normals (..., 3, 3): the object-fixed tangents of
    the normals brought back into the object frame, rotated into the world (what the verifier
    recomputes from a stored row)."""
    local = normals.reshape(-1, 3) @ rotation
    return (friction_tangents(local) @ rotation.T).reshape(*normals.shape[:-1], 2, 3)


_TERMS = ("pad_offsets", "support_gaps", "hand_clearance", "critical_mu", "max_normal_force",
          "max_joint_torque", "approach_clearance", "capacity_kg", "push_capacity_kg", "required_kg",
          "analytic_capacity_kg")
"""The certificate's terms stored as they are (docs/dataset.md, the certificate columns)."""


class RecordStage:
    """Forces and certificates of one task's records, accumulated in candidate order.

    Args:
        cloud: the task's point cloud; config: the run's parameters; length: the moment
            scaling (m, the object size); certifier: the task's certifier, or None (no
            certificate at all: every record with verified forces is kept, as the paper's).
    """

    def __init__(self, cloud: PoseCloud, config: GenerateConfig, length: float,
                 certifier: Certifier | None) -> None:
        self.cloud, self.cfg, self.length, self.certifier = cloud, config, length, certifier
        self.rows: list[dict[str, np.ndarray]] = []
        self.failed: Counter[str] = Counter()
        self.first_failed: Counter[str] = Counter()
        self.force_rejects = 0
        self.evaluated = 0

    def keep(self, asg: np.ndarray, qs: np.ndarray) -> np.ndarray:
        """(B,) mask of the records (assignments (B, 3), q (B, 22)) kept; their columns are
        appended to :attr:`rows`."""
        forces, residual, ok = self._forces(asg)
        self.force_rejects += int((~ok).sum())
        keep = np.zeros(len(asg), bool)
        for k in np.flatnonzero(ok):
            row = self._certify(asg[k], qs[k], forces[k], residual[k])
            if row is not None:
                keep[k] = True
                self.rows.append(row)
        return keep

    def _forces(self, asg: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Forces (K, 3, 3), residuals (K,) and the (K,) mask of records whose forces verify."""
        if len(asg) == 0:
            return np.zeros((0, 3, 3)), np.zeros(0), np.zeros(0, bool)
        cloud, cfg, length = self.cloud, self.cfg, self.length
        p = cloud.points[asg].astype(np.float32).astype(float)
        n = cloud.normals[asg].astype(np.float32).astype(float)
        n /= np.linalg.norm(n, axis=2, keepdims=True)
        sol = solve_contact_forces(p, n, cfg.mu, f_min=cfg.f_min,
                                   tangents=stored_tangents(n, cloud.rotation), length_scale=length)
        ok = np.asarray(sol.feasible, bool)
        forces = np.where(ok[:, None, None], np.asarray(sol.forces, float), 0.0)
        f32 = forces.astype(np.float32).astype(float)
        ok &= mechanics_ok(p, n, f32, cloud.rotation, self.cfg, length)
        return forces, wrench_objective(p, f32, np.full(len(p), float(length))), ok

    def _certify(self, asg: np.ndarray, q: np.ndarray, forces: np.ndarray,
                 residual: float) -> dict[str, np.ndarray] | None:
        contacts, normals = self.cloud.points[asg], self.cloud.normals[asg]
        row = {"assignment": asg, "q": q, "contacts": contacts, "normals": normals,
               "forces": forces, "residual": residual}
        if self.certifier is None:
            row["pregrasp_q"] = pregrasp_configuration(q.astype(float), 0.1)
            return row
        plan = self.certifier.prepare(GraspPlan(q=q, contacts=contacts, normals=normals),
                                      exhaustive=not self.cfg.certify)
        cert = plan.certificate
        self.evaluated += 1
        if not cert.certified:
            self.failed.update(cert.failed)
            self.first_failed[cert.failed[0] if cert.failed else "unknown"] += 1
            if self.cfg.certify:
                return None
        probe = self.certifier.probe.probe(plan.q)
        squeezed = bool(np.any(plan.forces))
        if squeezed:
            row.update(forces=plan.forces, residual=cert.residual)
        row.update(certified=cert.certified, failed=",".join(cert.failed), squeezed=squeezed,
                   pregrasp_q=plan.pregrasp, pad_depths=np.array(cert.pad_penetrations),
                   pad_contacts=np.stack([p.point for p in probe.pads]),
                   pad_normals=np.stack([p.normal for p in probe.pads]),
                   **{k: np.array(getattr(cert, k)) for k in _TERMS})
        return row

    def columns(self) -> dict[str, np.ndarray]:
        """The accumulated rows as stacked columns (certificate columns under ``certificate``)."""
        keys = ("assignment", "q", "contacts", "normals", "forces", "residual")
        shapes = {"assignment": (0, 3), "q": (0, self.cfg.hand_spec.nq), "contacts": (0, 3, 3),
                  "normals": (0, 3, 3),
                  "forces": (0, 3, 3), "residual": (0,)}
        out = {k: np.stack([r[k] for r in self.rows]) if self.rows else np.zeros(shapes[k])
               for k in keys}
        extra = {k for r in self.rows for k in r} - set(keys)
        out["certificate"] = {k: [r[k] for r in self.rows] if k == "failed" else
                              np.stack([np.asarray(r[k]) for r in self.rows]) for k in extra}
        return out


__all__ = ["RecordStage", "stored_tangents"]
