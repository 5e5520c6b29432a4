"""The one registry of evaluation protocols, from which every component takes its choices.

``DexGrasp-v0`` (``protocol=``), ``dexgrasp-dataset validate --protocol``, ``dexgrasp-bench
--protocol`` and the robot gate (``RobotConfig.protocol``, protocols with ``on_robot``) all look
names up here, so a protocol registered once is accepted by all four::

    from dexgrasp_env.execution import LiftProtocol, registered_protocol

    with registered_protocol(LiftProtocol("hold", height=0.25)):
        env = gym.make("DexGrasp-v0", protocol="hold")

The registry is an object (:class:`ProtocolRegistry`); the module holds one,
:data:`PROTOCOL_REGISTRY`, with the built-in ``lift``, ``six_direction`` and ``tabletop``.
:func:`registered_protocol` adds a protocol for the duration of a ``with`` block (tests use it,
so that nothing registered by one test is seen by another); :func:`register_protocol` adds one
for good (undo with :func:`unregister_protocol`). A registration lives in its process: worker
processes (``workers > 1``) know a protocol only if they import the module that registers it.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import AbstractContextManager, contextmanager

from dexgrasp_env.errors import InvalidArgumentError, unknown_name
from dexgrasp_env.execution.lift import LIFT
from dexgrasp_env.execution.protocol import Protocol
from dexgrasp_env.execution.six_direction import SIX_DIRECTION
from dexgrasp_env.execution.tabletop import TABLETOP


class ProtocolRegistry:
    """Protocols by name, in registration order."""

    def __init__(self, protocols: tuple[Protocol, ...] = ()) -> None:
        self._protocols: dict[str, Protocol] = {}
        for protocol in protocols:
            self.register(protocol)

    def register(self, protocol: Protocol, *, replace: bool = False) -> Protocol:
        """Add ``protocol`` under ``protocol.name``; returns it.

        Raises:
            InvalidArgumentError: not a :class:`Protocol`, an empty name, or the name is taken
                (and ``replace`` is False).
        """
        if not isinstance(protocol, Protocol):
            raise InvalidArgumentError(f"a protocol must be a Protocol instance, got "
                                       f"{type(protocol).__name__}")
        name = getattr(protocol, "name", "")
        if not isinstance(name, str) or not name:
            raise InvalidArgumentError(f"a protocol needs a non-empty name, got {name!r}")
        if name in self._protocols and not replace:
            raise InvalidArgumentError(f"protocol {name!r} is already registered "
                                       f"({self._protocols[name]!r}); pass replace=True")
        self._protocols[name] = protocol
        return protocol

    def unregister(self, name: str) -> None:
        """Remove the protocol ``name``.

        Raises:
            UnknownNameError: no such protocol.
        """
        self.get(name)
        del self._protocols[name]

    def get(self, name: str) -> Protocol:
        """The protocol registered as ``name``.

        Raises:
            UnknownNameError: no such protocol (the message lists the registered ones).
        """
        if name not in self._protocols:
            raise unknown_name("protocol", name, self._protocols)
        return self._protocols[name]

    def names(self, *, on_robot: bool | None = None) -> tuple[str, ...]:
        """The registered names in order; ``on_robot`` True / False: only the protocols that
        can / cannot gate a plan for the robot (:attr:`Protocol.on_robot`)."""
        return tuple(n for n, p in self._protocols.items()
                     if on_robot is None or p.on_robot == on_robot)

    @contextmanager
    def registered(self, protocol: Protocol) -> Iterator[Protocol]:
        """Register ``protocol`` for the ``with`` block, then remove it (even on error)."""
        self.register(protocol)
        try:
            yield protocol
        finally:
            self._protocols.pop(protocol.name, None)


PROTOCOL_REGISTRY = ProtocolRegistry((LIFT, SIX_DIRECTION, TABLETOP))
"""The registry every component reads (module docstring)."""


def register_protocol(protocol: Protocol, *, replace: bool = False) -> Protocol:
    """:meth:`ProtocolRegistry.register` on :data:`PROTOCOL_REGISTRY`."""
    return PROTOCOL_REGISTRY.register(protocol, replace=replace)


def unregister_protocol(name: str) -> None:
    """:meth:`ProtocolRegistry.unregister` on :data:`PROTOCOL_REGISTRY`."""
    PROTOCOL_REGISTRY.unregister(name)


def get_protocol(name: str) -> Protocol:
    """:meth:`ProtocolRegistry.get` on :data:`PROTOCOL_REGISTRY`."""
    return PROTOCOL_REGISTRY.get(name)


def list_protocols(*, on_robot: bool | None = None) -> tuple[str, ...]:
    """The registered protocol names (:meth:`ProtocolRegistry.names`)."""
    return PROTOCOL_REGISTRY.names(on_robot=on_robot)


def registered_protocol(protocol: Protocol) -> AbstractContextManager[Protocol]:
    """:meth:`ProtocolRegistry.registered` on :data:`PROTOCOL_REGISTRY`."""
    return PROTOCOL_REGISTRY.registered(protocol)


__all__ = ["PROTOCOL_REGISTRY", "ProtocolRegistry", "get_protocol", "list_protocols",
           "register_protocol", "registered_protocol", "unregister_protocol"]
