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
