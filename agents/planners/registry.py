"""Planners by name: a registry of factories, and ``"module:attr"`` paths to user planners.

``make_planner("hardcoded")`` builds a registered planner; ``register_planner("mine", Factory)``
adds one (``dexgrasp-bench --planner mine`` then finds it when the registering module is imported,
e.g. by ``--planner my_lab.planners:Factory`` or a plugin import); a user planner can also be named
directly as ``"package.module:Factory"`` without registering. Registration is per process: worker
processes started with ``spawn`` import the planner again by its ``module:attr`` path.
"""

from __future__ import annotations

import importlib
from contextlib import contextmanager
from collections.abc import Callable, Iterator, Mapping
from typing import Any

from dexgrasp_env.errors import InvalidArgumentError, unknown_name

PlannerFactory = Callable[..., Any]
"""``factory(**kwargs)`` returning a :class:`dexgrasp_agents.planners.base.GraspPlanner`."""


class PlannerRegistry(Mapping[str, PlannerFactory]):
    """name -> planner factory; read like a mapping, extended with :meth:`register`."""

    def __init__(self, factories: Mapping[str, PlannerFactory] | None = None) -> None:
        self._factories: dict[str, PlannerFactory] = {}
        for name, factory in (factories or {}).items():
            self.register(name, factory)

    def register(self, name: str, factory: PlannerFactory, *, replace: bool = False) -> None:
        """Register ``factory`` under ``name`` (a non-empty identifier without ``:``).

        Raises:
            InvalidArgumentError: a bad name, a factory that is not callable, or a name already
                registered (pass ``replace=True`` to override it).
        """
        if not isinstance(name, str) or not name or ":" in name or name != name.strip():
            raise InvalidArgumentError(
                f"planner name must be a non-empty string without ':' or surrounding spaces, got {name!r}")
        if not callable(factory):
            raise InvalidArgumentError(f"planner factory for {name!r} must be callable, got {factory!r}")
        if name in self._factories and not replace:
            raise InvalidArgumentError(
                f"planner {name!r} is already registered; pass replace=True to override it")
        self._factories[name] = factory

    def unregister(self, name: str) -> None:
        """Remove the planner ``name``.

        Raises:
            UnknownNameError: no planner is registered under ``name``.
        """
        if name not in self._factories:
            raise unknown_name("planner", name, tuple(self._factories))
        del self._factories[name]

    def __getitem__(self, name: str) -> PlannerFactory:
        return self._factories[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._factories)

    def __len__(self) -> int:
        return len(self._factories)


def _hardcoded(**kwargs: Any) -> Any:
    from dexgrasp_agents.planners.hardcoded import HardcodedPlanner

    return HardcodedPlanner(**kwargs)


def _cvae_only(**kwargs: Any) -> Any:
    from dexgrasp_agents.planners.cvae_only import CVAEOnlyPlanner

    return CVAEOnlyPlanner(**kwargs)


def _cvae_kinematics(**kwargs: Any) -> Any:
    from dexgrasp_agents.planners.cvae_kinematics import CVAEKinematicsPlanner

    return CVAEKinematicsPlanner(**kwargs)


def _bilevel(**kwargs: Any) -> Any:
    """``BilevelPlanner`` from flat keywords: each ``BilevelConfig`` / ``BilevelStudy`` field is
    routed to its dataclass (:func:`~dexgrasp_agents.planners.bilevel.settings.planner_arguments`;
    an unknown name is an ``InvalidArgumentError`` listing the valid ones)."""
    from dataclasses import fields

    from dexgrasp_agents.planners.bilevel.planner import BilevelPlanner
    from dexgrasp_agents.planners.bilevel.settings import planner_arguments
    from dexgrasp_agents.planners.context import SceneOptions

    return BilevelPlanner(**planner_arguments(kwargs, tuple(f.name for f in fields(SceneOptions))))


def _bilevel_unrefined(**kwargs: Any) -> Any:
    return _bilevel(**kwargs, refine=False)


PLANNERS = PlannerRegistry({"hardcoded": _hardcoded, "cvae_only": _cvae_only,
                            "cvae_kinematics": _cvae_kinematics, "bilevel": _bilevel,
                            "bilevel_unrefined": _bilevel_unrefined})
"""The planners ``make_planner`` and ``dexgrasp-bench --planner`` know by name."""


def register_planner(name: str, factory: PlannerFactory, *, replace: bool = False) -> None:
    """Register a planner factory under ``name`` in :data:`PLANNERS` (see :meth:`PlannerRegistry.register`)."""
    PLANNERS.register(name, factory, replace=replace)


@contextmanager
def registered_planner(name: str, factory: PlannerFactory) -> Iterator[None]:
    """Register ``factory`` as ``name`` in :data:`PLANNERS` for the ``with`` block only (tests,
    notebooks): the name is removed again however the block ends."""
    register_planner(name, factory)
    try:
        yield
    finally:
        PLANNERS.unregister(name)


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


def _import_factory(path: str) -> PlannerFactory:
    module_name, _, attr = path.partition(":")
    try:
        module = importlib.import_module(module_name)
        return getattr(module, attr)
    except (ImportError, AttributeError) as err:
        raise InvalidArgumentError(
            f"planner {path!r} could not be imported ({type(err).__name__}: {err}); expected "
            "'package.module:FactoryName' importable from the current environment"
        ) from err


__all__ = ["PLANNERS", "PlannerFactory", "PlannerRegistry", "make_planner", "register_planner",
           "registered_planner"]
