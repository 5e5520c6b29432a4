"""dexgrasp-bench end to end on one object, and the report tables on known counts."""

from __future__ import annotations

import csv
import json

import pytest
from dexgrasp_agents.benchmark import (
    BenchmarkResult,
    TrialResult,
    resolve_objects,
)
from dexgrasp_agents.benchmark.cli import main
from dexgrasp_agents.benchmark.tables import format_report
from dexgrasp_agents.planners import make_planner

from dexgrasp_env.errors import UnknownNameError


def test_cli_one_object_writes_consistent_outputs(tmp_path, capsys):
    out = tmp_path / "run"
    rc = main(
        [
            "--planner",
            "hardcoded",
            "--objects",
            "sugar_box",
            "--trials",
            "1",
            "--protocol",
            "lift",
            "--seed",
            "0",
            "--out",
            str(out),
            "--quiet",
        ]
    )
    assert rc == 0
    printed = capsys.readouterr().out
    assert "Seen objects grasp statistics" in printed and "Overall (1)" in printed
    for name in (
        "results.json",
        "results.csv",
        "success.png",
        "table.txt",
        "grasp_sugar_box.png",
    ):
        assert (out / name).stat().st_size > 0, name
    doc = json.loads((out / "results.json").read_text())
    rows = list(csv.DictReader((out / "results.csv").open()))
    assert len(doc["trials"]) == len(rows) == 1
    for trial, row in zip(doc["trials"], rows):
        assert row["object"] == trial["object"] == "sugar_box"
        assert int(row["seed"]) == trial["seed"] == 0
        assert (
            bool(int(row["success"])) == trial["success"] == trial["info"]["is_success"]
        )
        assert int(row["info.sim_steps"]) == trial["info"]["sim_steps"] > 0
        assert float(row["info.lift_height"]) == pytest.approx(
            trial["info"]["lift_height"]
        )
        assert len(trial["plan"]["q"]) == 22
    ok = sum(t["success"] for t in doc["trials"])
    assert doc["summary"]["overall"] == {"successes": ok, "trials": 1}
    assert f"{ok}/1" in printed


def test_unknown_planner_lists_valid_ones(capsys):
    assert main(["--planner", "magic", "--objects", "sugar_box", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "unknown planner 'magic'; valid choices:" in err and "hardcoded" in err
    assert "<module>:<factory>" in err
    with pytest.raises(UnknownNameError, match="valid choices: .*hardcoded"):
        make_planner("magic")


def test_resolve_objects():
    assert resolve_objects("seen") == ["sugar_box", "tomato_soup_can", "mustard_bottle"]
    assert resolve_objects("pear, sugar_box,pear") == ["pear", "sugar_box"]
    with pytest.raises(UnknownNameError, match=r"'teapot'.*novel.*sugar_box"):
        resolve_objects("teapot")


def test_tables_count_per_object_category_and_overall():
    trials = [TrialResult("sugar_box", "seen", t, t, t < 2) for t in range(3)]
    trials += [TrialResult("chips_can", "familiar", t, t, t == 0) for t in range(3)]
    text = format_report(BenchmarkResult("hardcoded", "lift", 0, trials))
    assert "| hardcoded | 2/3       | 2/3     | 66.7      |" in text
    assert "Familiar objects grasp statistics" in text and "33.3" in text
    assert "3/6" in text and "50.0%" in text and "Overall (2)" in text


def test_user_planner_by_import_path():
    planner = make_planner("dexgrasp_agents.planners.hardcoded:HardcodedPlanner")
    assert planner.name == "hardcoded"


def test_bad_import_path_names_it():
    from dexgrasp_env.errors import InvalidArgumentError

    with pytest.raises(InvalidArgumentError, match="no_such_module:Planner"):
        make_planner("no_such_module:Planner")
