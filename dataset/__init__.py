"""dexgrasp_dataset: the offline generator of the paper's physically feasible grasp dataset.

Per object: rest poses by drop simulation; per rest pose: a Poisson-disk point cloud (table
points removed), the exhaustive exact wrench-closure filter over all point triplets, the 3! finger
assignments of each feasible triplet checked by batched IK, pad signed-distance band, joint
limits and a MuJoCo collision check; the verified records go to atomically published Parquet
shards (with ``--camera-clouds K``, or later ``add-camera-clouds DIR --camera-clouds K``, K fused
4-camera clouds per rest pose beside them). ``dexgrasp-dataset
generate|add-camera-clouds|stats|export-dexgraspbench|validate`` is the command line;
``dexgrasp_dataset.load(DIR)`` reads a dataset as torch batches.

Importing this package is light (no torch / mujoco): worker processes set their thread limits
before the numeric libraries load.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from dexgrasp_dataset.config import GenerateConfig
    from dexgrasp_dataset.run.generation import generate
    from dexgrasp_dataset.io.reader import DatasetReader, load

_LAZY = {"load": "io.reader", "DatasetReader": "io.reader", "generate": "run.generation",
         "GenerateConfig": "config", "RunSummary": "run.generation"}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(f"dexgrasp_dataset.{_LAZY[name]}"), name)
    raise AttributeError(f"module 'dexgrasp_dataset' has no attribute {name!r}")


__all__ = ["DatasetReader", "GenerateConfig", "RunSummary", "generate", "load"]
