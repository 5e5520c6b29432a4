"""The architecture, checked from the code's own imports (every ``import`` statement, including
imports inside functions and under ``TYPE_CHECKING``):

- the three packages depend one way: ``dexgrasp_env`` <- ``dexgrasp_dataset`` <- ``dexgrasp_agents``;
- no import cycle between modules, and none between the sub-packages of a package (so each
  sub-package sits on a layer above the ones it uses);
- no module over 300 lines except the declared exception, no folder over 20% of the lines;
- the ``grep`` counts of docs/architecture.md ("One success rule, one schedule, one registry")
  hold.
"""

from __future__ import annotations

import ast
import re
import subprocess
from collections import defaultdict
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = {"dexgrasp_env": ROOT / "dexgrasp_env", "dexgrasp_dataset": ROOT / "dataset",
            "dexgrasp_agents": ROOT / "agents"}
ORDER = ["dexgrasp_env", "dexgrasp_dataset", "dexgrasp_agents"]
LONG_FILES = {"dexgrasp_env/grasp/exact_kernel.py"}  # numba caches per file: the kernel stays whole
MAX_LINES, MAX_FOLDER_SHARE = 300, 0.20


def module_files() -> dict[str, Path]:
    """Dotted module name -> file, for every module of the three packages."""
    out = {}
    for pkg, folder in PACKAGES.items():
        for path in folder.rglob("*.py"):
            parts = path.relative_to(folder).with_suffix("").parts
            parts = parts[:-1] if parts[-1] == "__init__" else parts
            out[".".join((pkg, *parts))] = path
    return out


def imports_of(path: Path, name: str, modules: set[str]) -> set[str]:
    """The project modules that ``path`` (module ``name``) imports, anywhere in the file."""
    is_pkg = path.name == "__init__.py"
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = name.split(".")[: len(name.split(".")) - node.level + (1 if is_pkg else 0)]
                base = ".".join([*anchor, *([base] if base else [])])
            for alias in node.names:
                sub = f"{base}.{alias.name}"
                out.add(sub if sub in modules else base)
    return {m for m in out if m in modules and m != name}


@pytest.fixture(scope="module")
def graph() -> dict[str, set[str]]:
    files = module_files()
    return {name: imports_of(path, name, set(files)) for name, path in files.items()}


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One cycle of ``graph`` as a list of nodes (first == last), or None."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == 1:
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state and (found := visit(nxt)):
                return found
        stack.pop()
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state and (found := visit(node)):
            return found
    return None


def test_packages_depend_one_way(graph):
    bad = [(a, b) for a, deps in graph.items() for b in deps
           if ORDER.index(b.split(".")[0]) > ORDER.index(a.split(".")[0])]
    assert not bad, f"imports against the layer order {' <- '.join(ORDER)}: {bad}"


def test_no_module_import_cycle(graph):
    cycle = _cycle(graph)
    assert cycle is None, f"import cycle: {' -> '.join(cycle)}"


def _subpackage(module: str) -> str:
    parts = module.split(".")
    return ".".join(parts[:2])


def test_no_subpackage_cycle(graph):
    """Sub-packages (and top-level modules) of each package form a DAG: layers, not a knot."""
    sub: dict[str, set[str]] = defaultdict(set)
    for a, deps in graph.items():
        for b in deps:
            sa, sb = _subpackage(a), _subpackage(b)
            if sa != sb and a.split(".")[0] == b.split(".")[0] and "." in sa and "." in sb:
                sub[sa].add(sb)
    cycle = _cycle(dict(sub))
    assert cycle is None, f"sub-package cycle: {' -> '.join(cycle)}"


def test_cycle_detector_finds_a_planted_cycle():
    planted = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert _cycle(planted) is not None
    assert _cycle({"a": {"b"}, "b": set(), "d": {"a", "b"}}) is None


def test_file_and_folder_sizes():
    files = module_files()
    lines = {p: len(p.read_text().splitlines()) for p in files.values()}
    long = [str(p.relative_to(ROOT)) for p, n in lines.items()
            if n > MAX_LINES and str(p.relative_to(ROOT)) not in LONG_FILES]
    assert not long, f"files over {MAX_LINES} lines: {long}"
    total = sum(lines.values())
    folders: dict[Path, int] = defaultdict(int)
    for p, n in lines.items():
        folders[p.parent] += n
    big = {str(f.relative_to(ROOT)): round(n / total, 3) for f, n in folders.items()
           if n / total > MAX_FOLDER_SHARE}
    assert not big, f"folders over {MAX_FOLDER_SHARE:.0%} of {total} lines: {big}"


def _grep_lines() -> list[tuple[str, int]]:
    text = (ROOT / "docs" / "architecture.md").read_text()
    block = text.split("## One success rule, one schedule, one registry", 1)[1]
    block = re.search(r"```sh\n(.*?)```", block, flags=re.S).group(1)
    found = [re.fullmatch(r"(.*\S)\s+# (\d+)\b.*", line) for line in block.splitlines()]
    return [(m.group(1), int(m.group(2))) for m in found if m]


def test_the_architecture_greps_give_their_counts():
    lines = _grep_lines()
    assert len(lines) >= 8
    for command, count in lines:
        out = subprocess.run(["bash", "-c", command], cwd=ROOT, capture_output=True, text=True,
                             check=True).stdout
        assert int(out.strip()) == count, (command, out)
