"""dexgrasp-bench end to end: the report files, index.html's links, and clear errors on bad flags."""

from __future__ import annotations

import csv
import json
import re
from html.parser import HTMLParser

import pytest
from dexgrasp_agents.benchmark import resolve_objects
from dexgrasp_agents.benchmark.cli import main
from dexgrasp_agents.planners import make_planner

from dexgrasp_env.errors import UnknownNameError


class _Links(HTMLParser):
    def __init__(self):
        super().__init__()
        self.links = []

    def handle_starttag(self, tag, attrs):
        self.links += [v for k, v in attrs if k in ("href", "src") and v and not v.startswith("#")]


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "run"
    argv = ["--planners", "hardcoded,bench_testplanners:TimedTripod", "--objects",
            "sugar_box,soda_can", "--trials", "2,hardcoded=1", "--rejected-trials", "1",
            "--point-cloud", "surface", "--points", "256", "--out", str(out), "--no-progress"]
    return out, argv


def test_cli_writes_every_report_file_and_links_resolve(run, capsys):
    out, argv = run
    assert main(argv) == 0
    printed = capsys.readouterr().out
    assert "Table 1: object grasping statistics" in printed and "Overall (2) paper" in printed
    for name in ("report.md", "results.json", "trials.csv", "run.json", "index.html",
                 "success_per_object.png", "success_per_set.png", "tables/table1.csv",
                 "tables/table2.csv", "tables/table3.csv", "tables/table4.csv",
                 "tables/table5.csv", "tables/objects_seen.csv", "tables/per_object.csv"):
        assert (out / name).stat().st_size > 0, name
    parser = _Links()
    parser.feed((out / "index.html").read_text())
    assert len(parser.links) >= 15
    for link in parser.links:
        assert (out / link).is_file(), f"index.html links to missing {link}"
    images = [link for link in parser.links if link.startswith("images/")]
    assert {re.sub(r"-plan-\d+\.png$", "", i.split("/")[-1]) for i in images} >= {"sugar_box", "soda_can"}


def test_report_numbers_match_the_trials(run):
    out, _ = run
    doc = json.loads((out / "results.json").read_text())
    trials = doc["trials"]
    assert len(trials) == 1 * 2 + 2 * 2 + 2  # hardcoded 1, TimedTripod 2 + 1 rejected per object
    rows = list(csv.DictReader((out / "tables" / "per_object.csv").open()))
    for row in rows:
        mine = [t for t in trials if t["planner"] == row["planner"] and t["object"] == row["object"]
                and t["mode"] == "plan"]
        assert int(row["trials"]) == len(mine) and int(row["successes"]) == sum(t["success"] for t in mine)
    hard = next(r for r in rows if r["planner"] == "hardcoded" and r["object"] == "sugar_box")
    assert (hard["paper_successes"], hard["paper_trials"]) == ("3", "3")
    trial_rows = list(csv.DictReader((out / "trials.csv").open()))
    assert len(trial_rows) == len(trials)
    assert all(float(r["info.sim_steps"]) > 0 for r in trial_rows)
    assert "certificate.force_ratio" in trial_rows[0]


def test_resumed_cli_run_prints_the_same_tables(run, capsys):
    out, argv = run
    assert main(argv) == 0
    first = capsys.readouterr().out
    assert main(argv) == 0
    assert capsys.readouterr().out == first
    assert json.loads((out / "run.json").read_text())["trials"] == {
        "hardcoded": 1, "bench_testplanners:TimedTripod": 2}


@pytest.mark.parametrize("flag, value, expected", [
    ("--protocol", "shake", "argument --protocol: unknown value 'shake'; valid choices: lift, six_direction, tabletop"),
    ("--physics", "bullet", "argument --physics: unknown value 'bullet'; valid choices: default, dexgraspbench"),
    ("--backend", "dask", "argument --backend: unknown value 'dask'; valid choices: process, ray"),
    ("--point-cloud", "lidar", "argument --point-cloud: unknown value 'lidar'; valid choices: cameras, surface"),
    ("--object-mass", "7", "argument --object-mass: unknown value '7'; valid choices: assumed, known"),
    ("--seed", "x", "argument --seed: invalid int value: 'x'"),
    ("--quiet", None, "unrecognized arguments: --quiet"),
    ("--planners", "magic", "unknown planner 'magic'; valid choices: <module>:<factory>, "),
    ("--objects", "teapot", "unknown object, object set or mesh folder 'teapot'; valid choices:"),
    ("--trials", "three", "the count must be an integer >= 1, got 'three'"),
    ("--trials", "bilevel=6", "names 'bilevel', which is no planner of this run; valid names: hardcoded, cvae, *"),
    ("--trials", "cvae=6", "gives no count for planner 'hardcoded'"),
    ("--workers", "0", "--workers must be an integer >= 1, got 0"),
    ("--rejected-trials", "-1", "--rejected-trials must be >= 0"),
])
def test_bad_flags_name_the_valid_choices(flag, value, expected, capsys):
    assert main(["--objects", "sugar_box", "--no-progress", flag, *([] if value is None else [value])]) == 2
    err = capsys.readouterr().err
    assert err.startswith("dexgrasp-bench: error: ") and expected in err, err


