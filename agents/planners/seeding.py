"""IK seeds of proposed placements: six wrist orientations per placement, solved in one batch.

For placements with contacts ``P'`` (B, 3, 3) and outward normals ``n`` on the object model, the
pads aim at ``t = P' - pad_depth n`` (the middle of the compliant band). The dataset generator's
wrist seeds (:func:`dexgrasp_dataset.pipeline.wrist_seeds.wrist_seeds`: the tripod fitted to the
targets, ranked) give ``orientations`` initial guesses per placement; one batched
Levenberg-Marquardt IK (:meth:`HandKinematics.solve_ik`, with the pad-normal term) solves all
B x K. Each solution is then checked as the generator checks its records: IK residual, joint
limits, MuJoCo collisions of the hand with the model and the table
(:class:`dexgrasp_dataset.pipeline.collision.CollisionChecker`), and the pads' signed distance to
the model in the band.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import torch

from dexgrasp_dataset.pipeline.collision import CollisionChecker
from dexgrasp_dataset.pipeline.wrist_seeds import wrist_seeds
from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.hand import HandSpec
from dexgrasp_env.kinematics import HandKinematics
from dexgrasp_env.validation import check_positive


@dataclass(frozen=True)
class SeedConfig:
    """IK seeding parameters (SI units).

    Attributes:
        orientations: wrist seeds per placement (the paper: six).
        pad_depth: pad target depth below the contact along -normal (m); None: the hand's
            (:meth:`for_hand`; Allegro 4 mm).
        ik_iters: LM iterations; ik_tol: accepted pad-to-target distance (m); None: the hand's.
        normal_weight: weight of the IK's pad-normal term (0: positions only).
        band: accepted pad signed distance [d_min, d_max] (m) on the model; None: the hand's
            pad band.
        swing_deg, curl, direction_weight: the wrist seed family (see ``wrist_seeds``).
    """

    orientations: int = 6
    pad_depth: float | None = None
    ik_iters: int = 30
    ik_tol: float | None = None
    normal_weight: float = 1.0
    band: tuple[float, float] | None = None
    swing_deg: tuple[float, ...] = (0.0, -25.0, 25.0)
    curl: tuple[float, ...] = (1.0, 0.7, 1.25)
    direction_weight: float = 0.3

    def __post_init__(self) -> None:
        check_positive("orientations", self.orientations, integer=True)
        check_positive("ik_iters", self.ik_iters, integer=True)
        if self.ik_tol is not None:
            check_positive("ik_tol", self.ik_tol)
        if self.orientations > len(self.swing_deg) * len(self.curl):
            raise InvalidArgumentError(
                f"orientations={self.orientations} exceeds the {len(self.swing_deg) * len(self.curl)} "
                "wrist seeds of swing_deg x curl")


    def for_hand(self, hand: HandSpec) -> SeedConfig:
        """These settings with the fields left None taken from ``hand`` (pad depth, IK
        tolerance, pad band)."""
        return replace(self, pad_depth=hand.pad_depth if self.pad_depth is None else self.pad_depth,
                       ik_tol=hand.ik_tol if self.ik_tol is None else self.ik_tol,
                       band=tuple(hand.pad_band) if self.band is None else tuple(self.band))


@dataclass(frozen=True)
class Seeds:
    """IK solutions of B placements x K orientations, with the checks of the module docstring.

    Attributes:
        q: (B, K, 22) solutions. targets: (B, 3, 3) pad targets (m, world).
        residual: (B, K) largest pad-to-target distance (m).
        signed_distances: (B, K, 3) pad signed distances to the model (m; thumb, index, middle).
        within_limits, collision_free: (B, K) bool.
        ik_tol, band: the thresholds the masks use.
    """

    q: np.ndarray
    targets: np.ndarray
    residual: np.ndarray
    signed_distances: np.ndarray
    within_limits: np.ndarray
    collision_free: np.ndarray
    ik_tol: float
    band: tuple[float, float]

    @property
    def in_band(self) -> np.ndarray:
        """(B, K) every pad's signed distance inside the band."""
        sd = self.signed_distances
        return ((sd >= self.band[0]) & (sd <= self.band[1])).all(-1)

    @property
    def feasible(self) -> np.ndarray:
        """(B, K) all kinematic checks hold: IK residual, limits, collisions, band."""
        return (self.residual <= self.ik_tol) & self.within_limits & self.collision_free & self.in_band

    def subset(self, rows) -> Seeds:
        """The placements ``rows`` (indices, in that order) of these seeds."""
        r = np.asarray(rows, dtype=int).reshape(-1)
        return replace(self, q=self.q[r], targets=self.targets[r], residual=self.residual[r],
                       signed_distances=self.signed_distances[r], within_limits=self.within_limits[r],
                       collision_free=self.collision_free[r])

    def order(self, b: int) -> np.ndarray:
        """Seed indices of placement ``b``, best first: feasible, then collision-free, then by
        IK residual."""
        key = np.lexsort((self.residual[b], ~self.collision_free[b], ~self.feasible[b]))
        return key


