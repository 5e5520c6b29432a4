"""A synthetic observation to warm a planner up before its first timed plan.

The first plan in a process pays one-time costs that have nothing to do with the scene: numba
compiles the mesh-distance and collision kernels (or loads them from its on-disk cache), torch,
cvxpy and daqp make their first calls; on a cold numba cache that is more than a 30 s budget
(docs/planners.md, "Calibration notes"). A budgeted planner therefore runs one small plan on
:func:`warm_up_observation` while loading its models, before its clock starts.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np
import trimesh

from dexgrasp_agents.planners.sampling import LatentBudget
from dexgrasp_env.errors import InfeasibleError

BOX_SIZE = (0.06, 0.09, 0.12)  # m: a small upright box, graspable by the Allegro tripod
WARM_UP_BUDGET = LatentBudget(2, 2, 600.0)
"""The warm-up plan's budget: one batch of 2 latents (untimed in effect)."""
TABLE_HALF_WIDTH = 0.2  # m


def warm_up_observation(seed: int = 0, n_object: int = 600, n_table: int = 400) -> dict:
    """``{"point_cloud": (n_object + n_table, 3)}``, world frame, m: points on an upright box
    standing on a table at z = 0, with the table's points around it (so that the planners'
    plane fit finds the table)."""
    rng = np.random.default_rng(seed)
    box = trimesh.creation.box(BOX_SIZE)
    pts, _ = trimesh.sample.sample_surface(box, n_object, seed=seed)
    pts = np.asarray(pts, float) + np.array([0.0, 0.0, BOX_SIZE[2] / 2])
    pts = pts[pts[:, 2] > 1e-3]  # the bottom face rests on the table: not seen
    table = np.column_stack([rng.uniform(-TABLE_HALF_WIDTH, TABLE_HALF_WIDTH, (n_table, 2)),
                             np.zeros(n_table)])
    inside = (np.abs(table[:, 0]) < BOX_SIZE[0] / 2) & (np.abs(table[:, 1]) < BOX_SIZE[1] / 2)
    return {"point_cloud": np.concatenate([pts, table[~inside]])}


def warm_up_planner(planner: Any, run: Callable[[], Any], **overrides: Any) -> None:
    """Call ``run()`` (one plan on :func:`warm_up_observation`, result discarded) with the
    planner's attributes ``overrides`` set (its budget cut to :data:`WARM_UP_BUDGET`: the
    caller names the attribute, e.g. ``budget=WARM_UP_BUDGET``) and its ``options`` (if any) on
    the convex hull model (the box has no catalog name for a privileged one), restoring them
    afterwards; ``InfeasibleError`` is expected and ignored (the kernels ran)."""
    options = getattr(planner, "options", None)
    if options is not None and options.model_source != "convex_hull":
        # the synthetic box is only a cloud: a privileged planner warms up on its hull
        overrides = {"options": replace(options, model_source="convex_hull"), **overrides}
    saved = {n: getattr(planner, n) for n in overrides}
    for n, v in overrides.items():
        setattr(planner, n, v)
    try:
        run()
    except InfeasibleError:
        pass
    finally:
        for n, v in saved.items():
            setattr(planner, n, v)


__all__ = ["WARM_UP_BUDGET", "warm_up_observation", "warm_up_planner"]
