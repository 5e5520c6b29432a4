"""``HandRegistry``: hands by name, a registry of :class:`HandSpec` factories with aliases.

The process-wide instance, with the shipped hands, is :data:`dexgrasp_env.hand.catalog.HANDS`.
``registry.registered(spec)`` adds a hand for the duration of a ``with`` block (tests, studies)
and removes it after, so nothing leaks between users of a shared registry.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager

from dexgrasp_env.errors import InvalidArgumentError, unknown_name
from dexgrasp_env.hand.spec import HandSpec

HandFactory = Callable[[], HandSpec]
DEFAULT_HAND = "allegro"
"""The hand every ``hand=`` argument defaults to (alias ``"builtin"``, the former name)."""


class HandRegistry:
    """name -> hand spec factory, with aliases; specs are built on first use and kept."""

    def __init__(self) -> None:
        self._factories: dict[str, HandFactory] = {}
        self._aliases: dict[str, str] = {}
        self._built: dict[str, HandSpec] = {}

    def register(self, name: str, hand: HandSpec | HandFactory, *, aliases: tuple[str, ...] = (),
                 replace: bool = False) -> None:
        """Register ``hand`` (a spec, or a factory building one on first use) under ``name``.

        Raises:
            InvalidArgumentError: a bad or taken name (``replace=True`` overrides a hand).
        """
        for n in (name, *aliases):
            if not isinstance(n, str) or not n or n != n.strip() or ":" in n:
                raise InvalidArgumentError(f"hand name must be a non-empty string without ':' or "
                                           f"surrounding spaces, got {n!r}")
            if (n in self._factories or n in self._aliases) and not replace:
                raise InvalidArgumentError(f"hand {n!r} is already registered; pass replace=True")
        if isinstance(hand, HandSpec) and hand.name != name:
            raise InvalidArgumentError(f"a spec named {hand.name!r} cannot be registered as {name!r}")
        self._factories[name] = (lambda: hand) if isinstance(hand, HandSpec) else hand
        self._built.pop(name, None)
        for a in aliases:
            self._aliases[a] = name

    def unregister(self, name: str) -> None:
        """Remove ``name`` and its aliases."""
        self._factories.pop(name, None)
        self._built.pop(name, None)
        for a in [a for a, n in self._aliases.items() if n == name]:
            del self._aliases[a]

    @contextmanager
    def registered(self, hand: HandSpec, aliases: tuple[str, ...] = ()) -> Iterator[HandSpec]:
        """Register ``hand`` under its own name inside the block, unregister it after."""
        self.register(hand.name, hand, aliases=aliases)
        try:
            yield hand
        finally:
            self.unregister(hand.name)

    def canonical(self, name: str) -> str:
        """The registered name of ``name`` (an alias maps to its hand).

        Raises:
            UnknownNameError: not a registered hand (the message lists the valid names).
        """
        name = self._aliases.get(name, name)
        if name not in self._factories:
            raise unknown_name("hand", name, self.names(aliases=True))
        return name

    def get(self, name: str) -> HandSpec:
        """The spec registered as ``name`` (or an alias of it)."""
        name = self.canonical(name)
        if name not in self._built:
            spec = self._factories[name]()
            if spec.name != name:
                raise InvalidArgumentError(f"hand factory for {name!r} built a spec named {spec.name!r}")
            self._built[name] = spec
        return self._built[name]

    def names(self, aliases: bool = False) -> tuple[str, ...]:
        """Registered hand names, sorted (with the aliases when ``aliases``)."""
        return tuple(sorted([*self._factories, *(self._aliases if aliases else ())]))


__all__ = ["DEFAULT_HAND", "HandFactory", "HandRegistry"]
