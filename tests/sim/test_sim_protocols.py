"""DexGraspBench's two tests mirrored (six_direction = its fc test, tabletop), under both presets.

Grasps: the analytic top-down pinch of the sugar box (conftest ``box_pinch``, pads 4 mm inside
its faces), and the same plan with the wrist 20 cm off in y (a miss). Under ``default`` the
six_direction push uses DexGraspBench's 0.1 kg (``push_mass=0.1``): with the box's real 0.514 kg
(5 N) the pinch fails at its first direction (-x: 22 mm, 15.4 deg), the box's centre of mass
hanging below the pinch line (docs/physics.md). Measured (2026-12), distance / rotation
from the initial pose: six_direction default 8.7-10.9 mm / 3.6-4.5 deg, dexgraspbench (hand root
welded to a mocap body) 9.8-10.8 mm / 7.4-10.8 deg (all six held); tabletop default 8.8 mm /
5.8 deg, dexgraspbench 6.5 mm / 5.0 deg from the raised pose (DexGraspBench's own evaluator on
this grasp, exported: 6.5 mm / 5.5 deg); every miss failed at its first check (204 mm, 100 mm).

The mocap-welded root (docs/protocols.md, tabletop): DexGraspBench moves a mocap body and its
hand follows through a soft weld; the servo wrist we had before followed each 10 mm stage of the
lift within a few ms, and that jerk rotated held objects 0.3-1.3 rad (tabletop agreement with its
evaluator 80/147 certified records; with the weld 147/147).
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from sim_support import place

from dexgrasp_env.execution import ExecutionConfig, execute_plan
from dexgrasp_env.execution.bench import floating_object
from dexgrasp_env.execution.schedule import stage_targets
from dexgrasp_env.execution.six_direction import DIRECTIONS
from dexgrasp_env.hand.layout import OPEN_FINGERS, WRIST_JOINTS
from dexgrasp_env.hand.pose import palm_rotation_from_q
from dexgrasp_env.sim.mocap_root import ROOT_WELD, WELD_SOLIMP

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


def _palm_rise_after_step(phys, seconds: float) -> float:
    """Rise (m) of the palm, hand in free air, ``seconds`` after its wrist z target jumps 10 mm."""
    m = phys.model
    q = np.zeros(22)
    q[:6] = (0.2, 0.2, 0.4, 0.3, -0.4, 0.5)  # away from the object, an arbitrary orientation
    q[6:] = OPEN_FINGERS  # inside the joint limits (thj0 = 0 is not: it would snap to 0.263)
    with floating_object(phys, 0.1, table=True):
        phys.set_hand_q(q)
        rotation = phys.data.xmat[m.body("palm").id].reshape(3, 3).copy()
        target = q.copy()
        target[2] += 0.01
        phys.set_hand_ctrl(target)
        mujoco.mj_step(m, phys.data, nstep=round(seconds / m.opt.timestep))
        mujoco.mj_forward(m, phys.data)
        turned = phys.data.xmat[m.body("palm").id].reshape(3, 3) @ rotation.T
        # the weld holds the orientation: the fingers' reaction (armature 0, as DexGraspBench's)
        # turns the palm 0.4 deg at most
        assert np.arccos(np.clip((np.trace(turned) - 1) / 2, -1, 1)) < 1e-2
    return float(phys.data.xpos[m.body("palm").id][2] - q[2])


def test_the_dexgraspbench_hand_root_follows_a_soft_mocap_weld(make_physics):
    """DexGraspBench welds the hand root to a mocap body (solimp 0.9 0.95 0.001 0.5 2, solref
    0.02 1). A critically damped weld of natural frequency 1 / (0.95 x 20 ms) = 53 rad/s covers
    56-62% of a target jump in one of its 40 ms stages and 99.9% in 200 ms (measured: 5.8 mm,
    10.0 mm of 10); the stiff wrist servos of ``default`` (our former dexgraspbench wrist too)
    cover all of it (10.1 mm) in one stage."""
    _, bench = make_physics("sugar_box", "dexgraspbench")
    m = bench.model
    weld = m.equality(ROOT_WELD)
    assert weld.type == mujoco.mjtEq.mjEQ_WELD and weld.solimp == pytest.approx(WELD_SOLIMP)
    assert weld.solref == pytest.approx([0.02, 1.0])
    wrist = [m.actuator(j).id for j in WRIST_JOINTS]
    assert not np.any(m.actuator_gainprm[wrist, 0]) and not np.any(m.actuator_biasprm[wrist, :3])
    assert 0.005 < _palm_rise_after_step(bench, 0.04) < 0.007
    assert _palm_rise_after_step(bench, 0.2) == pytest.approx(0.01, abs=2e-4)
    _, servo = make_physics("sugar_box")
    assert servo.hand_mocap == -1
    assert _palm_rise_after_step(servo, 0.04) > 0.0095


def test_tabletop_holds_a_tripod_that_dexgraspbench_holds(make_physics, box_pinch):
    """The sugar box at yaw 0, pads 6 mm inside its faces: DexGraspBench's own evaluator, on this
    grasp exported, lifts it (13.2 mm, 5.9 deg from the raised pose); our mirror lifts it with
    the welded root (21.6 mm, 4.9 deg) and rotated it 19.2 deg, a failure, with the servo wrist
    that followed each lift stage within a few ms."""
    asset, phys = make_physics("sugar_box", "dexgraspbench")
    q = box_pinch(phys, asset, inset=0.006)
    info = execute_plan(phys, q, NO_FORCE, protocol="tabletop")
    assert info["is_success"] and not info["diverged"], info
    assert info["rotation"] < np.radians(10) and info["lift_height"] > 0.07


def test_stage_targets_slerp_the_palm_and_interpolate_the_rest_linearly():
    """DexGraspBench's ``interplote_pose``: 10 stages, position linear, orientation by slerp
    (equal rotation steps about one axis), the finger targets linear."""
    start, end = np.zeros(22), np.zeros(22)
    start[:6], end[:6] = (0.0, 0.1, 0.3, 3.0, 0.2, -0.4), (0.1, 0.0, 0.2, -3.0, -0.6, 1.1)
    start[6:], end[6:] = 0.1, 0.9
    stages = stage_targets(start, end)
    assert stages.shape == (10, 22)
    assert stages[:, :3] == pytest.approx(np.linspace(start[:3], end[:3], 11)[1:])
    assert stages[:, 6:] == pytest.approx(np.linspace(start[6:], end[6:], 11)[1:])
    rotations = [palm_rotation_from_q(start)] + [palm_rotation_from_q(s) for s in stages]
    assert rotations[-1] == pytest.approx(palm_rotation_from_q(end), abs=1e-9)
    steps = [np.arccos(np.clip((np.trace(b @ a.T) - 1) / 2, -1, 1))
             for a, b in zip(rotations[:-1], rotations[1:])]
    assert np.ptp(steps) < 1e-6  # a constant angular step
    assert np.all(np.abs(np.diff(stages[:, 3])) < 0.1)  # yaw crosses +-pi the short way
