"""Hands as data: the registry's names, aliases and errors, a hand registered inside a block,
and the hand-folder loader's checks against its MJCF."""

from __future__ import annotations

import json
import shutil
from dataclasses import replace
from pathlib import Path

import pytest

import dexgrasp_env
from dexgrasp_env.errors import AssetError, InvalidArgumentError, UnknownNameError
from dexgrasp_env.hand import (FINGER_SLICES, GRASP_FINGER_INDEX, HANDS, JOINT_NAMES, OPEN_FINGERS,
                               PAD_BAND, HandRegistry, get_hand, hand_mjspec, resolve_hand)
from dexgrasp_env.hand.allegro import allegro_spec
from dexgrasp_env.hand.folder import load_hand_folder

LEAP_FOLDER = Path(__file__).resolve().parents[2] / "assets" / "hand" / "leap_right"


def test_shipped_hands_and_the_old_default_name() -> None:
    assert {"allegro", "menagerie"} <= set(dexgrasp_env.list_hands())
    assert "builtin" not in dexgrasp_env.list_hands()  # an alias, not a second hand
    assert get_hand("builtin") is get_hand("allegro") is resolve_hand(None)
    assert dexgrasp_env.get_hand("allegro").name == "allegro"


def test_the_allegro_spec_is_the_layout() -> None:
    """The Allegro spec carries the layout constants the code used before (nothing moved)."""
    hand = get_hand("allegro")
    assert hand.joint_names == JOINT_NAMES and hand.nq == 22
    assert hand.finger_slices == FINGER_SLICES and hand.grasp_finger_index == GRASP_FINGER_INDEX
    assert hand.pad_band == PAD_BAND and hand.pad_depth == 0.004 and hand.squeeze_force == (3.0, 15.0)
    assert list(hand.open_fingers) == list(OPEN_FINGERS)
    assert dict(hand.idle_fingers) == {"rf": (0.0, -0.19, 0.0, 0.0)}
    assert hand.flexion[0] == (1, 2, 3)
    model = hand_mjspec("allegro").compile()
    assert tuple(model.joint(i).name for i in range(model.njnt)) == hand.joint_names


def test_unknown_hands_are_refused_naming_the_choices() -> None:
    with pytest.raises(UnknownNameError, match=r"unknown hand 'shadow'; valid choices: allegro, builtin"):
        get_hand("shadow")
    with pytest.raises(UnknownNameError, match=r"unknown hand 'shadow'.*allegro"):
        hand_mjspec("shadow")


def test_a_hand_registered_in_a_block_exists_only_there() -> None:
    copy = replace(allegro_spec(), name="allegro_copy", park_wrist=(0.0, 0.0, 0.55))
    with HANDS.registered(copy, aliases=("copy",)):
        assert "allegro_copy" in dexgrasp_env.list_hands()
        assert get_hand("copy") is copy
        with pytest.raises(InvalidArgumentError, match="already registered"):
            HANDS.register("allegro_copy", copy)
    assert "allegro_copy" not in dexgrasp_env.list_hands()
    with pytest.raises(UnknownNameError):
        get_hand("copy")


def test_a_private_registry_builds_each_spec_once() -> None:
    calls = []
    registry = HandRegistry()
    registry.register("a", lambda: calls.append(1) or replace(allegro_spec(), name="a"))
    assert registry.get("a") is registry.get("a") and calls == [1]
    with pytest.raises(InvalidArgumentError, match="non-empty"):
        registry.register(" b", allegro_spec())
    with pytest.raises(InvalidArgumentError, match="cannot be registered as"):
        registry.register("b", allegro_spec())


def test_a_spec_refuses_inconsistent_data() -> None:
    hand = allegro_spec()
    with pytest.raises(InvalidArgumentError, match="must bracket"):
        replace(hand, pad_depth=0.01)
    with pytest.raises(InvalidArgumentError, match="grasp_fingers"):
        replace(hand, grasp_fingers=("th", "ff", "xx"))
    with pytest.raises(InvalidArgumentError, match="open_fingers needs 16"):
        replace(hand, open_fingers=(0.0,) * 15)


def _folder(tmp_path: Path, **changes) -> Path:
    """A copy of the LEAP hand folder with ``hand.json`` keys replaced."""
    out = tmp_path / "hand"
    shutil.copytree(LEAP_FOLDER, out)
    data = json.loads((out / "hand.json").read_text())
    data.setdefault("squeeze_force_N", [0.6, 3.0])
    data.update(changes)
    (out / "hand.json").write_text(json.dumps(data))
    return out


def test_a_hand_folder_becomes_a_spec(tmp_path: Path) -> None:
    hand = load_hand_folder(_folder(tmp_path), "leap_copy")
    assert hand.name == "leap_copy" and hand.nq == 22 and hand.grasp_fingers == ("th", "ff", "mf")
    assert hand.flexion == ((0, 2, 3),) * 3 + ((2, 3),)  # LEAP's j0 is the MCP flexion
    assert dict(hand.idle_fingers) == {"rf": (-0.19, 0.0, 0.0, 0.0)}
    assert hand.pad_band == (-0.0011, -0.0001) and hand.servo.torque_limit == 0.28
    assert set(hand.contact_geoms[0]) == {"ff_tip", "ff_distal"}
    assert hand.max_finger_gap == 0.2643 and hand.max_thumb_reach == 0.3219


@pytest.mark.parametrize("changes, match", [
    ({"joint_names": [*json.loads((LEAP_FOLDER / "hand.json").read_text())["joint_names"][:6],
                      "ffj1", "ffj0", "ffj2", "ffj3", "mfj0", "mfj1", "mfj2", "mfj3",
                      "rfj0", "rfj1", "rfj2", "rfj3", "thj0", "thj1", "thj2", "thj3"]},
     "differ from joint_names"),
    ({"pad_sites": {"ff": "ff_pad", "mf": "mf_pad", "rf": "rf_pad", "th": "thumb_pad"}}, "not in the MJCF"),
    ({"servo": {"kp_Nm_per_rad": 3.0, "torque_limit_Nm": 0.5}}, "hand.json says kp 3.0, \\+-0.5"),
    ({"pad_depth_m": None}, "pad_depth"),
])
def test_a_hand_folder_is_checked_against_its_mjcf(tmp_path: Path, changes: dict, match: str) -> None:
    folder = _folder(tmp_path, **changes)
    if changes.get("pad_depth_m", 0) is None:
        data = json.loads((folder / "hand.json").read_text())
        del data["pad_depth_m"]
        (folder / "hand.json").write_text(json.dumps(data))
        match = "missing key 'pad_depth_m'"
    with pytest.raises(AssetError, match=match):
        load_hand_folder(folder)


def test_a_variant_changes_the_servos_of_the_simulated_model(tmp_path: Path) -> None:
    folder = _folder(tmp_path, variants={"strong": {"servo": {"torque_limit_Nm": 0.9},
                                                    "squeeze_force_N": [2.0, 8.0]}})
    hand = load_hand_folder(folder, "strong", variant="strong")
    assert hand.servo.torque_limit == 0.9 and hand.squeeze_force == (2.0, 8.0)
    model = hand.mjspec().compile()
    assert model.actuator("ffj1").forcerange.tolist() == [-0.9, 0.9]
    assert model.actuator("wrist_x").forcerange.tolist() == [-2000.0, 2000.0]
    with pytest.raises(AssetError, match="no variant 'weak'"):
        load_hand_folder(folder, variant="weak")
