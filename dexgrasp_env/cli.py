"""The command-line tools' one error contract (docs/cli.md).

Every console script (``dexgrasp-dataset``, ``dexgrasp-bench``, ``dexgrasp-train``,
``dexgrasp-plan``) runs its command through :func:`run_command`: a
:class:`~dexgrasp_env.errors.DexGraspError` ends it with one line on stderr,
``<prog>: error: <message>`` (no traceback: the message names the bad value or file and what was
expected), and the error's ``exit_code``; any other exception is a bug and keeps its traceback.
Exit statuses: 0 done, 1 ran and failed, 2 bad input or bad data, 3 robot error (argparse's own
usage errors exit 2 too).
"""

from __future__ import annotations

import sys
from collections.abc import Callable

from dexgrasp_env.errors import EXIT_BAD_INPUT, EXIT_DONE, EXIT_FAILED, EXIT_ROBOT, DexGraspError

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


__all__ = ["EXIT_CODES", "error_line", "run_command"]
