"""Trials give the same results for any worker count, and a killed run resumes from its files."""

from __future__ import annotations

import json
import shutil

import pytest
from dexgrasp_agents.benchmark import run_benchmark
from dexgrasp_agents.benchmark.schedule import TrialKey
from dexgrasp_agents.benchmark.store import trial_path

from dexgrasp_env.errors import InvalidArgumentError

PLANNERS = "hardcoded,bench_testplanners:TimedTripod"
FAST = dict(point_cloud="surface", n_points=256, render=False, progress=False)


def _outcome(result):
    """Every recorded term except the wall-clock ones."""
    out = []
    for t in result.trials:
        d = t.to_dict()
        d.pop("plan_time"), d.pop("exec_time")
        if d["plan"]:
            d["plan"]["metadata"].pop("timings", None)
        out.append(d)
    return out


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    out = tmp_path_factory.mktemp("serial")
    return run_benchmark(PLANNERS, "sugar_box,soda_can", 2, out_dir=out, workers=1,
                         rejected_trials=1, report=False, **FAST)


def test_two_workers_give_the_same_results(serial, tmp_path):
    parallel = run_benchmark(PLANNERS, "sugar_box,soda_can", 2, out_dir=tmp_path, workers=2,
                             rejected_trials=1, report=False, **FAST)
    assert len(serial.trials) == 2 * 2 * 2 + 2  # + one rejected trial per object (TimedTripod)
    assert _outcome(parallel) == _outcome(serial)
    assert {t.env_seed for t in serial.trials if t.planner == "hardcoded"} == \
        {t.env_seed for t in serial.trials if t.planner != "hardcoded" and t.mode == "plan"}
    assert serial.settings["rejected_skipped"] == ["hardcoded"]
    rejected = serial.select(mode="rejected")
    assert len(rejected) == 2 and not any(t.certificate["certified"] for t in rejected)


def test_the_ray_backend_gives_the_same_results(serial, tmp_path):
    """A small local Ray instance (2 workers, started and shut down by the run) gives the
    process backend's results; Ray is a dev dependency, so CI runs this."""
    import ray

    on_ray = run_benchmark(PLANNERS, "sugar_box,soda_can", 2, out_dir=tmp_path, workers=2,
                           backend="ray", rejected_trials=1, report=False, **FAST)
    assert _outcome(on_ray) == _outcome(serial) and not ray.is_initialized()


def test_resume_runs_only_the_missing_trials(serial, tmp_path):
    shutil.copytree(serial.out_dir / "trials", tmp_path / "trials")
    keys = [TrialKey(t.planner, t.object, t.mode, t.trial) for t in serial.trials]
    for k in keys[1::2]:  # the killed run had written every other trial
        trial_path(tmp_path, k).unlink()
    kept = trial_path(tmp_path, keys[0])
    doc = json.loads(kept.read_text())
    doc["result"]["error"] = "marker: this file was read, not rerun"
    kept.write_text(json.dumps(doc))
    (kept.parent / ".plan-001.json.partial").write_text("{trunc")  # a write cut off by the kill
    resumed = run_benchmark(PLANNERS, "sugar_box,soda_can", 2, out_dir=tmp_path,
                            rejected_trials=1, report=False, **FAST)
    assert resumed.settings["resumed"] == len(keys) - len(keys[1::2])
    assert resumed.trials[0].error == "marker: this file was read, not rerun"
    assert _outcome(resumed)[1:] == _outcome(serial)[1:]
    assert all(trial_path(tmp_path, k).is_file() for k in keys)


def test_resume_refuses_other_settings(serial, tmp_path):
    shutil.copytree(serial.out_dir / "trials", tmp_path / "trials")
    with pytest.raises(InvalidArgumentError, match="other settings.*'seed': \\(0, 1\\)"):
        run_benchmark(PLANNERS, "sugar_box", 2, out_dir=tmp_path, seed=1, report=False, **FAST)
