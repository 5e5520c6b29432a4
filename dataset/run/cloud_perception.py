"""The planners' perception of a dataset camera cloud (:mod:`dexgrasp_dataset.run.camera_clouds`).

Every rendered cloud goes through the one pipeline the planners call once per observation,
:func:`dexgrasp_env.perception.perceive`, so that what is stored beside the raw cloud is what a
planner would have made of it: the object points its CVAE receives and the digest of the object
model it plans on.
"""

from __future__ import annotations

from dataclasses import asdict
from typing import Any

import numpy as np

from dexgrasp_env.errors import DexGraspError
from dexgrasp_env.perception import PerceptionConfig, perceive


def perceived(cloud: np.ndarray, config: PerceptionConfig,
              rng: np.random.Generator) -> tuple[np.ndarray, str]:
    """``perceive`` of one camera cloud (n, 3) m, world frame: the segmented, denoised object
    points (m, 3) float32 the planner's CVAE receives and the model's 16-hex digest; ((0, 3),
    ``""``) when perceive refuses the cloud (too few points), as a planner refuses that
    observation. ``rng`` seeds the table fit."""
    try:
        seen = perceive(cloud, config, rng)
    except DexGraspError:
        return np.zeros((0, 3), np.float32), ""
    return np.asarray(seen.points, np.float32), seen.model.digest


def perception_json(config: PerceptionConfig) -> dict[str, Any]:
    """``config`` as JSON values (tuples as lists), as ``meta/camera_clouds.json`` stores it and
    compares it on a resumed run."""
    return _lists(asdict(config))


def _lists(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _lists(v) for k, v in value.items()}
    return [_lists(v) for v in value] if isinstance(value, (list, tuple)) else value


__all__ = ["perceived", "perception_json"]
