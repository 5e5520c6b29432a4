"""The approach check: the executor's path from the pre-grasp to the grasp, swept with MuJoCo.

The path is :func:`dexgrasp_env.hand.approach.approach_path` (what the executor drives). Along the
approach segment (wrist moving, fingers pre-shaped) every hand geom keeps ``approach_clearance``
from the object and the table; along the close segment the grasping pads may meet the object
(they are meant to) and every other hand geom, and the whole hand from the table, keeps
``clearance`` (as at the grasp itself); no two hand geoms interpenetrate anywhere.
"""

from __future__ import annotations

import numpy as np

from dexgrasp_env.certificate.config import CertificateConfig
from dexgrasp_env.certificate.probe import SceneProbe
from dexgrasp_env.hand.approach import approach_path, palm_normal, pregrasp_configuration


def path_clearance(probe: SceneProbe, pregrasp: np.ndarray, q: np.ndarray,
                   config: CertificateConfig, *, stop_early: bool = False) -> float:
    """The path's worst margin (m): the smallest (distance - required distance) over every
    sample and check of the module docstring, or ``-inf`` when two hand geoms interpenetrate;
    >= 0 means the path is clear. ``stop_early`` returns at the first negative margin."""
    n = config.path_samples
    worst = np.inf
    for k, qk in enumerate(approach_path(pregrasp, q, n, n)):
        r = probe.probe(qk)
        closing = k > n
        need = config.clearance if closing else config.approach_clearance
        margins = [r.table_clearance - need, r.object_clearance - need]
        if not closing:
            margins.append(r.pad_object_clearance - config.approach_clearance)
        worst = min(worst, *margins, -np.inf if r.self_penetration > 0 else np.inf)
        if stop_early and worst < 0:
            break
    return float(worst)


def approach_directions(q: np.ndarray, normals: np.ndarray) -> list[np.ndarray]:
    """Candidate approach directions (unit, world), in the order tried: palm first, straight
    down, and against the contacts' mean outward normal when it is well defined."""
    out = [palm_normal(q), np.array([0.0, 0.0, -1.0])]
    mean = np.asarray(normals, float).mean(axis=0)
    if np.linalg.norm(mean) > 0.3:
        out.append(-mean / np.linalg.norm(mean))
    return out


def choose_pregrasp(probe: SceneProbe, q: np.ndarray, normals: np.ndarray,
                    config: CertificateConfig) -> tuple[np.ndarray | None, float]:
    """The first clear pre-grasp among directions x backoffs x pre-shapes (fingers opened as
    little as the candidates allow only when a wider opening collides), and its path margin;
    ``(None, best margin)`` when none is clear."""
    best = -np.inf
    for preshape in config.preshapes:
        for direction in approach_directions(q, normals):
            for backoff in config.backoffs:
                pre = pregrasp_configuration(q, backoff, preshape, direction, probe.hand)
                margin = path_clearance(probe, pre, q, config, stop_early=True)
                if margin >= 0:
                    return pre, margin
                best = max(best, margin)
    return None, float(best)


__all__ = ["approach_directions", "choose_pregrasp", "path_clearance"]
