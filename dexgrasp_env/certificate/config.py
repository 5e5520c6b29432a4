"""``CertificateConfig``: every threshold of the grasp certificate, in one frozen dataclass.

Which object set each default was chosen on is stated in docs/certificate.md ("Where each
constant comes from"); none was chosen on the evaluation objects.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field, replace
from dataclasses import fields as dataclass_fields
from typing import Any

from dexgrasp_env.certificate.capacity import CAPACITY_PROTOCOLS
from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.hand import HandSpec, resolve_hand
from dexgrasp_env.hand.layout import PAD_BAND
from dexgrasp_env.sim.presets import preset_friction
from dexgrasp_env.validation import check_positive

LOAD_CASES = ("lift", "push", "dexgraspbench")
"""Analytic load cases of the squeeze QP (each total force inside its simulator's pyramid):

- ``lift``: the design payload's weight plus the lift's acceleration, default physics;
- ``push``: pushes of ``push_accel`` x the design payload along +-x, +-y, +-z, default physics;
- ``dexgraspbench``: DexGraspBench's tests (friction ``dexgraspbench_friction``, the object at
  ``dexgraspbench_mass``, whatever its real mass): six pushes of that mass x 10 m/s^2 and its
  tabletop lift.

The design payload is the stated mass x ``payload_margin``, or the top of ``payload_levels`` when
no mass is stated (:meth:`dexgrasp_env.certificate.Certifier.design_mass`)."""
CHECKS = ("limits", "pad_penetration", "pad_offset", "clearance", "support", "wrench", "load", "approach")
"""The certificate's analytic checks (each may gate, :attr:`CertificateConfig.gates`)."""
FALLBACK_SQUEEZES = ("executor", "scaled")
"""What a plan commands when no balanced squeeze exists inside the pyramids (the squeeze QP is
infeasible): ``executor``, no forces (the executor's fixed default squeeze,
``ExecutionConfig.default_force``); ``scaled``, that default squeeze's direction as the plan's
forces, which the executor scales up to the finger actuators' range like any plan's."""
CAPACITY_SEARCHES = ("bisect", "required")
"""How a capacity is searched when a mass is stated: ``bisect`` the payload ladder (the capacity
to a ladder level); ``required`` tests only the required payload (one simulation per protocol:
the verdict is the bisection's, and the planners return the first plan that holds a stated mass,
as the dataset keeps every record that does). With the mass unknown the ladder is always
bisected (the planners prefer the stronger grasp), and so is an exhaustive certification (the
calibration data)."""
LEGACY_FIELDS = {"f_min": "squeeze_min", "f_max": "squeeze_max", "pad_depth": "pad_penetration"}
"""Field names of stored certificate dicts written before issue 21 -> today's names (``f_min`` /
``f_max`` were the squeeze's bounds, ``pad_depth`` the penetration band; docs/conventions.md)."""
LEGACY_CHECKS = {"pad_depth": "pad_penetration"}
"""Check names of stored gates and certificates written before issue 21 -> today's names."""
LEGACY_TERMS = {"mu": "pyramid_mu", "pad_depths": "pad_penetrations"}
"""Term names of stored :class:`~dexgrasp_env.Certificate` dicts (benchmark trial files) written
before issue 21 -> today's names."""
DEFAULT_PAYLOADS = (0.05, 0.1, 0.2, 0.35, 0.5, 0.7, 1.0)
"""kg: the payload ladder a capacity is searched on (the dev set's masses span 0.03-0.8 kg)."""