def test_a_crashing_planner_is_counted_apart_warned_about_and_fails_the_run(tmp_path, capsys):
    """Before: exit 0, and report.md / index.html said 'No plan 1/1' as for an InfeasibleError;
    the crash text was only in trials.csv and results.json."""
    out = tmp_path / "run"
    argv = ["--planners", "bench_testplanners:Crashing,bench_testplanners:Refusing", "--objects",
            "gelatin_box", "--trials", "1", "--point-cloud", "surface", "--points", "128",
            "--no-render", "--out", str(out), "--no-progress"]
    assert main(argv) == 1
    printed = capsys.readouterr()
    assert "dexgrasp-bench: warning: 1 of 2 trial(s) crashed" in printed.err
    assert "Traceback (most recent call last)" in printed.err and "ZeroDivisionError" in printed.err
    rows = {r.split("|")[1].strip(): [c.strip() for c in r.split("|")[2:-1]]
            for r in printed.out.splitlines() if r.startswith("| bench_testplanners:")}
    crashing, refusing = rows["bench_testplanners:Crashing"], rows["bench_testplanners:Refusing"]
    assert crashing[-3:] == ["0/1", "1/1", "0/1"] and refusing[-3:] == ["1/1", "0/1", "0/1"]
    assert "0/1 (0.0%), 1 crashed" in crashing
    report = (out / "report.md").read_text()
    assert "**Warning: 1 trial(s) crashed**" in report and "ZeroDivisionError" in report
    assert "Crashed (sim)" in report and "0/1 (0.0%), 1 crashed" in report
    page = (out / "index.html").read_text()
    assert "Warning: 1 trial(s) crashed" in page and "<th>Crashed (sim)</th>" in page
    assert "0/1 (0.0%), 1 crashed" in page
    assert main(argv) == 1  # resumed: the crashed trial runs again, the refused one is read back
    assert "1 of 2 trial(s) crashed" in capsys.readouterr().err


def test_planner_alias_and_import_path():
    from dexgrasp_agents.benchmark.cli import build_parser

    assert build_parser().parse_args(["--planner", "x"]).planners == "x"
    assert make_planner("dexgrasp_agents.planners.hardcoded:HardcodedPlanner").name == "hardcoded"
    with pytest.raises(UnknownNameError, match="valid choices: .*hardcoded"):
        make_planner("magic")


def test_resolve_objects():
    assert resolve_objects("seen") == ["sugar_box", "tomato_soup_can", "mustard_bottle"]
    assert resolve_objects("pear, sugar_box,pear") == ["pear", "sugar_box"]
    with pytest.raises(UnknownNameError, match=r"'teapot'.*novel.*sugar_box"):
        resolve_objects("teapot")



def test_recorded_videos_are_linked(tmp_path):
    """A video next to a trial's image (what --video writes) is linked from index.html."""
    from dexgrasp_agents.benchmark.report.html import write_index
    from dexgrasp_agents.benchmark.results import BenchmarkResult, TrialResult

    (tmp_path / "images" / "p").mkdir(parents=True)
    for name in ("pear-plan-000.png", "pear-plan-000.gif"):
        (tmp_path / "images" / "p" / name).write_bytes(b"x")
    trial = TrialResult("p", "pear", "novel", 0, 0, True, image="images/p/pear-plan-000.png")
    write_index(BenchmarkResult([trial], out_dir=tmp_path), [], [], tmp_path / "index.html")
    parser = _Links()
    parser.feed((tmp_path / "index.html").read_text())
    assert "images/p/pear-plan-000.gif" in parser.links and "images/p/pear-plan-000.mp4" not in parser.links
