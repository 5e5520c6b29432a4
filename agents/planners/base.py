"""The planner interface: anything that turns an observation into a :class:`GraspPlan`."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Protocol, runtime_checkable

import numpy as np

from dexgrasp_env.plan import GraspPlan


@runtime_checkable
class GraspPlanner(Protocol):
    """A grasp planner.

    Attributes:
        name: short identifier used in benchmark tables and ``GraspPlan.planner``.
    """

    name: str

    def plan(self, observation: Mapping[str, np.ndarray], rng: np.random.Generator) -> GraspPlan:
        """Plan a grasp from an observation (at least ``"point_cloud"``: (N, 3) world frame, m).

        Raises:
            InvalidArgumentError: the observation lacks a needed key or has a bad shape.
            InfeasibleError: the planner found no grasp.
        """
        ...


__all__ = ["GraspPlanner"]
