"""Kinematic feasibility of finger assignments: batched IK, then the per-record checks.

Pad targets sit ``pad_depth`` inside the surface along the normal, ``target_i = p_i - d n_i``
(d = ``GenerateConfig.pad_depth``, 4 mm by default). For each assignment the wrist seeds of
:mod:`dexgrasp_dataset.pipeline.wrist_seeds` are tried in rank order: one batched IK per seed round over the
assignments still unsolved, then the per-record checks, cheapest first: IK residual and joint
limits (vectorised), the MuJoCo collision check (~20 us a configuration), then the pad signed
distance in the band (exact mesh distance, on the survivors). An assignment takes the first seed
that passes all.
A seed whose palm, finger bases or proximal links already penetrate the object or the table by
more than ``seed_clearance`` (m) is not tried: the IK moves the palm about 1 cm, so such seeds
rarely succeed (docs/dataset.md, "How the pipeline's constants were chosen").
Every check runs on ``q`` rounded to float32, the stored precision.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import torch

from dexgrasp_dataset.pipeline.collision import CollisionChecker
from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.pipeline.wrist_seeds import wrist_seeds
from dexgrasp_env.grasp import signed_distance
from dexgrasp_env.kinematics import HandKinematics


LOSS_STAGES = ("lost_no_clear_seed", "lost_ik_residual", "lost_collision", "lost_pad_band")
"""Why an assignment found no kinematic record, by the furthest check any of its seeds passed:
every seed screened out, the IK missed a target or a limit, MuJoCo reported a forbidden contact,
a pad's signed distance left the band."""


@dataclass
class StageTimes:
    """Seconds spent per stage of the kinematic filter."""

    seeds: float = 0.0
    ik: float = 0.0
    checks: float = 0.0
    collision: float = 0.0
    attempts: int = 0
    counts: dict[str, int] = field(default_factory=dict)  # LOSS_STAGES -> assignments


