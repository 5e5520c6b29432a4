"""The generator with another hand: a hand registered in a test generates records (one worker,
in this process), the metadata names it with its pad band and depth, and ``validate`` replays
the records with the hand the metadata names (it refuses them once that hand is gone)."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.run.generation import generate
from dexgrasp_dataset.run.validate import validate
from dexgrasp_env.errors import UnknownNameError
from dexgrasp_env.hand import HANDS
from dexgrasp_env.hand.allegro import allegro_spec

COPY = replace(allegro_spec(), name="allegro_test", pad_band=(-0.0070, -0.0030), pad_depth=0.0045)
"""The Allegro under another name with its own pad band and IK depth."""


def _tiny(hand: str) -> GenerateConfig:
    return GenerateConfig(rest_poses=1, points=48, max_grasps_per_pose=4, seed=3, certify=False,
                          certificates=False, hand=hand)


def test_a_hand_registered_in_a_test_generates_and_validates(tmp_path: Path) -> None:
    out = tmp_path / "grasps"
    with HANDS.registered(COPY):
        config = _tiny("allegro_test")
        assert (config.pad_band, config.pad_depth) == (COPY.pad_band, COPY.pad_depth)
        assert config.certificate.pad_penetration == (0.0030, 0.0070)
        summary = generate("sugar_box", out, config, workers=1, progress=False)
        assert not summary.failures and summary.records > 0, summary
        info = json.loads((out / "meta" / "info.json").read_text())
        assert info["hand"]["name"] == info["parameters"]["hand"] == "allegro_test"
        assert info["parameters"]["pad_band"] == [-0.0070, -0.0030]
        table = validate(out, tmp_path / "v.parquet", workers=1, progress=False)
        assert table.num_rows == summary.records
    shard = next(out.glob("shard-*.parquet"))
    assert pq.read_table(shard).num_rows > 0
    with pytest.raises(UnknownNameError, match="unknown hand 'allegro_test'"):
        validate(out, tmp_path / "v2.parquet", workers=1, progress=False)


def test_the_default_hand_keeps_the_allegro_parameters() -> None:
    config = GenerateConfig()
    assert config.hand == "allegro" and GenerateConfig(hand="builtin").hand == "allegro"
    assert (config.pad_depth, config.pad_band, config.ik_tol) == (0.004, (-0.0068, -0.0032), 1e-3)
    assert (config.max_finger_gap, config.max_thumb_reach) == (0.24, 0.32)
    assert (config.certificate.squeeze_min, config.certificate.squeeze_max) == (3.0, 15.0)


def test_an_unknown_hand_is_refused_by_the_generator() -> None:
    with pytest.raises(UnknownNameError, match=r"unknown hand 'shadow'; valid choices: allegro, builtin"):
        GenerateConfig(hand="shadow")
