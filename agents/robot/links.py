"""Optional imports and bounded waits for the real robot's links.

:func:`require_extra` imports a module of the ``real`` extra only when a real adapter is built
(never at package import), and turns its absence into a one-line :class:`MissingExtraError`
naming the extra. :func:`call_with_timeout` runs a blocking connect call in a daemon thread and
gives up after the stated timeout with a :class:`RobotConnectionError`.
"""

from __future__ import annotations

import importlib
import threading
from collections.abc import Callable
from types import ModuleType
from typing import Any, TypeVar

from dexgrasp_agents.robot.errors import MissingExtraError, RobotConnectionError

T = TypeVar("T")
REAL_EXTRA = "real"
REAL_MODULES = {"franky": "franky-control", "roslibpy": "roslibpy",
                "pyrealsense2": "pyrealsense2"}
"""Module -> PyPI distribution of the ``real`` extra."""


def require_extra(module: str, adapter: str = "franka_allegro") -> ModuleType:
    """``import module``, or a :class:`MissingExtraError` naming the ``real`` extra."""
    try:
        return importlib.import_module(module)
    except ImportError as err:
        dist = REAL_MODULES.get(module, module)
        raise MissingExtraError(
            f"robot {adapter!r} needs the '{REAL_EXTRA}' extra: pip install -e \".[{REAL_EXTRA}]\" "
            f"(missing module {module!r} from {dist!r})") from err


def call_with_timeout(fn: Callable[[], T], timeout: float, what: str) -> T:
    """``fn()``'s result if it returns within ``timeout`` s.

    Raises:
        RobotConnectionError: ``fn`` raised (its message is kept) or did not return in time
            (the thread is abandoned; it is a daemon and does not keep the process alive).
    """
    box: dict[str, Any] = {}

    def target() -> None:
        try:
            box["value"] = fn()
        except BaseException as err:  # noqa: BLE001 - reported to the caller below
            box["error"] = err

    thread = threading.Thread(target=target, name=f"connect:{what}", daemon=True)
    thread.start()
    thread.join(timeout)
    if thread.is_alive():
        raise RobotConnectionError(f"{what} did not answer within {timeout:g} s; check that it "
                                   "is powered, reachable on the network, and the address")
    if "error" in box:
        err = box["error"]
        raise RobotConnectionError(f"{what} refused the connection: {type(err).__name__}: "
                                   f"{err}") from err
    return box["value"]


__all__ = ["REAL_EXTRA", "REAL_MODULES", "call_with_timeout", "require_extra"]
