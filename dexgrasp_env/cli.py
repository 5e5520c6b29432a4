"""The command-line tools' one error contract (docs/cli.md).

Every console script (``dexgrasp-dataset``, ``dexgrasp-bench``, ``dexgrasp-train``,
``dexgrasp-plan``) runs its command through :func:`run_command`: a
:class:`~dexgrasp_env.errors.DexGraspError` ends it with one line on stderr,
``<prog>: error: <message>`` (no traceback: the message names the bad value or file and what was
expected), and the error's ``exit_code``; any other exception is a bug and keeps its traceback.
Exit statuses: 0 done, 1 ran and failed, 2 bad input or bad data, 3 robot error (argparse's own
usage errors exit 2 too).

The tools also share their command-line conventions (docs/cli.md, "Flags"): each builds its
parser with :class:`ArgumentParser` (every default shown in ``--help`` by :class:`HelpFormatter`;
a usage error, e.g. a value outside an option's ``choices``, reported as one line and exit 2 like
the project's own errors, when parsing runs inside :func:`run_command`); :func:`add_no_progress`
is the one progress switch; the choice lists come from the registries (:func:`protocol_choices`,
:func:`object_set_choices`).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable

from dexgrasp_env.errors import (EXIT_BAD_INPUT, EXIT_DONE, EXIT_FAILED, EXIT_ROBOT, DexGraspError,
                                 InvalidArgumentError)

EXIT_CODES = {EXIT_DONE: "done", EXIT_FAILED: "ran and failed", EXIT_BAD_INPUT: "bad input or bad data",
              EXIT_ROBOT: "robot error"}
"""Every exit status a dexgrasp command returns, and what it means."""


def run_command(prog: str, command: Callable[[], int]) -> int:
    """``command()``'s exit status, or the status of the DexGraspError it raised (reported on
    stderr as one line)."""
    try:
        return int(command())
    except DexGraspError as err:
        print(error_line(prog, err), file=sys.stderr)
        return int(err.exit_code)


def error_line(prog: str, err: BaseException) -> str:
    """``"<prog>: error: <message>"`` on one line (a multi-line message joined with ' / ')."""
    text = " / ".join(line.strip() for line in str(err).splitlines() if line.strip())
    return f"{prog}: error: {text or type(err).__name__}"


class HelpFormatter(argparse.HelpFormatter):
    """``--help`` with each option's default: ``(default: X)`` is appended to the help of every
    option whose default is a value. A default of None, a switch's False and a required option
    show nothing (their help says what leaving them out means)."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        default = action.default
        if (default is None or default is argparse.SUPPRESS or isinstance(default, bool)
                or action.required or not action.option_strings or "%(default)" in text):
            return text
        return f"{text} (default: %(default)s)"


class ArgumentParser(argparse.ArgumentParser):
    """``argparse.ArgumentParser`` with the tools' conventions: :class:`HelpFormatter` (also for
    its sub-command parsers), a value outside ``choices`` named as ``unknown value 'x'; valid
    choices: a, b``, and every usage error (an unknown flag, a missing argument, a bad value)
    raised as :class:`~dexgrasp_env.errors.InvalidArgumentError` (exit 2) instead of printing
    the usage and exiting, so that :func:`run_command` reports it as one line."""

    def __init__(self, *args, **kwargs) -> None:
        kwargs.setdefault("formatter_class", HelpFormatter)
        super().__init__(*args, **kwargs)

    def error(self, message: str):  # noqa: D401 - argparse's hook
        raise InvalidArgumentError(f"{message} (see {self.prog} --help)")

    def _check_value(self, action: argparse.Action, value) -> None:
        if action.choices is not None and value not in action.choices:
            listed = ", ".join(str(c) for c in action.choices)
            raise argparse.ArgumentError(action, f"unknown value {value!r}; valid choices: {listed}")


def add_no_progress(parser: argparse.ArgumentParser) -> None:
    """The progress switch every tool shares: ``--no-progress`` (``args.no_progress``)."""
    parser.add_argument("--no-progress", action="store_true",
                        help="no progress bar (logs, scripts, CI)")


def protocol_choices() -> tuple[str, ...]:
    """The evaluation protocols a ``--protocol`` flag accepts: the registry's
    (:func:`dexgrasp_env.list_protocols`, read when the parser is built)."""
    from dexgrasp_env.execution import list_protocols

    return tuple(list_protocols())


def hand_choices() -> tuple[str, ...]:
    """The hands a ``--hand`` flag accepts: the registry's names and aliases
    (:func:`dexgrasp_env.list_hands` and ``"builtin"``, read when the parser is built)."""
    from dexgrasp_env.hand import HANDS

    return HANDS.names(aliases=True)


def object_set_choices() -> tuple[str, ...]:
    """The object-set names an ``--objects`` list accepts: ``all`` and the catalog's sets."""
    from dexgrasp_env.objects.catalog import SETS

    return ("all", *SETS)


__all__ = ["EXIT_CODES", "ArgumentParser", "HelpFormatter", "add_no_progress", "error_line", "hand_choices", "object_set_choices",
           "protocol_choices", "run_command"]
