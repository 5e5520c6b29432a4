"""The distribution installs exactly the three import packages and their data."""

from __future__ import annotations

import importlib
import importlib.resources
import sys
from pathlib import Path

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

REPO = Path(__file__).resolve().parents[1]
FOLDERS = {"dexgrasp_env": "dexgrasp_env", "dexgrasp_dataset": "dataset", "dexgrasp_agents": "agents"}


def _pyproject() -> dict:
    return tomllib.loads((REPO / "pyproject.toml").read_text())


def _expected_packages() -> set[str]:
    expected = {"dexgrasp_env.assets"}
    for name, folder in FOLDERS.items():
        for init in (REPO / folder).rglob("__init__.py"):
            rel = init.parent.relative_to(REPO / folder).parts
            expected.add(".".join((name, *rel)))
    return expected


def test_every_subpackage_is_listed() -> None:
    listed = set(_pyproject()["tool"]["setuptools"]["packages"])
    missing = _expected_packages() - listed
    assert not missing, f"add these to [tool.setuptools] packages in pyproject.toml: {sorted(missing)}"


def test_import_names_map_to_folders() -> None:
    for name, folder in FOLDERS.items():
        module = importlib.import_module(name)
        assert Path(module.__file__).resolve().parent == (REPO / folder).resolve()


def test_hand_asset_is_package_data() -> None:
    xml = importlib.resources.files("dexgrasp_env.assets") / "hand" / "allegro_right.xml"
    assert xml.is_file()


def test_torch_pin_admits_the_local_cpu_wheel() -> None:
    from packaging.requirements import Requirement

    deps = [Requirement(d) for d in _pyproject()["project"]["dependencies"]]
    torch = next(d for d in deps if d.name == "torch")
    assert torch.specifier.contains("2.13.0")


# Declared runtime dependencies that the packages never import by name: each is loaded at run
# time by the library named here (a backend), so it must stay declared.
RUNTIME_BACKENDS = {
    "clarabel": "cvxpylayers / diffcp (solve_method='Clarabel', grasp/lower_level.py)",
    "rtree": "trimesh (proximity and ray queries)",
    "manifold3d": "trimesh.boolean.union(engine='manifold') (objects/decompose.py)",
    "imageio-ffmpeg": "imageio (mp4 videos)",
    "pillow": "imageio and matplotlib (PNG files)",
}
IMPORT_NAMES = {"pytorch-kinematics": "pytorch_kinematics", "imageio-ffmpeg": "imageio_ffmpeg",
                "pillow": "PIL"}


def _imported_top_level_names() -> set[str]:
    import ast

    names: set[str] = set()
    for folder in FOLDERS.values():
        for path in (REPO / folder).rglob("*.py"):
            for node in ast.walk(ast.parse(path.read_text())):
                if isinstance(node, ast.Import):
                    names.update(a.name.split(".")[0] for a in node.names)
                elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                    names.add(node.module.split(".")[0])
    return names


def test_every_dependency_is_used() -> None:
    """A declared dependency is imported by the packages or is a named runtime backend
    (dm-control was declared and never imported; docs/architecture.md says why it is not)."""
    from packaging.requirements import Requirement

    imported = _imported_top_level_names()
    unused = []
    for dep in _pyproject()["project"]["dependencies"]:
        name = Requirement(dep).name.lower()
        module = IMPORT_NAMES.get(name, name.replace("-", "_"))
        if module not in imported and name not in RUNTIME_BACKENDS:
            unused.append(name)
    assert not unused, f"declared in pyproject.toml but never imported: {unused}"
