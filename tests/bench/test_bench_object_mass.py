"""``--object-mass known`` states the simulator's mass in every observation; the default states
none; the setting is part of what a resumed trial must match."""

from __future__ import annotations

import pytest

from dexgrasp_agents import run_benchmark
from dexgrasp_agents.benchmark.store import result_settings
from dexgrasp_env.errors import InfeasibleError, InvalidArgumentError, UnknownNameError
from dexgrasp_env.objects import load_object


class _Recorder:
    """Records the mass each observation states, then gives up (nothing is executed)."""

    name = "recorder"

    def __init__(self) -> None:
        self.masses: list = []

    def plan(self, observation, rng):
        self.masses.append(observation.get("object_mass"))
        raise InfeasibleError("recorded")


def _run(planner, **kw):
    return run_benchmark(planner, "gelatin_box", trials=1, render=False, progress=False,
                         point_cloud="surface", n_points=256, **kw)


def test_known_mass_is_the_simulators_and_assumed_states_none(tmp_path):
    known, assumed = _Recorder(), _Recorder()
    result = _run(known, object_mass="known", out_dir=tmp_path / "known")
    _run(assumed)
    truth = load_object("gelatin_box").mass
    assert known.masses == [pytest.approx(truth)] and assumed.masses == [None]
    assert result.settings["object_mass"] == "known"
    assert "object mass known" in (tmp_path / "known" / "report.md").read_text()
    with pytest.raises(InvalidArgumentError, match="object_mass"):  # no silent mixing on resume
        _run(_Recorder(), out_dir=tmp_path / "known")


def test_bad_object_mass_names_the_choices():
    with pytest.raises(UnknownNameError, match="assumed.*known"):
        _run(_Recorder(), object_mass="heavy")


def test_files_from_before_the_setting_resume_as_assumed():
    old = {"protocol": "lift", "physics": "default", "seed": 0, "point_cloud": "cameras",
           "point_noise": 0.0, "n_points": 1024}
    assert result_settings(old)["object_mass"] == "assumed"
