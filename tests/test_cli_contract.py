"""The four console scripts share one exit-code contract (docs/cli.md): bad input exits 2 with
one line ``<prog>: error: ...`` on stderr and no traceback, in a fresh process as a user runs it."""

from __future__ import annotations

import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from dexgrasp_env.cli import EXIT_CODES, error_line, run_command
from dexgrasp_env.errors import (EXIT_BAD_INPUT, EXIT_FAILED, DatasetError, InfeasibleError,
                                 InvalidArgumentError, SimulationError)

ROOT = Path(__file__).resolve().parents[1]
SCRIPTS = {"dexgrasp-dataset": "dexgrasp_dataset.run.cli", "dexgrasp-bench": "dexgrasp_agents.benchmark.cli",
           "dexgrasp-train": "dexgrasp_agents.training.cli", "dexgrasp-plan": "dexgrasp_agents.deploy.cli"}


def test_the_console_scripts_are_these_modules_mains():
    scripts = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]
    assert scripts == {name: f"{module}:main" for name, module in SCRIPTS.items()}


@pytest.mark.parametrize("prog, argv, names", [
    ("dexgrasp-dataset", ["stats", "{tmp}"], "is not a dataset folder: no meta/info.json"),
    ("dexgrasp-dataset", ["generate", "--objects", "teapot", "--out", "{tmp}/o"], "'teapot'"),
    ("dexgrasp-bench", ["--protocol", "shake"], "unknown value 'shake'; valid choices: lift"),
    ("dexgrasp-bench", ["--objects", "teapot"], "unknown object, object set or mesh folder 'teapot'"),
    ("dexgrasp-dataset", ["generate", "--quiet"], "unrecognized arguments: --quiet"),
    ("dexgrasp-train", ["cvae", "--out", "{tmp}/run"], "the following arguments are required: --data"),
    ("dexgrasp-plan", ["--robot", "sim", "--planner", "hardcoded", "--object-mass", "1", "--out",
                       "{tmp}/p"], "unrecognized arguments: --object-mass 1"),
    ("dexgrasp-train", ["cvae", "--data", "{tmp}", "--out", "{tmp}/run"], "is not a dataset folder"),
    ("dexgrasp-plan", ["--robot", "sim", "--planner", "magic", "--out", "{tmp}/p"],
     "unknown planner 'magic'; valid choices:"),
])
def test_bad_input_exits_2_with_one_line_and_no_traceback(prog, argv, names, tmp_path):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    done = subprocess.run([sys.executable, "-m", SCRIPTS[prog], *argv], capture_output=True,
                          text=True, timeout=300, cwd=tmp_path)
    lines = [line for line in done.stderr.splitlines() if line.strip()]
    assert done.returncode == 2, done.stderr
    assert "Traceback" not in done.stderr
    assert len(lines) == 1 and lines[0].startswith(f"{prog}: error: ") and names in lines[0]


def test_each_error_class_carries_its_exit_status(capsys):
    assert run_command("x", lambda: 0) == 0
    for err, code in ((InvalidArgumentError("bad"), 2), (DatasetError("meta/info.json"), 2),
                      (SimulationError("diverged"), 1), (InfeasibleError("none"), 1)):
        def fail(err=err):
            raise err
        assert run_command("x", fail) == code
        assert capsys.readouterr().err == f"x: error: {err}\n"
    with pytest.raises(ZeroDivisionError):  # a bug keeps its traceback
        run_command("x", lambda: 1 / 0)
    assert error_line("x", InvalidArgumentError("two\nlines")) == "x: error: two / lines"
    assert (EXIT_BAD_INPUT, EXIT_FAILED) == (2, 1)


def test_docs_cli_md_documents_exactly_these_exit_codes():
    text = (ROOT / "docs" / "cli.md").read_text()
    rows = dict(re.findall(r"^\| (\d) \| ([^|]+?) \|", text, flags=re.M))
    assert {int(k): v for k, v in rows.items()} == EXIT_CODES
    assert "docs/cli.md" in (ROOT / "README.md").read_text()
