"""docs/architecture.md, "Adding a hand", step by step: a hand folder (here a copy of the LEAP
folder under another name) becomes a spec, one catalog line registers it, and the env, the
generator's config and the planners take it by name."""

from __future__ import annotations

import shutil
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import dexgrasp_env  # noqa: F401 - registers DexGrasp-v0
from dexgrasp_agents.planners import make_planner
from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_env.errors import UnknownNameError
from dexgrasp_env.hand import HANDS, catalog
from dexgrasp_env.hand.folder import load_hand_folder

LEAP_FOLDER = Path(__file__).resolve().parents[2] / "assets" / "hand" / "leap_right"


@pytest.fixture()
def folder(tmp_path: Path) -> Path:
    """Step 1: the hand's folder (its MJCF on the wrist and its hand.json)."""
    out = tmp_path / "my_hand"
    shutil.copytree(LEAP_FOLDER, out)
    return out


def test_step_2_the_folder_is_checked_and_becomes_a_spec(folder: Path) -> None:
    spec = load_hand_folder(folder, "my_hand")
    assert spec.name == "my_hand" and spec.mjcf == folder / "leap_right.xml"
    assert spec.nq == 22 and spec.grasp_fingers == ("th", "ff", "mf")


def test_step_3_one_catalog_line_registers_it(folder: Path, monkeypatch) -> None:
    monkeypatch.setitem(catalog.HAND_FOLDERS, "my_hand", "my_hand")
    monkeypatch.setattr(catalog, "hand_folder", lambda name: folder.parent / name)
    registry = catalog._shipped()  # what importing the catalog builds
    assert "my_hand" in registry.names() and registry.get("my_hand").mjcf.parent == folder


def test_step_4_the_env_the_generator_and_the_planners_take_it(folder: Path) -> None:
    with HANDS.registered(load_hand_folder(folder, "my_hand")):
        env = gym.make("DexGrasp-v0", object_name="sugar_box", hand="my_hand",
                       point_cloud_mode="surface", n_points=128)
        try:
            obs, _ = env.reset(seed=0)
            assert env.unwrapped.physics.hand.name == "my_hand"
            np.testing.assert_allclose(obs["hand_q"][2], 0.6, atol=3e-3)  # parked
        finally:
            env.close()
        config = GenerateConfig(hand="my_hand")
        assert config.pad_band == (-0.0011, -0.0001) and config.certificate.squeeze_max == 3.0
        planner = make_planner("bilevel", hand="my_hand", warm_up=False)
        assert planner.options.hand == "my_hand"
    with pytest.raises(UnknownNameError, match="unknown hand 'my_hand'"):
        gym.make("DexGrasp-v0", hand="my_hand")


def test_a_shipped_hand_folder_registers_without_code() -> None:
    """Registering LEAP took the catalog line alone: its folder is registered by name."""
    assert catalog.HAND_FOLDERS["leap"] == "leap_right"
    assert HANDS.get("leap").mjcf == catalog.hand_folder("leap_right") / "leap_right.xml"
