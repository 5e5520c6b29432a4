"""``Certifier``: the grasp certificate of a plan against one object model at one pose.

``prepare(plan)`` completes a plan (the squeeze forces from the squeeze QP at the pads' real
contacts, or ``config.fallback_squeeze`` where the QP has no solution, and a pre-grasp whose
approach path is clear) and certifies it; ``certify(plan)``
re-checks a plan exactly as given. Checks, cheapest first; a failed check is named in
``Certificate.failed`` when it is one of ``config.gates`` (it rejects the plan), in
``Certificate.warnings`` otherwise:

- ``limits``: ``q`` within the joint limits;
- ``pad_penetration``: each grasping pad geom penetrates the object by ``pad_penetration`` (the
  compliant band, m, positive inside),
  as MuJoCo's narrow phase measures it on the geom; ``pad_offset``: its deepest point within
  ``max_pad_offset`` of the planned contact (a non-finite planned contact fails);
- ``clearance``: every other hand geom at least ``clearance`` from the object and the table, the
  pads from the table, and no hand self-penetration;
- ``support`` (observed models only): the cloud shows surface under each pad's contact (within
  ``support_gap`` along its normal, :mod:`.support`), so that no pad rests on model surface the
  cloud does not show (a convex hull bridging a concavity);
- ``wrench``: the three real contacts are force-closed at ``closure_margin x pyramid_mu`` (exact test)
  and the squeeze is balanced (zero net wrench) inside the pyramids with normal forces in
  ``[squeeze_min, squeeze_max]``;
- ``load``: the squeeze QP carries every analytic load case (at the design payload);
- ``approach``: the executor's path from the plan's pre-grasp is clear (:mod:`.approach`);
- ``capacity`` / ``push_capacity`` (always gating): the simulated payload capacity through ``lift`` /
  ``six_direction`` (:mod:`.capacity`) reaches the required payload: the stated mass x
  ``payload_margin``, or the lightest payload level when no mass is stated. Each certificate
  states its capacities in kg (``capacity_kg``, ``push_capacity_kg``; NaN where not simulated).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from scipy.spatial import cKDTree

from dexgrasp_env.certificate.approach import choose_pregrasp, path_clearance
from dexgrasp_env.certificate.capacity import Capacity, CapacityProbe
from dexgrasp_env.certificate.closure import critical_mu, force_terms
from dexgrasp_env.certificate.config import CertificateConfig
from dexgrasp_env.certificate.load import LoadSolution
from dexgrasp_env.certificate.loads import LoadModel
from dexgrasp_env.certificate.probe import ProbeResult, SceneProbe
from dexgrasp_env.certificate.support import support_gaps
from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.execution.config import ExecutionConfig
from dexgrasp_env.execution.squeeze import default_forces
from dexgrasp_env.hand import DEFAULT_HAND, HandSpec, resolve_hand
from dexgrasp_env.hand.approach import pregrasp_configuration
from dexgrasp_env.objects import ObjectAsset
from dexgrasp_env.plan import Certificate, GraspPlan

NAN3 = (float("nan"),) * 3


class Certifier:
    """Certificates of grasp plans on ``asset`` at ``object_pose``.

    Args:
        asset: the object model (collision parts, centre of mass at its origin).
        object_pose: (7,) position (m) + quaternion (w, x, y, z), world frame.
        config: the thresholds; None: :meth:`CertificateConfig.for_hand` of ``hand`` (a given
            config is used as it is).
        mass: a stated payload (kg; e.g. the task states it, or the dataset knows the true mass):
            certified plans hold ``payload_margin x mass``. None: the mass is unknown, and a
            certificate states the capacity it found (certified from the lightest payload level).
        cloud: (N, 3) observed points (world, m) the model was built from: the ``support``
            check's evidence. None: the model is the object itself (no support check).
        hand: the hand (a registered name or a spec) of the probe scenes.
    """

    def __init__(self, asset: ObjectAsset, object_pose: np.ndarray,
                 config: CertificateConfig | None = None, *, mass: float | None = None,
                 cloud: np.ndarray | None = None, hand: str | HandSpec = DEFAULT_HAND,
                 probe: SceneProbe | None = None) -> None:
        if mass is not None and not (np.isfinite(mass) and mass > 0):
            raise InvalidArgumentError(f"mass must be a finite payload > 0 kg or None (unknown), got {mass!r}")
        self.hand = resolve_hand(hand)
        config = config if config is not None else CertificateConfig.for_hand(self.hand)
        self.asset, self.config = asset, config
        self.pose = np.asarray(object_pose, float)
        self.mass = None if mass is None else float(mass)
        self.probe = probe or SceneProbe(asset, self.hand)
        self.probe.set_object_pose(self.pose)
        self.length = float(np.linalg.norm(asset.extents)) / 2.0
        ranges = self.probe.model.jnt_range[self.probe.physics.index.hand_joints]
        self.lower, self.upper = ranges[:, 0], ranges[:, 1]
        limits = self.probe.torque_limits() * config.torque_margin
        self._cols = [self.hand.finger_columns(f) for f in self.hand.grasp_fingers]
        self._tau = [limits[c] for c in self._cols]
        self.loads = LoadModel(self.probe, self.pose, config, self.length, self._cols, self._tau)
        pts = None if cloud is None else np.asarray(cloud, float).reshape(-1, 3)
        self._cloud = pts if pts is not None and len(pts) else None
        self._support = None if self._cloud is None else cKDTree(self._cloud)
        self._capacity: CapacityProbe | None = None

    # --- public API ---------------------------------------------------------------------------
    @property
    def design_mass(self) -> float:
        """The payload (kg) the analytic load cases and the required capacity use: the stated
        mass x ``payload_margin``, or the top payload level when the mass is unknown."""
        if self.mass is None:
            return float(self.config.payload_levels[-1])
        return self.config.payload_margin * self.mass

    @property
    def required_payload(self) -> float:
        """The payload (kg) a certified plan holds: the stated mass x ``payload_margin``, or the
        lightest payload level when the mass is unknown."""
        return self.config.min_payload if self.mass is None else self.design_mass

    def prepare(self, plan: GraspPlan, *, simulate: bool = True, exhaustive: bool = False) -> GraspPlan:
        """``plan`` with the squeeze QP's ``forces`` (where it is infeasible: none, or with
        ``config.fallback_squeeze == "scaled"`` the executor's default squeeze direction at the
        pads' contacts), a clear pre-grasp and its certificate
        (``certified`` False, with the failed checks, when anything fails); ``simulate`` and
        ``exhaustive`` as :meth:`certify`."""
        probe = self.probe.probe(plan.q)
        points, normals = self._pad_frames(probe)
        forces = np.zeros((3, 3))
        if np.isfinite(points).all():
            squeeze = self.loads.squeeze(plan.q, points, normals, self.design_mass)
            if squeeze.feasible:
                forces = squeeze.forces
            elif self.config.fallback_squeeze == "scaled":
                forces = default_forces(points, ExecutionConfig().default_force)
        frame = normals if np.isfinite(normals).all() else np.asarray(plan.normals, float)
        pre = None
        if np.isfinite(frame).all():
            pre, _ = choose_pregrasp(self.probe, plan.q, frame, self.config)
        pre = pre if pre is not None else self._pregrasp(plan.q, self.config.backoffs[0])
        order = [self.hand.grasp_fingers.index(f) for f in plan.fingers]
        draft = replace(plan, forces=forces[order], pregrasp=np.clip(pre, self.lower, self.upper))
        return replace(draft, certificate=self.certify(draft, probe, simulate=simulate,
                                                       exhaustive=exhaustive))

    def certify(self, plan: GraspPlan, probe: ProbeResult | None = None, *,
                simulate: bool = True, exhaustive: bool = False,
                start: float | None = None) -> Certificate:
        """Every check of the module docstring on ``plan`` exactly as given. The analytic checks
        all run; those in ``config.gates`` reject the plan (``failed``), the others are reported
        (``warnings``). The capacity simulations run only when no gate failed
        (``simulate=False`` skips them: ``capacity`` then fails with NaN capacities); terms not
        computed are NaN. ``exhaustive`` simulates every protocol's capacity whatever failed
        before (the calibration data of docs/certificate.md); the verdict is the same.
        ``start`` (kg, a payload level): the capacity search's first payload (default: the
        required payload when a mass is stated, else the analytic capacity's level)."""
        probe = probe or self.probe.probe(plan.q)
        points, normals = self._pad_frames(probe)
        checked = self._geometry_failures(plan, probe)
        support = self._support_gaps(points, normals)
        if self._support is not None and not np.all(support <= self.config.support_gap):
            checked.append("support")  # NaN (a pad without contact) fails too
        order = [plan.fingers.index(f) for f in self.hand.grasp_fingers]
        forces = np.asarray(plan.forces, float)[order]
        terms = force_terms(points, normals, forces, checked, self.config.closure_margin * self.config.pyramid_mu,
                            self.length)
        load = self.load(plan.q, points, normals, forces) if np.isfinite(points).all() else None
        if load is not None and not load.feasible:
            checked.append("load")
        pre = plan.pregrasp if plan.pregrasp is not None else self._pregrasp(plan.q, 0.1)
        approach = path_clearance(self.probe, pre, plan.q, self.config)
        if approach < 0:
            checked.append("approach")
        failed = [f for f in checked if f in self.config.gates]
        analytic = self.loads.analytic_capacity(plan.q, points, normals) if np.isfinite(points).all() else 0.0
        guess = start if start is not None else self._first_guess(analytic)
        lift, push = self._capacities(plan, forces, failed, simulate, exhaustive, guess)
        return Certificate(
            certified=not failed, failed=tuple(dict.fromkeys(failed)),
            warnings=tuple(dict.fromkeys(f for f in checked if f not in failed)), **terms,
            signed_distances=NAN3, pad_penetrations=tuple(float(p.depth) for p in probe.pads),
            pad_offsets=tuple(self._offsets(plan, probe)),
            hand_clearance=min(probe.object_clearance, probe.table_clearance),
            approach_clearance=approach, pyramid_mu=self.config.pyramid_mu, load=tuple(self.config.load),
            assumed_mass=float("nan") if self.mass is None else self.mass,
            max_normal_force=load.max_normal_force if load is not None else float("nan"),
            max_joint_torque=load.max_joint_torque if load is not None else float("nan"),
            support_gaps=tuple(float(d) for d in support),
            capacity_kg=lift.kg if lift is not None else float("nan"),
            push_capacity_kg=push.kg if push is not None else float("nan"),
            required_kg=self.required_payload, analytic_capacity_kg=analytic,
        )

    # --- the capacity simulations --------------------------------------------------------------
    def _first_guess(self, analytic: float) -> float | None:
        """The payload the capacity search tries first: the required payload when a mass is
        stated, else the largest ladder level within the analytic capacity (the bisection then
        needs fewer simulations when the two agree)."""
        if self.mass is not None:
            return None
        levels = [float(m) for m in self.config.payload_levels]
        return max([m for m in levels if m <= analytic] or levels[:1])

    def stronger(self, plan: GraspPlan, than: float) -> float | None:
        """The next payload level above ``than`` kg if ``plan`` (prepared: its squeeze and
        pre-grasp) holds it through ``lift``, else None: one simulation, remembered, so that
        the plan's certificate (``certify(plan, start=level)``) does not run it again."""
        above = [float(m) for m in self.config.payload_levels if m > than + 1e-9]
        if not above:
            return None
        order = [plan.fingers.index(f) for f in self.hand.grasp_fingers]
        pre = plan.pregrasp if plan.pregrasp is not None else self._pregrasp(plan.q, 0.1)
        held = self.capacity_probe().lift(plan.q, np.asarray(plan.forces, float)[order], pre,
                                          [above[0]], above[0])
        return above[0] if held.kg >= above[0] else None

    def capacity_probe(self) -> CapacityProbe:
        """The simulation scene of the capacity checks (built on first use)."""
        if self._capacity is None:
            self._capacity = CapacityProbe(self.asset, self.pose, hand=self.hand,
                                           formation_mass=self.config.formation_mass)
        return self._capacity

    def _capacities(self, plan: GraspPlan, forces: np.ndarray, failed: list[str], simulate: bool,
                    exhaustive: bool = False, start: float | None = None
                    ) -> tuple[Capacity | None, Capacity | None]:
        """Simulated capacities of the protocols in ``config.capacity`` (None: not run), appending
        ``capacity`` / ``push_capacity`` to ``failed`` when one falls short of the required payload."""
        cfg, need = self.config, self.required_payload
        if (failed and not exhaustive) or not simulate:
            if not failed:
                failed.extend("capacity" if p == "lift" else "push_capacity" for p in cfg.capacity)
            return None, None
        if cfg.capacity_search == "required" and self.mass is not None and not exhaustive:
            ladder = [need]  # the verdict only: one simulation per protocol
        else:
            ladder = sorted({*cfg.payload_levels, need} | ({start} if start is not None else set()))
        first = need if len(ladder) == 1 else (start if start is not None else
                                               need if self.mass is not None else ladder[-1])
        pre = plan.pregrasp if plan.pregrasp is not None else self._pregrasp(plan.q, 0.1)
        out: dict[str, Capacity] = {}
        for protocol in cfg.capacity:
            run = getattr(self.capacity_probe(), protocol)
            out[protocol] = run(plan.q, forces, pre, ladder, first)
            if out[protocol].kg < need:
                failed.append("capacity" if protocol == "lift" else "push_capacity")
                if not exhaustive:
                    break  # the costlier push search is not worth running for a rejected plan
        return out.get("lift"), out.get("six_direction")

    # --- pieces -------------------------------------------------------------------------------
    def _pregrasp(self, q: np.ndarray, backoff: float) -> np.ndarray:
        return pregrasp_configuration(q, backoff, hand=self.hand)

    def _pad_frames(self, probe: ProbeResult) -> tuple[np.ndarray, np.ndarray]:
        return (np.stack([p.point for p in probe.pads]), np.stack([p.normal for p in probe.pads]))

    def _offsets(self, plan: GraspPlan, probe: ProbeResult) -> list[float]:
        planned = np.asarray(plan.contacts, float)[[plan.fingers.index(f) for f in self.hand.grasp_fingers]]
        return [float(np.linalg.norm(p.point - c)) for p, c in zip(probe.pads, planned)]

    def _support_gaps(self, points: np.ndarray, normals: np.ndarray) -> np.ndarray:
        """(3,) each pad's support gap (m, :func:`.support.support_gaps`); NaN without contact
        or without a cloud."""
        if self._support is None:
            return np.full(3, np.nan)
        return support_gaps(self._support, self._cloud, points, normals, self.config.support_lateral,
                            self.config.support_near)

    def _geometry_failures(self, plan: GraspPlan, probe: ProbeResult) -> list[str]:
        cfg, failed = self.config, []
        if np.any(plan.q < self.lower - 1e-9) or np.any(plan.q > self.upper + 1e-9):
            failed.append("limits")
        depths = np.array([p.depth for p in probe.pads])
        if not np.all((depths >= cfg.pad_penetration[0]) & (depths <= cfg.pad_penetration[1])):
            failed.append("pad_penetration")
        offsets = np.array(self._offsets(plan, probe))
        if not np.all(offsets <= cfg.max_pad_offset):  # NaN (unknown or non-finite contact) fails
            failed.append("pad_offset")
        clear = min(probe.object_clearance, probe.table_clearance)
        if clear < cfg.clearance or probe.self_penetration > 0:
            failed.append("clearance")
        return failed

    @property
    def finger_columns(self) -> tuple[np.ndarray, ...]:
        """Per grasping finger (th, ff, mf), the indices of its joints in q (nq,)."""
        return tuple(c.copy() for c in self._cols)

    @property
    def torque_limits(self) -> tuple[np.ndarray, ...]:
        """Per grasping finger (th, ff, mf), its joints' torque bounds (N m), the actuators'
        range x ``config.torque_margin`` (the bounds the squeeze QP applies)."""
        return tuple(t.copy() for t in self._tau)

    def load_cases(self, cases: tuple[str, ...] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The analytic load cases at :attr:`design_mass` (:meth:`.loads.LoadModel.load_cases`)."""
        return self.loads.load_cases(self.design_mass, cases)

    def load(self, q: np.ndarray, points: np.ndarray, normals: np.ndarray,
             fixed: np.ndarray | None = None, cases: tuple[str, ...] | None = None,
             squeeze_min: float | None = None) -> LoadSolution:
        """The squeeze QP at :attr:`design_mass` (:meth:`.loads.LoadModel.load`)."""
        return self.loads.load(q, points, normals, self.design_mass, fixed, cases, squeeze_min)


__all__ = ["Certifier", "critical_mu"]
