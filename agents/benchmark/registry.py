"""Planners the benchmark can run, by name: a registry of factories (no global mutable state)."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from types import MappingProxyType
from typing import Any

from dexgrasp_env.errors import unknown_name


def _hardcoded(**kwargs: Any) -> Any:
    from dexgrasp_agents.hardcoded import HardcodedPlanner

    return HardcodedPlanner(**kwargs)


PLANNERS: Mapping[str, Callable[..., Any]] = MappingProxyType({"hardcoded": _hardcoded})
"""name -> factory(**kwargs) returning a :class:`dexgrasp_agents.planner.GraspPlanner`."""


def make_planner(name: str, **kwargs: Any) -> Any:
    """Build the planner registered as ``name``.

    Raises:
        UnknownNameError: ``name`` is not registered (the message lists the valid names).
    """
    if name not in PLANNERS:
        raise unknown_name("planner", name, PLANNERS)
    return PLANNERS[name](**kwargs)


__all__ = ["PLANNERS", "make_planner"]
