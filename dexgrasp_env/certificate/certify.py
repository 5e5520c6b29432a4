"""``Certifier``: the grasp certificate of a plan against one object model at one pose.

``prepare(plan)`` completes a plan (the squeeze forces from the load QP at the pads' real contacts,
and a pre-grasp whose approach path is clear) and certifies it; ``certify(plan)`` re-checks a plan
exactly as given. Checks, each named in ``Certificate.failed`` when it fails:

- ``limits``: ``q`` within the joint limits;
- ``pad_depth``: each grasping pad geom penetrates the object by ``pad_depth`` (the compliant band),
  as MuJoCo's narrow phase measures it on the geom; ``pad_offset``: its deepest point within
  ``max_pad_offset`` of the planned contact;
- ``clearance``: every other hand geom at least ``clearance`` from the object and the table, the
  pads from the table, and no hand self-penetration;
- ``wrench``: the three real contacts are wrench-feasible at ``closure_margin x mu`` (exact test;
  a friction margin against the simulator's contacts) and the squeeze is
  balanced (zero net wrench) inside the pyramids with normal forces in ``[f_min, f_max]``;
- ``load``: that squeeze carries every load case with the finger joint torques inside the
  actuators' range x ``torque_margin`` (:mod:`dexgrasp_env.certificate.load`);
- ``approach``: the executor's path from the plan's pre-grasp is clear (:mod:`.approach`).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from dexgrasp_env.certificate.approach import choose_pregrasp, path_clearance
from dexgrasp_env.certificate.config import CertificateConfig
from dexgrasp_env.certificate.load import LoadSolution, load_wrench, solve_load
from dexgrasp_env.certificate.probe import ProbeResult, SceneProbe
from dexgrasp_env.grasp.feasibility import is_wrench_feasible
from dexgrasp_env.grasp.metrics import force_ratio, torque_ratio
from dexgrasp_env.hand.approach import pregrasp_configuration
from dexgrasp_env.hand.layout import FINGER_SLICES, GRASP_FINGERS
from dexgrasp_env.objects import ObjectAsset
from dexgrasp_env.plan import Certificate, GraspPlan

PUSH_DIRECTIONS = np.vstack([np.eye(3), -np.eye(3)])
BALANCE_TOL = 1e-5
"""The squeeze's net wrench (N, moments / L) may be this fraction of its total force (storage)."""