def round_q(q: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """``q`` (B, 22) clipped to the limits and rounded to float32 without leaving them."""
    q32 = np.clip(q, lower, upper).astype(np.float32)
    lo32, hi32 = lower.astype(np.float32), upper.astype(np.float32)
    q32 = np.where(q32 > upper, np.nextafter(q32, lo32), q32)
    q32 = np.where(q32 < lower, np.nextafter(q32, hi32), q32)
    return q32


def pad_targets(contacts: np.ndarray, normals: np.ndarray, depth: float) -> np.ndarray:
    """Pad targets (B, 3, 3) m: ``contacts - depth * normals`` (world frame)."""
    return contacts - depth * normals


class KinematicFilter:
    """Solves and checks finger assignments of one (object, rest pose).

    Args:
        kin: hand kinematics (float64).
        checker: MuJoCo collision checker with the object already at its rest pose.
        sdf_mesh: watertight object mesh, object frame (m).
        rotation, position: object pose (world <- object), (3, 3) and (3,) m.
        config: generation parameters.
    """

    def __init__(self, kin: HandKinematics, checker: CollisionChecker, sdf_mesh, rotation: np.ndarray,
                 position: np.ndarray, config: GenerateConfig) -> None:
        self.kin, self.checker, self.sdf_mesh, self.cfg = kin, checker, sdf_mesh, config
        self.rot, self.pos = np.asarray(rotation, float), np.asarray(position, float)
        self.lower, self.upper = kin.lower.numpy(), kin.upper.numpy()
        self.times = StageTimes()

    def pads(self, q: np.ndarray) -> np.ndarray:
        """World pad positions (B, 3, 3) of thumb, index, middle for ``q`` (B, 22)."""
        tips = self.kin.fingertips(torch.as_tensor(np.asarray(q, np.float64)))
        return tips[:, list(self.kin.hand.grasp_finger_index)].numpy()

    def pad_signed_distance(self, pads: np.ndarray) -> np.ndarray:
        """(B, 3) signed distances (m) of world pad positions (B, 3, 3) to the object."""
        local = (pads.reshape(-1, 3) - self.pos) @ self.rot
        return signed_distance(local, self.sdf_mesh).reshape(-1, 3)

    def _cheap_checks(self, q32: np.ndarray, targets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(B,) bool IK residual and joint limits on float32-rounded ``q``; pads (B, 3, 3)."""
        pads = self.pads(q32)
        ok = (np.linalg.norm(pads - targets, axis=2) <= self.cfg.ik_tol - self.cfg.check_margin).all(1)
        return ok & ((q32 >= self.lower) & (q32 <= self.upper)).all(1), pads

    def _band(self, pads: np.ndarray) -> np.ndarray:
        """(B,) bool: every pad's signed distance inside the band (with ``cfg.check_margin``)."""
        sd = self.pad_signed_distance(pads)
        lo, hi = self.cfg.pad_band
        margin = self.cfg.check_margin
        return ((sd >= lo + margin) & (sd <= hi - margin)).all(1)

    def solve(self, targets: np.ndarray, normals: np.ndarray,
              centre: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Feasible mask (B,) and float32 ``q`` (B, 22) for pad targets (B, 3, 3) (m, world).

        Checks run in the order of the module docstring (the exact signed distance, with
        pseudo-normal signs, last).
        """
        b = len(targets)
        cfg = self.cfg
        t_seed = time.perf_counter()
        seeds = wrist_seeds(self.kin, targets, normals, centre, cfg.seeds_per_grasp,
                            swing_deg=cfg.seed_swing_deg, curl=cfg.seed_curl,
                            direction_weight=cfg.seed_direction_weight)
        self.times.seeds += time.perf_counter() - t_seed
        q_out = np.zeros((b, self.kin.hand.nq), np.float32)
        done = np.zeros(b, bool)
        reached = np.zeros(b, np.int64)  # furthest check any seed passed, index into LOSS_STAGES
        for s in range(seeds.shape[1]):
            todo = np.flatnonzero(~done)
            t0 = time.perf_counter()
            todo = todo[[self.checker.palm_clear(q, self.cfg.seed_clearance) for q in seeds[todo, s]]]
            self.times.collision += time.perf_counter() - t0
            if len(todo) == 0:
                continue
            reached[todo] = np.maximum(reached[todo], 1)
            q32 = self._ik(targets[todo], seeds[todo, s], normals[todo])
            t0 = time.perf_counter()
            ok, pads = self._cheap_checks(q32, targets[todo])
            t1 = time.perf_counter()
            reached[todo[ok]] = np.maximum(reached[todo[ok]], 2)
            for k in np.flatnonzero(ok):
                ok[k] = self.checker.contacts_ok(q32[k].astype(np.float64))
            t2 = time.perf_counter()
            reached[todo[ok]] = np.maximum(reached[todo[ok]], 3)
            if ok.any():
                ok[ok] = self._band(pads[ok])
            self.times.checks += (t1 - t0) + (time.perf_counter() - t2)
            self.times.collision += t2 - t1
            done[todo[ok]] = True
            q_out[todo[ok]] = q32[ok]
        for i, name in enumerate(LOSS_STAGES):
            self.times.counts[name] = self.times.counts.get(name, 0) + int((reached[~done] == i).sum())
        return done, q_out

    def _ik(self, targets: np.ndarray, q0: np.ndarray, normals: np.ndarray) -> np.ndarray:
        t0 = time.perf_counter()
        turn = self.cfg.normal_weight > 0
        res = self.kin.solve_ik(torch.as_tensor(targets), fingers=self.kin.hand.grasp_fingers,
                                q0=torch.as_tensor(q0), max_iters=self.cfg.ik_iters,
                                tol=0.5 * self.cfg.ik_tol,
                                normals=torch.as_tensor(normals) if turn else None,
                                normal_weight=self.cfg.normal_weight)
        self.times.ik += time.perf_counter() - t0
        self.times.attempts += len(targets)
        return round_q(res.q.numpy(), self.lower, self.upper)


__all__ = ["LOSS_STAGES", "KinematicFilter", "StageTimes", "pad_targets", "round_q"]
