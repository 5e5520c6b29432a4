"""The README says what it does: its examples print what it shows, its commands and links exist.

- Every ```python block is followed by a ```text block, the output it prints; the block runs in a
  fresh interpreter (in a temporary folder) and its stdout must be exactly that text.
- Every ```console block holds ``$ command`` lines, each followed by its output; each command
  runs (console scripts of this interpreter's environment first on PATH) and must print exactly
  that.
- The Quickstart holds exactly the two commands that ``.ci/run`` runs (install and run the main
  job; the tests), read with ``.ci/run``'s own ``awk`` program. Neither is run here (the first
  is the whole install and a benchmark); ``.ci/run`` runs them on a clean clone.
- Every ``--flag`` of a ``dexgrasp-*`` command the README shows (in code blocks or inline)
  appears in that command's ``--help``; every relative link and image points to a file; the
  README stays within 1,500 words.
"""

from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
TEXT = README.read_text()
FENCE = re.compile(r"^```(\w*)\n(.*?)^```\n", flags=re.S | re.M)
BLOCKS = [(m.group(1), m.group(2), m.start(), m.end()) for m in FENCE.finditer(TEXT)]
BIN = Path(sys.executable).parent


def _examples() -> list[tuple[str, str]]:
    """(code, expected stdout) of every python block and the text block right after it."""
    out = []
    for i, (lang, body, _, end) in enumerate(BLOCKS):
        if lang != "python":
            continue
        nxt = BLOCKS[i + 1] if i + 1 < len(BLOCKS) else None
        follows = nxt is not None and nxt[0] == "text" and not TEXT[end:nxt[2]].strip()
        out.append((body, nxt[1] if follows else None))
    return out


def _console() -> list[tuple[str, str]]:
    """(command, expected stdout) of every ``$ `` line of the console blocks."""
    out: list[tuple[str, list[str]]] = []
    for lang, body, _, _ in BLOCKS:
        if lang != "console":
            continue
        for line in body.splitlines():
            if line.startswith("$ "):
                out.append((line[2:], []))
            else:
                assert out, f"console block output before any '$ ' command: {line!r}"
                out[-1][1].append(line)
    return [(cmd, "\n".join(lines)) for cmd, lines in out]


EXAMPLES = _examples()
CONSOLE = _console()


def _env() -> dict[str, str]:
    return {**os.environ, "MUJOCO_GL": "egl", "OMP_NUM_THREADS": "1",
            "PATH": f"{BIN}{os.pathsep}{os.environ.get('PATH', '')}"}


def _lines(text: str) -> list[str]:
    return [line.rstrip() for line in text.strip().splitlines()]


def test_readme_has_examples() -> None:
    assert len(EXAMPLES) >= 3 and CONSOLE


@pytest.mark.parametrize("index", range(len(EXAMPLES)))
def test_readme_example_prints_what_the_readme_shows(index: int, tmp_path: Path) -> None:
    code, expected = EXAMPLES[index]
    assert expected is not None, f"python example {index} has no ```text block of its output after it"
    result = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=_env(),
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    assert _lines(result.stdout) == _lines(expected), result.stderr[-2000:]


@pytest.mark.parametrize("index", range(len(CONSOLE)))
def test_readme_console_command_prints_what_the_readme_shows(index: int, tmp_path: Path) -> None:
    command, expected = CONSOLE[index]
    result = subprocess.run(["bash", "-euo", "pipefail", "-c", command], cwd=tmp_path, env=_env(),
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    assert _lines(result.stdout) == _lines(expected), result.stderr[-2000:]


def _quickstart() -> list[str]:
    """The first fenced block after the Quickstart heading, as .ci/run reads it."""
    section = re.split(r"^#+ .*[Qq]uickstart.*$", TEXT, maxsplit=1, flags=re.M)[1]
    body = FENCE.search(section).group(2)
    return [line for line in body.splitlines() if line.strip()]


def test_quickstart_is_the_two_commands_ci_runs() -> None:
    commands = _quickstart()
    assert len(commands) == 2, commands
    install, tests = commands
    assert "pip install -e" in install and "dexgrasp-bench" in install
    assert "pytest" in tests
    awk = re.search(r"awk '([^']*)' README\.md", (ROOT / ".ci" / "run").read_text())
    assert awk, ".ci/run no longer reads the Quickstart with awk: keep this test in step with it"
    if shutil.which("awk") is None:
        pytest.skip("no awk here")
    ci = subprocess.run(["awk", awk.group(1), str(README)], capture_output=True, text=True,
                        check=True).stdout.splitlines()
    assert ci == commands


def _tool_commands() -> list[list[str]]:
    """Every dexgrasp-* command line shown: code blocks (bash, console) and inline code."""
    found = []
    for lang, body, _, _ in BLOCKS:
        lines = body.splitlines()
        if lang == "console":  # the commands, not their output
            lines = [line[2:] for line in lines if line.startswith("$ ")]
        if lang in ("bash", "console"):
            for line in lines:
                found += re.split(r"&&|;", line)
    prose = FENCE.sub("", TEXT)
    found += re.findall(r"`(dexgrasp-[a-z]+[^`]*)`", prose)
    commands = []
    for part in found:
        tokens = shlex.split(part.replace("\n", " "))
        tokens = [Path(t).name if t.endswith(tuple(f"dexgrasp-{n}" for n in
                                                    ("bench", "dataset", "plan", "train"))) else t
                  for t in tokens]
        if tokens and tokens[0].startswith("dexgrasp-"):
            commands.append(tokens)
    return commands


def _flags_by_tool() -> dict[tuple[str, ...], set[str]]:
    """The flags used with each command (tool and subcommands, which come before any flag)."""
    used: dict[tuple[str, ...], set[str]] = {}
    for tokens in _tool_commands():
        head = [tokens[0]]
        for token in tokens[1:]:
            if token.startswith("-"):
                break
            head.append(token)
        used.setdefault(tuple(head), set()).update(t.split("=")[0] for t in tokens if t.startswith("--"))
    return used


FLAGS = _flags_by_tool()


def test_readme_shows_tool_commands() -> None:
    assert {head[0] for head in FLAGS} >= {"dexgrasp-bench", "dexgrasp-plan"}


@pytest.mark.parametrize("head", sorted(FLAGS), ids=" ".join)
def test_readme_command_flags_exist(head: tuple[str, ...]) -> None:
    result = subprocess.run([str(BIN / head[0]), *head[1:], "--help"], env=_env(),
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr[-2000:]
    missing = {f for f in FLAGS[head]
               if not re.search(rf"(?<![\w-]){re.escape(f)}(?![\w-])", result.stdout)}
    assert not missing, f"{sorted(missing)} not in `{' '.join(head)} --help`"


def test_readme_links_point_to_files() -> None:
    targets = re.findall(r"\]\(([^)\s]+)\)", TEXT)
    local = [t for t in targets if not re.match(r"[a-z]+:", t) and not t.startswith("#")]
    assert local
    missing = [t for t in local if not (ROOT / t.split("#")[0]).exists()]
    assert not missing, missing


def test_readme_anchors_exist() -> None:
    headings = {re.sub(r"[^\w\- ]", "", h.strip().lower()).replace(" ", "-")
                for h in re.findall(r"^#+ (.*)$", TEXT, flags=re.M)}
    anchors = re.findall(r"\]\(#([^)]+)\)", TEXT)
    assert set(anchors) <= headings, set(anchors) - headings


def test_readme_is_short() -> None:
    assert len(TEXT.split()) <= 1500  # wc -w
