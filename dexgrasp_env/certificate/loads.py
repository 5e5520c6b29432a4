"""The analytic side of the certificate: the squeeze QP's load cases, the squeeze to command
and a point-contact estimate of the payload, for one object model at one pose.

A :class:`LoadModel` turns the load cases of :data:`~dexgrasp_env.certificate.config.LOAD_CASES`
(at a design payload, kg) into wrenches about the object's centre of mass and solves the load QP
(:func:`~dexgrasp_env.certificate.load.solve_load`) at the pads' contacts with the pad Jacobians
and the finger torque limits of the probe scene. None of it decides a certificate alone (the
simulated capacity does); it gives the squeeze its direction and the capacity search its first
guess.
"""

from __future__ import annotations

import numpy as np

from dexgrasp_env.certificate.config import CertificateConfig
from dexgrasp_env.certificate.load import LoadSolution, load_wrench, solve_load
from dexgrasp_env.certificate.probe import SceneProbe

PUSH_DIRECTIONS = np.vstack([np.eye(3), -np.eye(3)])


class LoadModel:
    """Load cases and the squeeze QP on one scene.

    Args:
        probe: the scene probe (pad Jacobians). pose: (7,) the object pose (its origin is its
            centre of mass). config: the thresholds. length: the moment scale (m).
        finger_cols, torque_limits: per grasping finger (th, ff, mf), its joints' indices in q
            and their torque bounds (N m).
    """

    def __init__(self, probe: SceneProbe, pose: np.ndarray, config: CertificateConfig,
                 length: float, finger_cols: list[np.ndarray], torque_limits: list[np.ndarray]) -> None:
        self.probe, self.pose, self.config, self.length = probe, np.asarray(pose, float), config, length
        self.cols, self.tau = finger_cols, torque_limits

    def load_cases(self, design_mass: float,
                   cases: tuple[str, ...] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The analytic load cases ``cases`` (default ``config.load``) at ``design_mass`` kg:
        external forces (C, 3) N, world frame, applied at the centre of mass, and each case's
        pyramid mu (C,)."""
        cfg = self.config
        cases = cfg.load if cases is None else cases
        forces, mus = [], []
        default_mu, dgb_mu = cfg.inscribed_mu(cfg.default_friction), cfg.inscribed_mu(cfg.dexgraspbench_friction)
        if "lift" in cases:
            forces.append([0.0, 0.0, -design_mass * (cfg.gravity + cfg.lift_accel)])
            mus.append(default_mu)
        if "push" in cases:
            forces.extend(design_mass * cfg.push_accel * PUSH_DIRECTIONS)
            mus.extend([default_mu] * 6)
        if "dexgraspbench" in cases:
            m = cfg.dexgraspbench_mass
            forces.extend(m * 10.0 * PUSH_DIRECTIONS)
            forces.append([0.0, 0.0, -m * (10.0 + cfg.lift_accel)])
            mus.extend([dgb_mu] * 7)
        return np.array(forces, float).reshape(-1, 3) * cfg.load_factor, np.array(mus)

    def load(self, q: np.ndarray, points: np.ndarray, normals: np.ndarray, design_mass: float,
             fixed: np.ndarray | None = None, cases: tuple[str, ...] | None = None,
             squeeze_min: float | None = None) -> LoadSolution:
        """The squeeze QP for hand configuration ``q`` (22,) rad with contacts (3, 3) m and
        outward normals (3, 3), world frame: the smallest squeeze carrying the analytic load
        ``cases`` (default ``config.load``) inside the pyramids and the finger torque limits,
        with normal forces of at least ``squeeze_min`` N (default ``config.squeeze_min``) and at
        most ``config.squeeze_max``; ``fixed`` (3, 3)
        N tests a given squeeze instead of finding one."""
        forces, mus = self.load_cases(design_mass, cases)
        com, centroid = self.pose[:3], points.mean(axis=0)  # the object's origin is its COM
        wrenches = np.array([load_wrench(f, com, centroid, self.length) for f in forces]).reshape(-1, 6)
        jac = self.probe.pad_jacobians(q, points)
        cfg = self.config
        low = cfg.squeeze_min if squeeze_min is None else float(squeeze_min)
        return solve_load(points, normals, wrenches, pyramid_mu=cfg.pyramid_mu, case_mu=mus,
                          squeeze_min=low, squeeze_max=cfg.squeeze_max, length=self.length, jacobians=jac,
                          finger_cols=self.cols, torque_limits=self.tau, fixed_forces=fixed)

    def analytic_capacity(self, q: np.ndarray, points: np.ndarray, normals: np.ndarray,
                          steps: int = 10) -> float:
        """The heaviest payload (kg, to ``payload_levels[-1] x 2 / 2**steps``) whose ``lift`` load
        case (x ``load_factor``) a squeeze carries inside the pyramids and the finger torque
        limits, at contacts (3, 3) m with outward normals (3, 3) (point contacts, the smallest
        reaction that balances the load: a cheap proxy of the simulated capacity); 0 when even
        the squeeze alone is infeasible."""
        hi = 2.0 * float(self.config.payload_levels[-1])

        def carries(m: float) -> bool:
            return self.load(q, points, normals, m, None, ("lift",), self.config.squeeze_min / 3.0).feasible

        if not carries(1e-6):
            return 0.0
        lo = 0.0
        for _ in range(int(steps)):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if carries(mid) else (lo, mid)
        return lo

    def squeeze(self, q: np.ndarray, points: np.ndarray, normals: np.ndarray,
                design_mass: float) -> LoadSolution:
        """The squeeze to command: the load QP with ``config.load``, else without the
        mass-dependent cases (``lift``, ``push``), else with none (the balanced squeeze alone),
        else that with a third of ``squeeze_min`` (the executor scales the squeeze up to the finger
        actuators' range: its direction is what matters)."""
        full = tuple(self.config.load)
        tries = [(c, None) for c in dict.fromkeys([full, tuple(c for c in full if c == "dexgraspbench"), ()])]
        solution = None
        for cases, low in [*tries, ((), self.config.squeeze_min / 3.0)]:
            solution = self.load(q, points, normals, design_mass, None, cases, low)
            if solution.feasible:
                return solution
        return solution


__all__ = ["PUSH_DIRECTIONS", "LoadModel"]
