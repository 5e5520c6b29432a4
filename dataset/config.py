"""``GenerateConfig``: every parameter of a dataset generation run (stored in meta/info.json)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import Any

from dexgrasp_env.certificate import CertificateConfig
from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.hand import DEFAULT_HAND, HandSpec, hand_name, resolve_hand
from dexgrasp_env.objects.loader import MESH_DENSITY


DATASET_CLOSURE_MARGIN = 4.0
"""The dataset certificate's ``closure_margin``: its ``wrench`` gate asks for force closure at
4 x ``pyramid_mu``. Chosen on the dev records of ``bench_certificate.py`` (2026-12-24,
docs/certificate.md): since a plan without a balanced squeeze squeezes with the fingers' range
(``fallback_squeeze="scaled"``), closure at the whole pyramid (1.0) rejected 143 of 330 dev
records, and 58 of them lifted. At 4.0, dev dataset-mode precision is 1.000 (lift) and 0.993
(six_direction), against 1.000 and 0.990 at 1.0, and recall 0.766 and 0.777 against 0.503 and
0.559."""


def dataset_certificate(hand: str | HandSpec | None = None) -> CertificateConfig:
    """The certificate dataset records must pass: the record's true mass held, with the payload
    margin, through the simulated ``lift`` and the ``six_direction`` pushes (a record is replayed
    under every protocol, so it must hold under each); force closure gates too, at
    :data:`DATASET_CLOSURE_MARGIN` x ``pyramid_mu`` (docs/certificate.md). ``hand`` (default:
    the default hand) gives the pad band and the squeeze force bounds
    (:meth:`CertificateConfig.for_hand`). Each protocol
    simulates only the required payload (``capacity_search="required"``: a record needs the
    verdict, and one simulation per protocol is a third of the bisection's); a ``--no-certify``
    run, the calibration data, still bisects every capacity."""
    return CertificateConfig.for_hand(hand, capacity=("lift", "six_direction"),
                                      gates=("limits", "support", "wrench"),
                                      closure_margin=DATASET_CLOSURE_MARGIN,
                                      capacity_search="required")


@dataclass(frozen=True)
class GenerateConfig:
    """Generation parameters (SI units).

    Attributes:
        rest_poses: rest poses per object (the most frequent ones of the drop simulation).
        n_drops: drops simulated per object to find rest poses.
        points: Poisson-disk candidate contacts per rest pose (before table removal).
        table_tol: a point with world z <= this (m) touches the table and is removed.
        mu: the paper's friction pyramid coefficient of the exhaustive wrench-closure test and
            the internal-force QP (unitless; the certificate has its own, ``pyramid_mu``).
        f_min: the internal-force QP's minimum normal force (N, pushing into the object; the
            certificate's squeeze bounds are ``squeeze_min`` / ``squeeze_max``).
        pad_depth: IK target depth of the pad site below the contact, along -normal (m, positive
            inside); None:
            the hand's (Allegro 4 mm: keeps the pad capsule itself, deeper than its site when
            tilted, in the band).
        pad_band: accepted pad signed distance [d_min, d_max] (m, negative inside); None: the
            hand's.
        ik_tol: accepted distance from each pad to its target (m); None: the hand's (1 mm).
        ik_iters: Levenberg-Marquardt iterations of the batched IK.
        normal_weight: weight (unitless) of the IK's soft pad-normal residual that turns each
            pad against its contact normal (see ``HandKinematics.solve_ik``); 0 = positions
            only. Why 1.0: docs/dataset.md, "How the pipeline's constants were chosen".
        seeds_per_grasp: wrist seeds tried per (triplet, finger assignment).
        seed_clearance: seeds whose palm or proximal links penetrate the object or table deeper
            than this (m) are skipped before the IK.
        batch: finger assignments per IK batch.
        max_grasps_per_pose: cap on records per rest pose (seeded subsample); None = all.
        seed: run seed; each task's streams derive from (seed, object, pose).
        hand: the hand, a registered name (``dexgrasp_env.list_hands()``; stored as its
            registered name, so ``"builtin"`` becomes ``"allegro"``); physics: scene physics preset.
        mesh_density: density (kg/m^3) given to objects loaded from mesh paths.
        max_payload_kg: the records' certificate holds the object's true mass, but at most this
            many kg (each x the certificate's ``payload_margin``): a hand that cannot hold a heavy
            object at every rest pose still gets that pose's strongest grasp shapes
            (:meth:`payload_kg`); None: always the true mass. Default 0.1 kg, the payload
            DexGraspBench's evaluator gives every object; chosen on the training objects
            (docs/dataset.md, "Coverage").
        min_finger_gap, max_finger_gap: index-middle contact distance bounds (m) of the
            candidate pruning; max_thumb_reach: thumb-finger contact distance bound (m) (None:
            the hand's reach numbers);
            min_contact_height: contacts at most this high above the table (m) are pruned
            (see :mod:`dexgrasp_dataset.pipeline.candidates`).
        seed_swing_deg: swings (deg) of each fitted wrist seed about the thumb-to-fingers
            axis; seed_curl: flexion scales of the nominal postures; seed_direction_weight:
            lever (m) of the pad-normal correspondences of the seed fit
            (see :mod:`dexgrasp_dataset.pipeline.wrist_seeds`).
        check_margin: safety margin (m) inside the IK tolerance and the pad band, so that a
            record still verifies after its float32 round trip.
        reach_samples, reach_seed: size and seed of the hand's pad-triangle table
            (:mod:`dexgrasp_dataset.pipeline.reach`); reach_max_distance: assignments whose
            descriptor distance to the table exceeds this are pruned before the IK (an empirical
            rule, docs/dataset.md; None keeps all); reach_bin: within each chunk of ``reach_chunk`` assignments
            of the seeded order, assignments go to the IK by distance bins of this width (nearest
            first, the seeded order within a bin).
        parts_per_pose: each (object, rest pose) runs as this many tasks, each on its share of
            the candidate order's chunks, of the cap and of the budgets, merged into the pose's
            one shard (:mod:`dexgrasp_dataset.run.parts`): more tasks than workers keep every
            worker busy to the end. The records depend on it, never on the worker count.
        max_ik_attempts: per-task budget of IK attempts (one assignment from one wrist seed);
            a task that spends it stops with the reason recorded in its counts (None: no
            budget); hopeless_attempts: a task that has kept no record after this many IK
            attempts stops (None: never); max_candidates: only the first this many
            assignments of the seeded order are used (None: all; bounded audits).
        certify: keep only records whose :class:`~dexgrasp_env.certificate.Certifier`
            certificate holds; False keeps every kinematically feasible record (the paper's
            dataset), each still with its certificate (``certified``, ``failed`` and every term)
            when ``certificates`` is on.
        certificates: compute and store every record's certificate (its forces become the
            squeeze QP's and it carries the certificate's pre-grasp); False (only with
            ``certify`` False) stores the bare kinematic records with their internal-force QP
            forces, without simulating anything.
        certificate: the certificate's thresholds (also accepted as a dict, as stored in
            ``meta/info.json``, including one stored before issue 21 with its old names:
            :meth:`CertificateConfig.from_parameters`); default :func:`dataset_certificate` of
            the hand.
        camera_clouds: fused 4-camera clouds rendered per (object, rest pose) the way
            DexGrasp-v0 observes, under seeded yaws and shifts (``clouds-<object>-<pose>.parquet``,
            :mod:`dexgrasp_dataset.run.camera_clouds`); 0 = none. They do not change the grasp
            records, so this is not among :meth:`parameters` (the clouds' own settings are in
            ``meta/camera_clouds.json``).
    """

    rest_poses: int = 4
    n_drops: int = 24
    points: int = 256
    table_tol: float = 0.003
    mu: float = 0.5
    f_min: float = 1.0
    pad_depth: float | None = None
    pad_band: tuple[float, float] | None = None
    ik_tol: float | None = None
    ik_iters: int = 20
    normal_weight: float = 1.0
    seeds_per_grasp: int = 4
    seed_clearance: float = 0.005
    batch: int = 1024
    max_grasps_per_pose: int | None = None
    seed: int = 0
    hand: str = DEFAULT_HAND
    physics: str = "default"
    mesh_density: float = MESH_DENSITY
    max_payload_kg: float | None = 0.1
    min_finger_gap: float = 0.015
    max_finger_gap: float | None = None
    max_thumb_reach: float | None = None
    min_contact_height: float = 0.008
    seed_swing_deg: tuple[float, ...] = (0.0, -25.0, 25.0)
    seed_curl: tuple[float, ...] = (1.0, 0.7, 1.25)
    seed_direction_weight: float = 0.3
    check_margin: float = 1e-5
    reach_samples: int = 30000
    reach_seed: int = 0
    reach_max_distance: float | None = 4.0
    reach_bin: float = 1.0
    reach_chunk: int = 16384
    parts_per_pose: int = 1
    max_ik_attempts: int | None = 12000
    hopeless_attempts: int | None = 4000
    max_candidates: int | None = None
    certify: bool = True
    certificates: bool = True
    certificate: CertificateConfig | None = None
    camera_clouds: int = 0

    def __post_init__(self) -> None:
        self._hand_defaults()
        if isinstance(self.certificate, Mapping):
            object.__setattr__(self, "certificate", CertificateConfig.from_parameters(self.certificate))
        if self.certify and not self.certificates:
            raise InvalidArgumentError("certify=True needs certificates=True (a record is kept "
                                       "only when its certificate holds)")
        if not isinstance(self.certificate, CertificateConfig):
            raise InvalidArgumentError(
                f"certificate must be a CertificateConfig or its dict, got {type(self.certificate).__name__}")
        for name in ("rest_poses", "n_drops", "ik_iters", "seeds_per_grasp", "batch",
                     "reach_samples", "reach_chunk", "parts_per_pose"):
            if int(getattr(self, name)) < 1:
                raise InvalidArgumentError(f"{name} must be >= 1, got {getattr(self, name)}")
        if self.points < 8:
            raise InvalidArgumentError(f"points must be >= 8, got {self.points}")
        if not self.normal_weight >= 0:
            raise InvalidArgumentError(f"normal_weight must be >= 0, got {self.normal_weight}")
        if self.mu <= 0 or self.f_min <= 0 or self.ik_tol <= 0:
            raise InvalidArgumentError(
                f"mu, f_min, ik_tol must be > 0, got {self.mu}, {self.f_min}, {self.ik_tol}")
        lo, hi = self.pad_band
        if not lo < -self.pad_depth < hi <= 0:
            raise InvalidArgumentError(
                f"pad_band {self.pad_band} m must bracket -pad_depth = {-self.pad_depth} m")
        if not self.reach_bin > 0:
            raise InvalidArgumentError(f"reach_bin must be > 0, got {self.reach_bin}")
        for name in ("reach_max_distance", "max_ik_attempts", "hopeless_attempts", "max_candidates",
                     "max_payload_kg"):
            value = getattr(self, name)
            if value is not None and not value > 0:
                raise InvalidArgumentError(f"{name} must be > 0 or None, got {value}")
        if int(self.camera_clouds) < 0:
            raise InvalidArgumentError(f"camera_clouds must be >= 0, got {self.camera_clouds}")
        if self.max_grasps_per_pose is not None and self.max_grasps_per_pose < 1:
            raise InvalidArgumentError(
                f"max_grasps_per_pose must be >= 1 or None, got {self.max_grasps_per_pose}")

    def _hand_defaults(self) -> None:
        """Fill the hand-dependent fields left None from the hand's spec."""
        hand = resolve_hand(self.hand)
        defaults = {"hand": hand_name(self.hand), "pad_depth": hand.pad_depth, "pad_band": hand.pad_band,
                    "ik_tol": hand.ik_tol, "max_finger_gap": hand.max_finger_gap,
                    "max_thumb_reach": hand.max_thumb_reach, "certificate": dataset_certificate(hand)}
        for name, value in defaults.items():
            if name == "hand" or getattr(self, name) is None:
                object.__setattr__(self, name, value)
        object.__setattr__(self, "pad_band", tuple(float(x) for x in self.pad_band))

    def payload_kg(self, true_mass: float) -> float:
        """The payload (kg) a record of an object of ``true_mass`` kg is certified to hold (before
        the certificate's margin): the true mass, at most :attr:`max_payload_kg`."""
        return float(true_mass if self.max_payload_kg is None else min(true_mass, self.max_payload_kg))

    @property
    def hand_spec(self) -> HandSpec:
        """The :class:`HandSpec` of :attr:`hand`."""
        return resolve_hand(self.hand)

    def parameters(self) -> dict[str, Any]:
        """JSON-ready dict of every parameter of the grasp records (what meta/info.json stores
        and resume compares; ``camera_clouds`` is not one of them)."""
        out = asdict(self)
        out.pop("camera_clouds")
        for name in ("pad_band", "seed_swing_deg", "seed_curl"):
            out[name] = list(getattr(self, name))
        out["certificate"] = self.certificate.parameters()
        return out


__all__ = ["DATASET_CLOSURE_MARGIN", "GenerateConfig", "dataset_certificate"]
