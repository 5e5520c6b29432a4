"""A grasp plan: what planners return and what the env and the robot pipeline execute."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.hand.layout import GRASP_FINGERS
from dexgrasp_env.hand.spec import N_WRIST


def _array(name: str, value: object, shape: tuple[int, ...]) -> np.ndarray:
    arr = np.array(value, dtype=np.float64)
    if arr.shape != shape:
        raise InvalidArgumentError(f"{name} must have shape {shape}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InvalidArgumentError(f"{name} must be finite, got {arr.tolist()}")
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True)
class Certificate:
    """Whether a plan should hold when executed, with every term it rests on.

    A certificate is computed by :func:`dexgrasp_env.certificate.certify` from the plan, the
    object model and its pose; ``certified`` is true only when every check passed (``failed``
    names the others). Terms that were not computed are NaN (or None).

    Attributes:
        certified: every gating check and the capacity passed.
        failed: names of the gating checks that failed (empty when certified).
        warnings: names of the checks that failed without gating (reported, not deciding: the
            simulated capacity decides; see ``CertificateConfig.gates``).
        residual: the wrench-closure QP objective at the plan's forces (N^2, moment rows divided
            by the object size); 0 for an exactly balanced grasp.
        force_ratio: ``|sum f_i| / mean |f_i| * 100`` (percent), as in the paper's Table 2.
        torque_ratio: ``|sum p_i x f_i| / mean |p_i x f_i| * 100`` (percent).
        signed_distances: (3,) signed distance of each pad site to the object (m, negative
            inside), thumb, index, middle; the paper's band is [-6.8, -3.2] mm.
        pad_penetrations: (3,) deepest penetration (m, positive inside) of each grasping pad
            geom (the ``pad_penetration`` check; stored as the dataset's ``pad_depths`` column).
        pad_offsets: (3,) distance (m) from each pad geom's deepest point to its planned contact.
        hand_clearance: smallest signed distance (m) of any non-pad hand geom to the object or
            the table, and of any pad geom to the table, at the grasp.
        approach_clearance: smallest signed distance (m) of the hand to the object and the table
            along the approach path (pads excluded from the object over the last part of the
            close segment, where they are meant to touch).
        pyramid_mu: the pyramid friction coefficient the wrench and load checks used
            (``CertificateConfig.pyramid_mu``: a pyramid inscribed in the simulator's cone).
        critical_mu: the smallest pyramid coefficient at which the three contacts are still
            wrench-feasible.
        load: the analytic load cases of the squeeze QP (e.g. ``("lift", "dexgraspbench")``).
        assumed_mass: the stated payload (kg) the plan was certified for; NaN when the mass was
            unknown (the plan is then certified for ``required_kg``).
        max_normal_force: largest planned normal force (N).
        max_joint_torque: largest finger joint torque ``|J^T f|`` (N m) over the load cases.
        support_gaps: (3,) per pad, how deep (m) below its contact the nearest observed surface
            along the contact normal lies (about -2 mm where the cloud shows the surface; NaN
            on a model that is the object itself; see :mod:`dexgrasp_env.certificate.support`).
        capacity_kg: the largest payload (kg) the plan held in the simulated ``lift`` protocol on
            the model (of the payload ladder searched; 0 when none; NaN when not simulated).
        push_capacity_kg: the same through the six ``six_direction`` pushes (NaN when not
            simulated).
        required_kg: the payload (kg) a certified plan holds: the stated mass x the payload
            margin, or the lightest payload of the ladder when the mass is unknown.
        analytic_capacity_kg: the heaviest payload (kg) a point-contact model of the squeeze
            carries in the lift (a cheap proxy; the simulated ``capacity_kg`` decides).
    """

    certified: bool = False
    failed: tuple[str, ...] = ()
    warnings: tuple[str, ...] = ()
    residual: float = float("nan")
    force_ratio: float = float("nan")
    torque_ratio: float = float("nan")
    signed_distances: tuple[float, float, float] = (float("nan"),) * 3
    pad_penetrations: tuple[float, float, float] = (float("nan"),) * 3
    pad_offsets: tuple[float, float, float] = (float("nan"),) * 3
    hand_clearance: float = float("nan")
    approach_clearance: float = float("nan")
    pyramid_mu: float = float("nan")
    critical_mu: float = float("nan")
    load: tuple[str, ...] = ()
    assumed_mass: float = float("nan")
    max_normal_force: float = float("nan")
    max_joint_torque: float = float("nan")
    support_gaps: tuple[float, float, float] = (float("nan"),) * 3
    capacity_kg: float = float("nan")
    push_capacity_kg: float = float("nan")
    required_kg: float = float("nan")
    analytic_capacity_kg: float = float("nan")


@dataclass(frozen=True)
class GraspPlan:
    """A fully specified three-finger grasp.

    Attributes:
        q: (nq,) hand configuration in its hand's layout (the 6 wrist entries first; nq = 22
            for the Allegro and the LEAP hand, :class:`~dexgrasp_env.hand.HandSpec`).
        contacts: (3, 3) planned contact points on the object surface, world frame (m), ordered
            (thumb, index, middle); all NaN when unknown (a partly non-finite array is refused).
        normals: (3, 3) outward unit surface normals at the contacts, world frame (same rule).
        forces: (3, 3) planned forces the hand applies to the object (N), world frame; zeros ask
            the executor for its default squeeze.
        fingers: which hand finger takes each contact (default ``("th", "ff", "mf")``, the
            grasping fingers' names of every shipped hand).
        certificate: constraint satisfaction of the plan.
        planner: name of the planner that produced it.
        pregrasp: (nq,) where the executor starts (see :mod:`dexgrasp_env.hand.approach`); None
            = the executor's default (wrist backed off along the palm normal, hand open).
        metadata: free-form facts about how the plan was made (JSON-ready values).
    """

    q: np.ndarray
    contacts: np.ndarray = field(default_factory=lambda: np.full((3, 3), np.nan))
    normals: np.ndarray = field(default_factory=lambda: np.full((3, 3), np.nan))
    forces: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))
    fingers: tuple[str, str, str] = GRASP_FINGERS
    certificate: Certificate = field(default_factory=Certificate)
    planner: str = "unknown"
    pregrasp: np.ndarray | None = None
    metadata: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        q = np.asarray(self.q)
        if q.ndim != 1 or q.shape[0] <= N_WRIST:
            raise InvalidArgumentError(f"q must have shape (nq,) with nq > {N_WRIST} (wrist, then "
                                       f"fingers), got {q.shape}")
        object.__setattr__(self, "q", _array("q", self.q, q.shape))
        if self.pregrasp is not None:
            object.__setattr__(self, "pregrasp", _array("pregrasp", self.pregrasp, q.shape))
        for name in ("contacts", "normals"):
            arr = np.array(getattr(self, name), dtype=np.float64)
            if arr.shape != (3, 3):
                raise InvalidArgumentError(f"{name} must have shape (3, 3), got {arr.shape}")
            if not (np.isfinite(arr).all() or np.isnan(arr).all()):
                raise InvalidArgumentError(f"{name} must be finite, or all NaN when unknown; got "
                                           f"{arr.tolist()}")
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        object.__setattr__(self, "forces", _array("forces", self.forces, (3, 3)))
        if sorted(self.fingers) != sorted(GRASP_FINGERS):
            raise InvalidArgumentError(
                f"fingers must be a permutation of {GRASP_FINGERS}, got {self.fingers!r}"
            )

    def action(self) -> dict[str, np.ndarray]:
        """The env action: ``{"q": (nq,) float32, "contact_forces": (3, 3) float32}``, plus
        ``"pregrasp_q"`` (nq,) float32 when the plan carries its pre-grasp.

        ``contact_forces`` rows are reordered to the env's fixed (thumb, index, middle) order.
        """
        order = [self.fingers.index(f) for f in GRASP_FINGERS]
        out = {
            "q": self.q.astype(np.float32),
            "contact_forces": self.forces[order].astype(np.float32),
        }
        if self.pregrasp is not None:
            out["pregrasp_q"] = self.pregrasp.astype(np.float32)
        return out


__all__ = ["Certificate", "GraspPlan"]
