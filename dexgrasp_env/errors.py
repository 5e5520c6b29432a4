"""The project's single exception hierarchy.

Every message names the bad value, what was expected, and (where there is a finite set) the valid
choices, so that a user can fix the call without reading the source.

Each class carries the exit status a command-line tool returns when it ends in that error
(``exit_code``; docs/cli.md): :data:`EXIT_BAD_INPUT` for bad input or bad data (the default),
:data:`EXIT_FAILED` for a run that went ahead and failed (a solver, a simulation, no plan), and
:data:`EXIT_ROBOT` for robot errors (``dexgrasp_agents.robot.errors``).
"""

from __future__ import annotations

from collections.abc import Iterable


EXIT_DONE = 0
"""Exit status: the command did what was asked."""
EXIT_FAILED = 1
"""Exit status: the command ran and failed (a trial crashed, no plan validated, a solver or a
simulation failed)."""
EXIT_BAD_INPUT = 2
"""Exit status: bad input or bad data (an argument, a config or dataset file); nothing ran."""
EXIT_ROBOT = 3
"""Exit status: the robot failed while connecting or executing."""


class DexGraspError(Exception):
    """Base class of every error raised by dexgrasp on bad input or an impossible request.

    Attributes:
        exit_code: what a command-line tool ending in this error returns (class attribute).
    """

    exit_code: int = EXIT_BAD_INPUT


class InvalidArgumentError(DexGraspError, ValueError):
    """An argument has the wrong shape, type, or a value outside its domain (NaN, mu <= 0, ...)."""


class UnknownNameError(DexGraspError, KeyError):
    """A name (object, protocol, planner, frame, physics preset ...) is not one of the valid choices."""

    def __str__(self) -> str:  # KeyError would otherwise quote the whole message
        return str(self.args[0]) if self.args else ""


class AssetError(DexGraspError, OSError):
    """A model or mesh file is missing, unreadable, or cannot be turned into a simulation asset."""


class DatasetError(DexGraspError, ValueError):
    """A file of a dataset folder is missing, unreadable or inconsistent with the rest (a corrupt
    ``meta/info.json``, a truncated shard, a row count that disagrees with the manifest); the
    message names the file and what was expected."""


class SimulationError(DexGraspError, RuntimeError):
    """MuJoCo reported an unrecoverable state (instability, NaN) during a simulation."""

    exit_code = EXIT_FAILED


class SolverError(DexGraspError, RuntimeError):
    """A numerical solver (QP, LP, IK) failed to return a solution it should have found."""

    exit_code = EXIT_FAILED


class WorkerError(DexGraspError, RuntimeError):
    """A worker process died while running a task (killed, out of memory, a crash in native
    code, or a script without a ``__main__`` guard whose spawned workers cannot start)."""

    exit_code = EXIT_FAILED


class InfeasibleError(DexGraspError, RuntimeError):
    """A planner or solver found no solution satisfying the constraints.

    Attributes:
        rejections: what rejected the candidates tried, as counts by reason (for example
            ``{"certificate:load": 9, "refine": 2}``); empty when the raiser recorded none.
    """

    exit_code = EXIT_FAILED

    def __init__(self, message: str, rejections: dict[str, int] | None = None) -> None:
        super().__init__(message)
        self.rejections = {str(k): int(v) for k, v in (rejections or {}).items()}


def unknown_name(kind: str, value: object, choices: Iterable[str]) -> UnknownNameError:
    """Build the standard 'unknown X' error listing the valid choices."""
    listed = ", ".join(sorted(str(c) for c in choices))
    return UnknownNameError(f"unknown {kind} {value!r}; valid choices: {listed}")


__all__ = [
    "EXIT_BAD_INPUT",
    "EXIT_DONE",
    "EXIT_FAILED",
    "EXIT_ROBOT",
    "AssetError",
    "DatasetError",
    "DexGraspError",
    "InfeasibleError",
    "InvalidArgumentError",
    "SimulationError",
    "SolverError",
    "UnknownNameError",
    "WorkerError",
    "unknown_name",
]
