"""DexGraspBench's two tests mirrored (six_direction = its fc test, tabletop), under both presets.

Grasps: the analytic top-down pinch of the sugar box (conftest ``box_pinch``, pads 4 mm inside
its faces), and the same plan with the wrist 20 cm off in y (a miss). Under ``default`` the
six_direction push uses DexGraspBench's 0.1 kg (``push_mass=0.1``): with the box's real 0.514 kg
(5 N) the pinch fails at its first direction (-x: 22 mm, 15.4 deg), the box's centre of mass
hanging below the pinch line (docs/physics.md). Measured (2026-12), distance / rotation
from the initial pose: six_direction default 8.7-10.9 mm / 3.6-4.5 deg, dexgraspbench 1.0-3.2 mm
/ 4.6-7.5 deg (all six held); tabletop default 8.8 mm / 5.8 deg, dexgraspbench 10.0 mm / 8.6 deg
from the raised pose; every miss failed at its first check (202-204 mm, 100 mm).
"""

from __future__ import annotations

import numpy as np
import pytest
from sim_support import place

from dexgrasp_env.execution import ExecutionConfig, execute_plan
from dexgrasp_env.execution.six_direction import DIRECTIONS

NO_FORCE = np.zeros((3, 3))
PRESETS = ["default", "dexgraspbench"]
DGB_MASS = ExecutionConfig(push_mass=0.1)


@pytest.fixture
def pinch(make_physics, box_pinch):
    def make(preset):
        asset, phys = make_physics("sugar_box", preset)
        place(phys, asset, yaw=np.pi / 2)
        return phys, box_pinch(phys, asset)

    return make


def _missed(q):
    out = q.copy()
    out[1] += 0.20
    return out


@pytest.mark.parametrize("preset", PRESETS)
def test_six_direction_holds_a_pinch_and_fails_a_miss(pinch, preset):
    phys, q = pinch(preset)
    gravity = phys.model.opt.gravity.copy()
    info = execute_plan(phys, q, NO_FORCE, protocol="six_direction", config=DGB_MASS)
    assert info["is_success"] and not info["diverged"], info["directions"]
    assert list(info["directions"]) == list(DIRECTIONS)  # DexGraspBench's order, all six
    assert info["push_mass"] == pytest.approx(0.1)
    assert all(d["displacement"] < 0.05 and d["rotation"] < np.radians(15)
               for d in info["directions"].values())
    assert np.array_equal(phys.model.opt.gravity, gravity)  # the model is restored
    formed = {"default": {"approach", "close", "squeeze", "settle"},
              "dexgraspbench": {"grasp", "squeeze"}}[preset]  # how each preset forms it
    assert set(info["phase_times"]) == formed | {f"push{d}" for d in DIRECTIONS}
    if preset == "dexgraspbench":
        assert info["phase_times"]["grasp"] == pytest.approx(0.4)
    phys, q = pinch(preset)
    info = execute_plan(phys, _missed(q), NO_FORCE, protocol="six_direction", config=DGB_MASS)
    assert not info["is_success"]
    assert list(info["directions"]) == ["-x"]  # stopped at the first failure


def test_dexgraspbench_preset_pushes_one_newton(pinch):
    phys, q = pinch("dexgraspbench")
    info = execute_plan(phys, q, NO_FORCE, protocol="six_direction")
    assert info["push_mass"] == pytest.approx(0.1) and info["physics"] == "dexgraspbench"
    phys, q = pinch("default")
    info = execute_plan(phys, _missed(q), NO_FORCE, protocol="six_direction")
    assert info["push_mass"] == pytest.approx(phys.model.body_mass[phys.index.object_body])


@pytest.mark.parametrize("preset", PRESETS)
def test_tabletop_lifts_a_pinch_and_fails_a_miss(pinch, preset):
    phys, q = pinch(preset)
    start = phys.object_pose()[0]
    info = execute_plan(phys, q, NO_FORCE, protocol="tabletop", config=DGB_MASS)
    assert info["is_success"] and not info["diverged"], info
    assert info["object_displacement"] < 0.05 and info["lift_height"] > 0.05
    phys, q = pinch(preset)
    info = execute_plan(phys, _missed(q), NO_FORCE, protocol="tabletop", config=DGB_MASS)
    assert not info["is_success"]
    assert abs(phys.object_pose()[0][2] - start[2]) < 0.01  # it stayed on the table


@pytest.mark.parametrize("protocol", ["six_direction", "tabletop"])
def test_a_pregrasp_deep_in_the_object_fails_before_simulating(pinch, protocol):
    phys, q = pinch("dexgraspbench")
    buried = q.copy()  # the closed grasp shifted 2 cm in x: a pad 2.5 cm inside the box
    buried[0] += 0.02
    info = execute_plan(phys, q, NO_FORCE, protocol=protocol, pregrasp=buried)
    assert info["pregrasp_rejected"] and not info["is_success"]
    assert info["pregrasp_penetration"] > 0.01 and info["sim_steps"] == 0
    phys, q = pinch("dexgraspbench")
    info = execute_plan(phys, q, NO_FORCE, protocol=protocol)
    assert not info["pregrasp_rejected"] and info["pregrasp_penetration"] <= 0.01
