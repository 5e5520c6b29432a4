"""Planners the benchmark can run, by name: a registry of factories (no global mutable state)."""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from types import MappingProxyType
from typing import Any

from dexgrasp_env.errors import InvalidArgumentError, unknown_name


def _hardcoded(**kwargs: Any) -> Any:
    from dexgrasp_agents.hardcoded import HardcodedPlanner

    return HardcodedPlanner(**kwargs)


PLANNERS: Mapping[str, Callable[..., Any]] = MappingProxyType({"hardcoded": _hardcoded})
"""name -> factory(**kwargs) returning a :class:`dexgrasp_agents.planner.GraspPlanner`."""


def make_planner(name: str, **kwargs: Any) -> Any:
    """Build the planner registered as ``name``, or a user planner given as ``"module:attr"``.

    ``"my_lab.planners:MyPlanner"`` imports ``my_lab.planners`` and calls ``MyPlanner(**kwargs)``
    (a class or any factory returning an object with ``name`` and ``plan(observation, rng)``).

    Raises:
        UnknownNameError: ``name`` is not registered (the message lists the valid names).
        InvalidArgumentError: a ``"module:attr"`` path that cannot be imported.
    """
    if ":" in name:
        return _import_factory(name)(**kwargs)
    if name not in PLANNERS:
        raise unknown_name("planner", name, [*PLANNERS, "<module>:<factory>"])
    return PLANNERS[name](**kwargs)


def _import_factory(path: str) -> Callable[..., Any]:
    module_name, _, attr = path.partition(":")
    try:
        module = importlib.import_module(module_name)
        return getattr(module, attr)
    except (ImportError, AttributeError) as err:
        raise InvalidArgumentError(
            f"planner {path!r} could not be imported ({type(err).__name__}: {err}); expected "
            "'package.module:FactoryName' importable from the current environment"
        ) from err


__all__ = ["PLANNERS", "make_planner"]