@dataclass(frozen=True)
class CertificateConfig:
    """Thresholds of :class:`dexgrasp_env.certificate.Certifier` (SI units).

    The defaults are the Allegro hand's; :meth:`for_hand` gives another hand's
    ``pad_penetration`` (its pad band, negated) and ``squeeze_min`` / ``squeeze_max`` (the squeeze
    its servos deliver). A dict stored before issue 21 (``f_min``, ``f_max``, ``pad_depth``) is
    read by :meth:`from_parameters`.

    Attributes:
        default_friction, dexgraspbench_friction: the tangential friction of the simulators'
            elliptic cones (default: what the ``default`` and ``dexgraspbench`` physics presets
            set, 1.0 and 0.6).
        friction_margin: the squeeze QP uses the square pyramid inscribed in each simulator's
            cone (``friction / sqrt(2)``) shrunk by this factor (:meth:`inscribed_mu`;
            :attr:`pyramid_mu` is the smallest over the simulators the load cases name).
        closure_margin: the ``wrench`` screen asks the three contacts to be force-closed (exact
            test) at ``closure_margin x pyramid_mu``; a cheap, permissive screen in front of the
            simulated capacity, which decides.
        squeeze_min, squeeze_max: normal force bounds (N, pushing into the object) of the
            commanded squeeze (the hand's :attr:`~dexgrasp_env.hand.HandSpec.squeeze_force`).
        fallback_squeeze: one of :data:`FALLBACK_SQUEEZES`.
        torque_margin: fraction of each finger actuator's force range that the squeeze QP's
            joint torques ``J^T f`` may use (the executor scales the squeeze up to the range).
        pad_penetration: accepted penetration [min, max] (m, positive inside) of each grasping
            pad geom into the object (the ``pad_penetration`` check): the compliant pad band (the
            hand's ``pad_band``, which is negative inside, negated).
        max_pad_offset: largest distance (m) from a pad geom's deepest point to its planned
            contact point.
        clearance: smallest distance (m) every other hand geom keeps from the object and the
            table, and the pads from the table, at the grasp.
        approach_clearance: the same along the approach path (pads exempt from the object only
            on the close segment).
        support_lateral, support_near, support_gap: on an observed model, the observed points
            within ``support_near`` (m) of each pad's contact normal (or, where there are none,
            within ``support_lateral`` m) must include one no deeper than ``support_gap`` (m)
            below the contact (``support``: the cloud shows surface there;
            :mod:`dexgrasp_env.certificate.support`). 0 <= ``support_near`` <= ``support_lateral``;
            ``support_near`` = 0: the wide radius alone.
        capacity: the protocols whose payload capacity is simulated (``lift``,
            ``six_direction``); a certified plan holds the required payload through each.
        payload_levels: the payload ladder (kg) capacities are searched on.
        payload_margin: a stated mass m must be held at ``payload_margin x m`` (the simulator's
            outcome flips for a few percent of grasps between nearby conditions).
        capacity_search: how many payloads a capacity simulates when a mass is stated (see
            :data:`CAPACITY_SEARCHES`): ``required`` (the default) only the required payload
            (the verdict is the bisection's; the capacity is then the required payload or 0);
            ``bisect`` the ladder and the required payload by bisection. With the mass unknown,
            and in an exhaustive certification (the calibration data), the ladder is always
            bisected. A capacity is always the largest tested payload that held: a lower bound
            of what the grasp holds. Not a threshold: a speed setting (docs/certificate.md).
        formation_mass: the model's mass (kg) while the capacity simulation forms the grasp.
        load: the squeeze QP's analytic load cases (see :data:`LOAD_CASES`), tried in full, then
            without ``lift`` and ``push``, then with none (the squeeze alone).
        gates: the analytic checks that reject a plan before its capacity is simulated (the
            others are reported as warnings; every check name of the module docstring of
            :mod:`dexgrasp_env.certificate.certify` may gate). Default: ``limits`` (a joint
            target out of range is clipped, so the simulation would not run the plan's ``q``)
            and ``support`` (the simulation runs on the model, which the cloud must show);
            chosen on the development set (docs/certificate.md).
        gravity: m/s^2; lift_accel: the lift's largest upward acceleration (m/s^2); load_factor:
            safety factor on every analytic load; push_accel: the push tests' acceleration
            (m/s^2); dexgraspbench_mass: the mass DexGraspBench gives every object (kg).
        backoffs: candidate pre-grasp distances (m), tried in order; preshapes: candidate finger
            openings (fractions), tried in order; path_samples: configurations per segment.
    """

    default_friction: float = field(default_factory=lambda: preset_friction("default"))
    dexgraspbench_friction: float = field(default_factory=lambda: preset_friction("dexgraspbench"))
    friction_margin: float = 0.9
    closure_margin: float = 1.0
    squeeze_min: float = 3.0
    squeeze_max: float = 15.0
    fallback_squeeze: str = "scaled"
    torque_margin: float = 1.0
    pad_penetration: tuple[float, float] = (-PAD_BAND[1], -PAD_BAND[0])
    max_pad_offset: float = 0.012
    clearance: float = 0.0
    approach_clearance: float = 0.002
    support_lateral: float = 0.015
    support_near: float = 0.005
    support_gap: float = 0.0035
    capacity: tuple[str, ...] = ("lift",)
    payload_levels: tuple[float, ...] = DEFAULT_PAYLOADS
    payload_margin: float = 1.2
    capacity_search: str = "required"
    formation_mass: float = 0.1
    load: tuple[str, ...] = ("lift", "dexgraspbench")
    gates: tuple[str, ...] = ("limits", "support")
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
                     "closure_margin", "squeeze_min", "squeeze_max", "torque_margin", "max_pad_offset",
                     "support_lateral", "support_gap", "payload_margin", "formation_mass", "gravity",
                     "load_factor", "push_accel", "dexgraspbench_mass"):
            check_positive(name, getattr(self, name))
        check_positive("lift_accel", self.lift_accel, allow_zero=True)
        check_positive("support_near", self.support_near, allow_zero=True)
        if self.support_near > self.support_lateral:
            raise InvalidArgumentError(f"support_near {self.support_near} m must not exceed support_lateral "
                                       f"{self.support_lateral} m (the wide radius is the fallback)")
        check_positive("path_samples", self.path_samples, integer=True)
        if self.squeeze_min >= self.squeeze_max:
            raise InvalidArgumentError(f"squeeze_min {self.squeeze_min} N must be below squeeze_max "
                                       f"{self.squeeze_max} N")
        lo, hi = self.pad_penetration
        if not 0.0 <= lo < hi:
            raise InvalidArgumentError(f"pad_penetration must be [min, max] m, positive inside, with "
                                       f"0 <= min < max, got {self.pad_penetration}")
        _choices("load case", self.load, LOAD_CASES)
        _choices("capacity protocol", self.capacity, CAPACITY_PROTOCOLS)
        _choices("gating check", self.gates, CHECKS)
        _choices("capacity search", (self.capacity_search,), CAPACITY_SEARCHES)
        _choices("fallback squeeze", (self.fallback_squeeze,), FALLBACK_SQUEEZES)
        levels = [float(x) for x in self.payload_levels]
        if not levels or levels != sorted(set(levels)) or levels[0] <= 0:
            raise InvalidArgumentError(f"payload_levels must be distinct masses > 0 kg in ascending "
                                       f"order, got {self.payload_levels}")
        if not self.backoffs or not self.preshapes:
            raise InvalidArgumentError("backoffs and preshapes must each list at least one candidate")

    @classmethod
    def for_hand(cls, hand: str | HandSpec | None, base: CertificateConfig | None = None,
                 **overrides: Any) -> CertificateConfig:
        """``base`` (default: the defaults) with ``hand``'s pad band and squeeze force bounds,
        then ``overrides``; for the Allegro hand the defaults themselves."""
        spec = resolve_hand(hand)
        lo, hi = spec.pad_band
        fields = {"pad_penetration": (-hi, -lo), "squeeze_min": spec.squeeze_force[0],
                  "squeeze_max": spec.squeeze_force[1]}
        return replace(base or cls(), **{**fields, **overrides})

    @classmethod
    def from_parameters(cls, params: Mapping[str, Any]) -> CertificateConfig:
        """The config of a stored dict (:meth:`parameters`, e.g. ``meta/info.json``'s
        ``certificate``): lists become tuples, and the names stored before issue 21
        (:data:`LEGACY_FIELDS`, :data:`LEGACY_CHECKS`) today's (:func:`current_parameters`).

        Raises:
            InvalidArgumentError: an old and a new name of one field both given, or an unknown
                field (naming the valid ones).
        """
        fields = current_parameters(params)
        valid = sorted(f.name for f in dataclass_fields(cls))
        unknown = sorted(set(fields) - set(valid))
        if unknown:
            raise InvalidArgumentError(f"unknown certificate field(s) {unknown}; valid fields: "
                                       f"{', '.join(valid)}")
        return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in fields.items()})

    def inscribed_mu(self, friction: float) -> float:
        """The pyramid coefficient used inside an elliptic cone of ``friction``:
        ``friction_margin x friction / sqrt(2)``."""
        return self.friction_margin * friction / math.sqrt(2.0)

    @property
    def pyramid_mu(self) -> float:
        """The certificate's pyramid coefficient, of the squeeze and the wrench screen: the
        smallest :meth:`inscribed_mu` of the simulators the load cases name (the default
        physics', and DexGraspBench's with the ``dexgraspbench`` case: a plan is exported to its
        evaluator too); 0.38 by default."""
        frictions = [self.default_friction]
        if "dexgraspbench" in self.load:
            frictions.append(self.dexgraspbench_friction)
        return self.inscribed_mu(min(frictions))

    @property
    def min_payload(self) -> float:
        """The lightest payload (kg) a certified plan holds when no mass is stated."""
        return float(self.payload_levels[0])

    def parameters(self) -> dict[str, Any]:
        """JSON-ready dict of every field (recorded in dataset metadata)."""
        return {k: list(v) if isinstance(v, tuple) else v for k, v in asdict(self).items()}


