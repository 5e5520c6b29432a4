"""``CertificateConfig``: every threshold of the grasp certificate, in one frozen dataclass."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.hand.layout import PAD_BAND
from dexgrasp_env.sim.presets import preset_friction
from dexgrasp_env.validation import check_positive

LOAD_CASES = ("lift", "push", "dexgraspbench")
"""What a certified squeeze must carry (each total force inside its simulator's friction pyramid):

- ``lift``: the object's weight plus the lift's acceleration, in the default physics (friction
  ``default_friction``);
- ``push``: pushes of ``push_accel`` x mass along +-x, +-y, +-z with gravity off (our
  ``six_direction`` at the real mass), in the default physics;
- ``dexgraspbench``: DexGraspBench's tests (friction ``dexgraspbench_friction``, the object at
  ``dexgraspbench_mass``): its six pushes of that mass x 10 m/s^2, and its tabletop lift (the same
  force as gravity plus the lift's acceleration)."""


@dataclass(frozen=True)
class CertificateConfig:
    """Thresholds of :class:`dexgrasp_env.certificate.Certifier` (SI units).

    Attributes:
        default_friction, dexgraspbench_friction: the tangential friction of the simulators'
            elliptic cones (default: what the ``default`` and ``dexgraspbench`` physics presets
            set, 1.0 and 0.6).
        friction_margin: each check uses the square pyramid inscribed in its simulator's cone
            (``mu = friction / sqrt(2)``) shrunk by this factor.
        closure_margin: the ``wrench`` check asks the three contacts to be wrench-feasible
            (force closure, exact test) at ``closure_margin x mu``: the grasp must resist
            every wrench with this fraction of the friction the simulator offers (so the
            certificate's ``critical_mu`` is at most ``closure_margin x mu``). 0.5, because the
            point-contact load model under-predicts the friction MuJoCo's compliant contacts
            use: before each lift failure of 147 certified records one pad's elliptic cone was
            saturated (torsion often most of it) while the model's totals used 20-60 % of it;
            a grasp that needs little friction to close is what kept them (docs/certificate.md,
            "Friction margin"). 1 = the former check at ``mu``.
        f_min: smallest normal force (N) of the commanded squeeze (3 N: with 1 N, 9 of 16
            certified records of a 120-record sample lifted; with 3 N, 15 of 17).
        f_max: largest normal force (N) of any contact in any load case.
        torque_margin: fraction of each finger actuator's force range (read from the model)
            that the joint torques ``J^T f`` may use.
        pad_depth: accepted penetration [min, max] (m, positive inside) of each grasping pad geom
            into the object: the compliant pad band.
        max_pad_offset: largest distance (m) from a pad geom's deepest point to its planned
            contact point.
        clearance: smallest distance (m) every other hand geom keeps from the object and the
            table, and the pads from the table, at the grasp.
        approach_clearance: the same along the approach path (pads exempt from the object only
            on the close segment).
        load: the load cases the forces must carry (see :data:`LOAD_CASES`).
        gravity: m/s^2; lift_accel: the lift's largest upward acceleration (m/s^2; the
            executor's min-jerk lift of 0.4 m in 2 s peaks near 0.6); load_factor: safety factor
            on every load; push_accel: the push tests' acceleration (m/s^2);
            dexgraspbench_mass: the mass DexGraspBench gives every object (kg).
        backoffs: candidate pre-grasp distances (m), tried in order; preshapes: candidate finger
            openings (fractions), tried in order; path_samples: configurations per segment.
    """

    default_friction: float = field(default_factory=lambda: preset_friction("default"))
    dexgraspbench_friction: float = field(default_factory=lambda: preset_friction("dexgraspbench"))
    friction_margin: float = 0.9
    closure_margin: float = 0.5
    f_min: float = 3.0
    f_max: float = 15.0
    torque_margin: float = 0.8
    pad_depth: tuple[float, float] = (-PAD_BAND[1], -PAD_BAND[0])
    max_pad_offset: float = 0.012
    clearance: float = 0.0
    approach_clearance: float = 0.002
    load: tuple[str, ...] = ("lift", "dexgraspbench")
    gravity: float = 9.81
    lift_accel: float = 1.0
    load_factor: float = 1.2
    push_accel: float = 10.0
    dexgraspbench_mass: float = 0.1
    backoffs: tuple[float, ...] = (0.06,)
    preshapes: tuple[float, ...] = (1.0, 0.5)
    path_samples: int = 10

    def __post_init__(self) -> None:
        for name in ("default_friction", "dexgraspbench_friction", "friction_margin",
                     "closure_margin", "f_min", "f_max", "torque_margin", "max_pad_offset",
                     "gravity", "load_factor", "push_accel", "dexgraspbench_mass"):
            check_positive(name, getattr(self, name))
        check_positive("lift_accel", self.lift_accel, allow_zero=True)
        check_positive("path_samples", self.path_samples, integer=True)
        if self.f_min >= self.f_max:
            raise InvalidArgumentError(f"f_min {self.f_min} N must be below f_max {self.f_max} N")
        lo, hi = self.pad_depth
        if not 0.0 <= lo < hi:
            raise InvalidArgumentError(f"pad_depth must be [min, max] with 0 <= min < max m, got {self.pad_depth}")
        bad = [c for c in self.load if c not in LOAD_CASES]
        if bad:
            raise InvalidArgumentError(f"unknown load case {bad[0]!r}; valid choices: {', '.join(LOAD_CASES)}")
        if not self.backoffs or not self.preshapes:
            raise InvalidArgumentError("backoffs and preshapes must each list at least one candidate")

    def pyramid_mu(self, friction: float) -> float:
        """The pyramid coefficient used inside an elliptic cone of ``friction``."""
        return self.friction_margin * friction / math.sqrt(2.0)

    @property
    def mu(self) -> float:
        """The pyramid coefficient of the squeeze and the wrench test: the smallest of the load
        cases' (the squeeze acts in every simulator the cases name)."""
        frictions = [self.default_friction] if set(self.load) - {"dexgraspbench"} or not self.load else []
        if "dexgraspbench" in self.load:
            frictions.append(self.dexgraspbench_friction)
        return self.pyramid_mu(min(frictions))

    def parameters(self) -> dict[str, Any]:
        """JSON-ready dict of every field (recorded in dataset metadata)."""
        return {k: list(v) if isinstance(v, tuple) else v for k, v in asdict(self).items()}


__all__ = ["LOAD_CASES", "CertificateConfig"]