class GraspSeeder:
    """IK seeds on one object model (a MuJoCo scene of its asset for the collision checks).

    Args:
        model: the :class:`dexgrasp_env.perception.ObjectModel`.
        surface: its :class:`~dexgrasp_agents.planners.bilevel.surface.MeshSurface`.
        kinematics: the hand (float64); its :class:`HandSpec` is the collision scene's hand.
        config: seeding parameters (the fields left None from the hand, :meth:`SeedConfig.for_hand`).
        hand: ignored unless it differs from the kinematics' hand (then an error).
    """

    def __init__(self, model, surface, kinematics: HandKinematics, config: SeedConfig = SeedConfig(), *,
                 hand: str | HandSpec | None = None) -> None:
        from dexgrasp_env.hand import resolve_hand
        from dexgrasp_env.sim.scene import SceneConfig, build_scene

        if hand is not None and resolve_hand(hand).name != kinematics.hand.name:
            raise InvalidArgumentError(f"seeder hand {resolve_hand(hand).name!r} differs from its "
                                       f"kinematics' {kinematics.hand.name!r}")
        self.hand = kinematics.hand
        self.model, self.surface, self.kin = model, surface, kinematics
        self.config = config.for_hand(self.hand)
        self.checker = CollisionChecker(build_scene(model.asset, SceneConfig(hand=self.hand)))
        self.checker.set_object(model.pose[:3], model.pose[3:])
        self.lower, self.upper = kinematics.lower.numpy(), kinematics.upper.numpy()
        self._remembered: tuple[np.ndarray, np.ndarray, Seeds] | None = None

    def remember(self, contacts: np.ndarray, normals: np.ndarray, seeds: Seeds) -> None:
        """Keep ``seeds`` (already solved, e.g. by a placement screen) as the answer of the next
        :meth:`solve` of exactly these ``contacts`` and ``normals`` (B, 3, 3) without targets."""
        if seeds.q.shape[0] != len(contacts):
            raise InvalidArgumentError(f"seeds of {seeds.q.shape[0]} placements for {len(contacts)} contacts")
        self._remembered = (np.array(contacts, float), np.array(normals, float), seeds)

    def solve(self, contacts: np.ndarray, normals: np.ndarray,
              targets: np.ndarray | None = None) -> Seeds:
        """Seeds for placements ``contacts`` (B, 3, 3) with outward ``normals`` (B, 3, 3) (world,
        m); ``targets`` (B, 3, 3) overrides the pad targets (default ``contacts - pad_depth n``).
        The seeds given to :meth:`remember` for exactly these placements are returned as they
        are (once)."""
        cfg = self.config
        c, n = np.asarray(contacts, float), np.asarray(normals, float)
        if c.ndim != 3 or c.shape[1:] != (3, 3) or n.shape != c.shape:
            raise InvalidArgumentError(f"contacts and normals must be (B, 3, 3), got {c.shape}, {n.shape}")
        kept, self._remembered = self._remembered, None
        if (kept is not None and targets is None and kept[0].shape == c.shape
                and np.array_equal(kept[0], c) and np.array_equal(kept[1], n)):
            return kept[2]
        t = c - cfg.pad_depth * n if targets is None else np.asarray(targets, float)
        b, k = len(c), cfg.orientations
        q0 = wrist_seeds(self.kin, t, n, self.model.centre, k, swing_deg=cfg.swing_deg,
                         curl=cfg.curl, direction_weight=cfg.direction_weight)
        rep_t, rep_n = np.repeat(t, k, axis=0), np.repeat(n, k, axis=0)
        res = self.kin.solve_ik(torch.as_tensor(rep_t), fingers=self.hand.grasp_fingers,
                                q0=torch.as_tensor(q0.reshape(b * k, -1)), max_iters=cfg.ik_iters,
                                tol=0.5 * cfg.ik_tol, normals=torch.as_tensor(rep_n),
                                normal_weight=cfg.normal_weight)
        q = res.q.numpy().astype(float)
        pads = self.kin.fingertips(torch.as_tensor(q))[:, list(self.hand.grasp_finger_index)].numpy()
        sd = self.surface.signed_distance(pads.reshape(-1, 3)).reshape(b, k, 3)
        limits = ((q >= self.lower - 1e-9) & (q <= self.upper + 1e-9)).all(1)
        free = self.checker.check(q)
        return Seeds(q=q.reshape(b, k, -1), targets=t,
                     residual=np.linalg.norm(pads - rep_t, axis=2).max(1).reshape(b, k),
                     signed_distances=sd, within_limits=limits.reshape(b, k),
                     collision_free=free.reshape(b, k), ik_tol=cfg.ik_tol, band=tuple(cfg.band))


__all__ = ["GraspSeeder", "SeedConfig", "Seeds"]
