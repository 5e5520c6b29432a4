"""``dexgrasp-dataset generate --hand leap``: the records' metadata names the LEAP hand with its
pad band, and ``validate`` replays them with the hand the metadata names."""

from __future__ import annotations

import json
from pathlib import Path

from dexgrasp_dataset.run import validate as validate_module
from dexgrasp_dataset.run.cli import main


def test_generate_with_the_leap_hand_and_validate(tmp_path: Path, monkeypatch, capsys) -> None:
    out = tmp_path / "grasps"
    assert main(["generate", "--objects", "sugar_box", "--rest-poses", "1", "--points", "48",
                 "--max-grasps-per-pose", "4", "--seed", "3", "--no-certify", "--no-certificates",
                 "--workers", "1", "--hand", "leap", "--out", str(out), "--no-progress"]) == 0
    info = json.loads((out / "meta" / "info.json").read_text())
    assert info["hand"] == {"source": "leap", "name": "leap", "model": "leap_right.xml"}
    params = info["parameters"]
    assert params["hand"] == "leap" and params["pad_band"] == [-0.0011, -0.0001]
    assert params["pad_depth"] == 0.0005 and params["ik_tol"] == 0.0004
    assert (params["certificate"]["squeeze_min"], params["certificate"]["squeeze_max"]) == (0.6, 3.0)
    assert "wrote" in capsys.readouterr().out
    hands = []
    replay = validate_module.replay_shard
    monkeypatch.setattr(validate_module, "replay_shard",
                        lambda *a: hands.append(a[4]) or replay(*a))
    table = validate_module.validate(out, tmp_path / "lift.parquet", workers=1, progress=False)
    assert hands and set(hands) == {"leap"}
    assert table.num_rows > 0 and not any(table.column("diverged").to_pylist())
