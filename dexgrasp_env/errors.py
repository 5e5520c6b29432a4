"""The project's single exception hierarchy.

Every message names the bad value, what was expected, and (where there is a finite set) the valid
choices, so that a user can fix the call without reading the source.
"""

from __future__ import annotations

from collections.abc import Iterable


class DexGraspError(Exception):
    """Base class of every error raised by dexgrasp on bad input or an impossible request."""


class InvalidArgumentError(DexGraspError, ValueError):
    """An argument has the wrong shape, type, or a value outside its domain (NaN, mu <= 0, ...)."""


class UnknownNameError(DexGraspError, KeyError):
    """A name (object, protocol, planner, frame, physics preset ...) is not one of the valid choices."""

    def __str__(self) -> str:  # KeyError would otherwise quote the whole message
        return str(self.args[0]) if self.args else ""


class AssetError(DexGraspError, OSError):
    """A model or mesh file is missing, unreadable, or cannot be turned into a simulation asset."""


class SimulationError(DexGraspError, RuntimeError):
    """MuJoCo reported an unrecoverable state (instability, NaN) during a simulation."""


class SolverError(DexGraspError, RuntimeError):
    """A numerical solver (QP, LP, IK) failed to return a solution it should have found."""


class InfeasibleError(DexGraspError, RuntimeError):
    """A planner or solver found no solution satisfying the constraints.

    Attributes:
        rejections: what rejected the candidates tried, as counts by reason (for example
            ``{"certificate:load": 9, "refine": 2}``); empty when the raiser recorded none.
    """

    def __init__(self, message: str, rejections: dict[str, int] | None = None) -> None:
        super().__init__(message)
        self.rejections = {str(k): int(v) for k, v in (rejections or {}).items()}


def unknown_name(kind: str, value: object, choices: Iterable[str]) -> UnknownNameError:
    """Build the standard 'unknown X' error listing the valid choices."""
    listed = ", ".join(sorted(str(c) for c in choices))
    return UnknownNameError(f"unknown {kind} {value!r}; valid choices: {listed}")


__all__ = [
    "AssetError",
    "DexGraspError",
    "InfeasibleError",
    "InvalidArgumentError",
    "SimulationError",
    "SolverError",
    "UnknownNameError",
    "unknown_name",
]