class Certifier:
    """Certificates of grasp plans on ``asset`` at ``object_pose``.

    Args:
        asset: the object model (collision parts, mass, centre of mass at its origin).
        object_pose: (7,) position (m) + quaternion (w, x, y, z), world frame.
        config: the thresholds.
        mass: the mass (kg) the load cases assume; default the asset's (a planner that only
            observes a cloud states its assumption here).
        hand: hand source of the probe scene.
    """

    def __init__(self, asset: ObjectAsset, object_pose: np.ndarray,
                 config: CertificateConfig = CertificateConfig(), *, mass: float | None = None,
                 hand: str = "builtin", probe: SceneProbe | None = None) -> None:
        self.asset, self.config = asset, config
        self.pose = np.asarray(object_pose, float)
        self.mass = float(asset.mass if mass is None else mass)
        self.probe = probe or SceneProbe(asset, hand)
        self.probe.set_object_pose(self.pose)
        self.length = float(np.linalg.norm(asset.extents)) / 2.0
        ranges = self.probe.model.jnt_range[self.probe.physics.index.hand_joints]
        self.lower, self.upper = ranges[:, 0], ranges[:, 1]
        limits = self.probe.torque_limits() * config.torque_margin
        self._cols = [np.arange(22)[FINGER_SLICES[f]] for f in GRASP_FINGERS]
        self._tau = [limits[c] for c in self._cols]

    # --- public API ---------------------------------------------------------------------------
    def prepare(self, plan: GraspPlan) -> GraspPlan:
        """``plan`` with the load QP's squeeze as ``forces``, a clear pre-grasp and its
        certificate (``certified`` False, with the failed checks, when anything fails)."""
        probe = self.probe.probe(plan.q)
        points, normals = self._pad_frames(probe)
        failed = self._geometry_failures(plan, probe)
        if not failed and not np.isfinite(points).all():
            failed.append("wrench")
        load = self.load(plan.q, points, normals, None) if not failed else None
        if load is not None and not load.feasible:
            failed.append("load")
        forces = load.forces if load is not None and load.feasible else np.zeros((3, 3))
        pre, _ = choose_pregrasp(self.probe, plan.q, normals, self.config) if not failed else (None, 0)
        pre = pre if pre is not None else pregrasp_configuration(plan.q, self.config.backoffs[0])
        order = [GRASP_FINGERS.index(f) for f in plan.fingers]
        draft = replace(plan, forces=forces[order], pregrasp=np.clip(pre, self.lower, self.upper))
        return replace(draft, certificate=self.certify(draft, probe))

    def certify(self, plan: GraspPlan, probe: ProbeResult | None = None) -> Certificate:
        """Every check of the module docstring on ``plan`` exactly as given. The load QP runs
        only when the geometry and wrench checks hold, the approach sweep only when everything
        else does (their terms are NaN otherwise; ``failed`` names what failed first)."""
        probe = probe or self.probe.probe(plan.q)
        points, normals = self._pad_frames(probe)
        failed = self._geometry_failures(plan, probe)
        order = [plan.fingers.index(f) for f in GRASP_FINGERS]
        forces = np.asarray(plan.forces, float)[order]
        terms = self._force_terms(points, normals, forces, failed)
        load = None if failed else self.load(plan.q, points, normals, forces)
        if load is not None and not load.feasible:
            failed.append("load")
        approach = float("nan")  # the sweep is the costliest check: only run when all else holds
        if not failed:
            pre = plan.pregrasp if plan.pregrasp is not None else pregrasp_configuration(plan.q, 0.1)
            approach = path_clearance(self.probe, pre, plan.q, self.config)
            if approach < 0:
                failed.append("approach")
        return Certificate(
            certified=not failed, failed=tuple(dict.fromkeys(failed)), **terms,
            signed_distances=(float("nan"),) * 3,
            pad_depths=tuple(float(p.depth) for p in probe.pads),
            pad_offsets=tuple(self._offsets(plan, probe)),
            hand_clearance=min(probe.object_clearance, probe.table_clearance),
            approach_clearance=approach, mu=self.config.mu, load=tuple(self.config.load),
            assumed_mass=self.mass,
            max_normal_force=load.max_normal_force if load is not None else float("nan"),
            max_joint_torque=load.max_joint_torque if load is not None else float("nan"),
        )

    # --- pieces -------------------------------------------------------------------------------
    def _pad_frames(self, probe: ProbeResult) -> tuple[np.ndarray, np.ndarray]:
        return (np.stack([p.point for p in probe.pads]), np.stack([p.normal for p in probe.pads]))

    def _offsets(self, plan: GraspPlan, probe: ProbeResult) -> list[float]:
        planned = np.asarray(plan.contacts, float)[[plan.fingers.index(f) for f in GRASP_FINGERS]]
        return [float(np.linalg.norm(p.point - c)) for p, c in zip(probe.pads, planned)]

    def _geometry_failures(self, plan: GraspPlan, probe: ProbeResult) -> list[str]:
        cfg, failed = self.config, []
        if np.any(plan.q < self.lower - 1e-9) or np.any(plan.q > self.upper + 1e-9):
            failed.append("limits")
        depths = np.array([p.depth for p in probe.pads])
        if not np.all((depths >= cfg.pad_depth[0]) & (depths <= cfg.pad_depth[1])):
            failed.append("pad_depth")
        offsets = np.array(self._offsets(plan, probe))
        if not np.all(offsets <= cfg.max_pad_offset):  # NaN (planned contact unknown) fails too
            if np.isfinite(np.asarray(plan.contacts)).all():
                failed.append("pad_offset")
        clear = min(probe.object_clearance, probe.table_clearance)
        if clear < cfg.clearance or probe.self_penetration > 0:
            failed.append("clearance")
        return failed

    def _force_terms(self, points: np.ndarray, normals: np.ndarray, forces: np.ndarray,
                     failed: list[str]) -> dict:
        if not np.isfinite(points).all():  # a pad without contact: nothing to balance
            if "wrench" not in failed:
                failed.append("wrench")
            return {"critical_mu": float("nan")}
        closure_mu = self.config.closure_margin * self.config.mu
        if not bool(is_wrench_feasible(points[None], normals[None], closure_mu)[0]):
            failed.append("wrench")
        r = points - points.mean(axis=0)
        res = float(np.sum(forces.sum(0) ** 2) + np.sum((np.cross(r, forces).sum(0) / self.length) ** 2))
        if np.sqrt(res) > BALANCE_TOL * max(float(np.linalg.norm(forces, axis=1).sum()), 1e-9):
            failed.append("wrench")  # the squeeze itself must be in equilibrium
        out = {"residual": res, "critical_mu": critical_mu(points, normals)}
        if np.any(forces):
            out["force_ratio"] = float(force_ratio(forces))
            out["torque_ratio"] = float(torque_ratio(points, forces))
        return out

    @property
    def finger_columns(self) -> tuple[np.ndarray, ...]:
        """Per grasping finger (th, ff, mf), the indices of its joints in the 22-vector q."""
        return tuple(c.copy() for c in self._cols)

    @property
    def torque_limits(self) -> tuple[np.ndarray, ...]:
        """Per grasping finger (th, ff, mf), its joints' torque bounds (N m), the actuators'
        range x ``config.torque_margin`` (the bounds the ``load`` check applies)."""
        return tuple(t.copy() for t in self._tau)

    def load_cases(self) -> tuple[np.ndarray, np.ndarray]:
        """The ``load`` check's cases for ``config.load`` at the assumed mass: external forces
        (C, 3) N, world frame, applied at the centre of mass, and each case's pyramid mu (C,)."""
        cfg = self.config
        forces, mus = [], []
        default_mu, dgb_mu = cfg.pyramid_mu(cfg.default_friction), cfg.pyramid_mu(cfg.dexgraspbench_friction)
        if "lift" in cfg.load:
            forces.append([0.0, 0.0, -self.mass * (cfg.gravity + cfg.lift_accel)])
            mus.append(default_mu)
        if "push" in cfg.load:
            forces.extend(self.mass * cfg.push_accel * PUSH_DIRECTIONS)
            mus.extend([default_mu] * 6)
        if "dexgraspbench" in cfg.load:
            m = cfg.dexgraspbench_mass
            forces.extend(m * 10.0 * PUSH_DIRECTIONS)
            forces.append([0.0, 0.0, -m * (10.0 + cfg.lift_accel)])
            mus.extend([dgb_mu] * 7)
        return np.array(forces, float).reshape(-1, 3) * cfg.load_factor, np.array(mus)

    def load(self, q: np.ndarray, points: np.ndarray, normals: np.ndarray,
             fixed: np.ndarray | None = None) -> LoadSolution:
        """The ``load`` check's QP for hand configuration ``q`` (22,) rad with contacts (3, 3) m
        and outward normals (3, 3), world frame: the smallest squeeze carrying every load case
        inside the pyramids and the finger torque limits; ``fixed`` (3, 3) N tests a given
        squeeze instead of finding one."""
        forces, mus = self.load_cases()
        com, centroid = self.pose[:3], points.mean(axis=0)  # the object's origin is its COM
        wrenches = np.array([load_wrench(f, com, centroid, self.length) for f in forces]).reshape(-1, 6)
        jac = self.probe.pad_jacobians(q, points)
        cfg = self.config
        return solve_load(points, normals, wrenches, mu=cfg.mu, case_mu=mus, f_min=cfg.f_min,
                          f_max=cfg.f_max,
                          length=self.length, jacobians=jac, finger_cols=self._cols,
                          torque_limits=self._tau, fixed_forces=fixed)


def critical_mu(points: np.ndarray, normals: np.ndarray, hi: float = 2.0, steps: int = 12) -> float:
    """The smallest friction coefficient (to ``hi / 2**steps``) at which the contacts (3, 3) with
    outward normals (3, 3) are wrench-feasible (exact test); ``inf`` when not even at ``hi``."""
    if not bool(is_wrench_feasible(points[None], normals[None], hi)[0]):
        return float("inf")
    lo = 0.0
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        if bool(is_wrench_feasible(points[None], normals[None], mid)[0]):
            hi = mid
        else:
            lo = mid
    return float(hi)


__all__ = ["Certifier", "critical_mu"]