def current_parameters(params: Mapping[str, Any]) -> dict[str, Any]:
    """``params`` (a stored certificate dict) under today's names: the keys of
    :data:`LEGACY_FIELDS` renamed and the check names of :data:`LEGACY_CHECKS` in ``gates``;
    nothing else changes (values, missing and unknown keys), so two stored dicts compare equal
    exactly when they name the same thresholds.

    Raises:
        InvalidArgumentError: an old name and its new name both given.
    """
    out = dict(params)
    for old, new in LEGACY_FIELDS.items():
        if old in out:
            if new in out:
                raise InvalidArgumentError(f"certificate parameters give both {old!r} (the name "
                                           f"before issue 21) and {new!r}; give only {new!r}")
            out[new] = out.pop(old)
    if isinstance(out.get("gates"), (list, tuple)):
        gates = [LEGACY_CHECKS.get(g, g) for g in out["gates"]]
        out["gates"] = gates if isinstance(out["gates"], list) else tuple(gates)
    return out


def current_terms(certificate: Mapping[str, Any]) -> dict[str, Any]:
    """A stored :class:`~dexgrasp_env.Certificate` dict (e.g. a benchmark trial file's
    ``plan["certificate"]``) under today's names: the keys of :data:`LEGACY_TERMS` renamed (when
    the new one is absent) and the check names of :data:`LEGACY_CHECKS` in ``failed`` and
    ``warnings``."""
    out = dict(certificate)
    for old, new in LEGACY_TERMS.items():
        if old in out and new not in out:
            out[new] = out.pop(old)
    for key in ("failed", "warnings"):
        if isinstance(out.get(key), (list, tuple)):
            out[key] = [LEGACY_CHECKS.get(c, c) for c in out[key]]
    return out


def _choices(kind: str, values: tuple[str, ...], valid: tuple[str, ...]) -> None:
    bad = [v for v in values if v not in valid]
    if bad:
        raise InvalidArgumentError(f"unknown {kind} {bad[0]!r}; valid choices: {', '.join(valid)}")


__all__ = ["CAPACITY_SEARCHES", "CHECKS", "DEFAULT_PAYLOADS", "FALLBACK_SQUEEZES", "LEGACY_CHECKS",
           "LEGACY_FIELDS", "LEGACY_TERMS", "LOAD_CASES", "CertificateConfig", "current_parameters",
           "current_terms"]
