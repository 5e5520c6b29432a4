"""A grasp plan: what planners return and what the env and the robot pipeline execute."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.hand.layout import GRASP_FINGERS, NQ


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
    """How well a plan satisfies the paper's physical constraints.

    Attributes:
        residual: the wrench-closure QP objective (moment rows scaled as documented in
            :mod:`dexgrasp_env.grasp.forces`); 0 for an exactly balanced grasp. NaN if unknown.
        force_ratio: ``|sum f_i| / mean |f_i| * 100`` (percent), as in the paper's Table 2.
        torque_ratio: ``|sum p_i x f_i| / mean |p_i x f_i| * 100`` (percent).
        signed_distances: (3,) signed distance of each planned pad point to the object (m,
            negative inside), thumb, index, middle; the paper's band is [-6.8, -3.2] mm.
    """

    residual: float = float("nan")
    force_ratio: float = float("nan")
    torque_ratio: float = float("nan")
    signed_distances: tuple[float, float, float] = (float("nan"),) * 3


@dataclass(frozen=True)
class GraspPlan:
    """A fully specified three-finger grasp.

    Attributes:
        q: (22,) hand configuration (design convention, see :mod:`dexgrasp_env.hand.layout`).
        contacts: (3, 3) planned contact points on the object surface, world frame (m), ordered
            (thumb, index, middle).
        normals: (3, 3) outward unit surface normals at the contacts, world frame.
        forces: (3, 3) planned forces the hand applies to the object (N), world frame; zeros ask
            the executor for its default squeeze.
        fingers: which hand finger takes each contact (default ``("th", "ff", "mf")``).
        certificate: constraint satisfaction of the plan.
        planner: name of the planner that produced it.
    """

    q: np.ndarray
    contacts: np.ndarray = field(default_factory=lambda: np.full((3, 3), np.nan))
    normals: np.ndarray = field(default_factory=lambda: np.full((3, 3), np.nan))
    forces: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))
    fingers: tuple[str, str, str] = GRASP_FINGERS
    certificate: Certificate = field(default_factory=Certificate)
    planner: str = "unknown"

    def __post_init__(self) -> None:
        object.__setattr__(self, "q", _array("q", self.q, (NQ,)))
        for name in ("contacts", "normals"):
            arr = np.array(getattr(self, name), dtype=np.float64)
            if arr.shape != (3, 3):
                raise InvalidArgumentError(f"{name} must have shape (3, 3), got {arr.shape}")
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        object.__setattr__(self, "forces", _array("forces", self.forces, (3, 3)))
        if sorted(self.fingers) != sorted(GRASP_FINGERS):
            raise InvalidArgumentError(
                f"fingers must be a permutation of {GRASP_FINGERS}, got {self.fingers!r}"
            )

    def action(self) -> dict[str, np.ndarray]:
        """The env action: ``{"q": (22,) float32, "contact_forces": (3, 3) float32}``.

        ``contact_forces`` rows are reordered to the env's fixed (thumb, index, middle) order.
        """
        order = [self.fingers.index(f) for f in GRASP_FINGERS]
        return {
            "q": self.q.astype(np.float32),
            "contact_forces": self.forces[order].astype(np.float32),
        }


__all__ = ["Certificate", "GraspPlan"]
