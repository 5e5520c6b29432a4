"""The order in which a task's finger assignments reach the IK, and the reach pruning.

The seeded random order of :func:`dexgrasp_dataset.pipeline.candidates.candidate_assignments` is
cut into chunks of ``reach_chunk`` assignments. Each chunk is scored against the hand's
pad-triangle table (:mod:`dexgrasp_dataset.pipeline.reach`) only when the task gets to it, so a
task that reaches its cap early scores a few thousand assignments, not all of them. Within a
chunk, assignments farther than ``reach_max_distance`` from the table are pruned and the rest go
to the IK by distance bins of width ``reach_bin`` (nearest first; the seeded order within a bin,
which keeps the kept records spread over the object rather than on its most typical grasps).
Everything depends only on the task's own inputs, never on the worker count.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.pipeline.ik_filter import pad_targets
from dexgrasp_dataset.pipeline.reach import ReachTable
from dexgrasp_dataset.pipeline.sampling import PoseCloud


def reach_chunks(asg: np.ndarray, cloud: PoseCloud, cfg: GenerateConfig,
                 table: ReachTable) -> Iterator[tuple[np.ndarray, int]]:
    """Yield ``(chunk, pruned)``: the kept assignments (K, 3) of each chunk in IK order and how
    many of the chunk's assignments the reach rule pruned."""
    upper = np.inf if cfg.reach_max_distance is None else float(cfg.reach_max_distance)
    for start in range(0, len(asg), cfg.reach_chunk):
        block = asg[start:start + cfg.reach_chunk]
        p, n = cloud.points[block], cloud.normals[block]
        dist = table.distance(pad_targets(p, n, cfg.pad_depth), n, upper=upper)
        keep = dist <= upper
        bins = np.floor(dist[keep] / cfg.reach_bin)
        yield block[keep][np.argsort(bins, kind="stable")], int((~keep).sum())


__all__ = ["reach_chunks"]
