"""The squeeze delivers the planned forces: contact forces measured with ``mj_contactForce``.

Setting (the calibration of ``ExecutionConfig.squeeze_gain_kp``): the sugar box turned so its
4.4 cm side lies along world x, floating (gravity and table off, as in six_direction), a
top-down pinch with the pads on its faces (``inset=0``: thumb on -x, index and middle on +x),
planned forces thumb +F x, index and middle -F/2 x each (balanced). After the approach, close,
squeeze and settle (the state the lift or the pushes start from), each pad's contacts with the
object are summed in the world frame and projected on the planned direction (the face normal).

What is asserted, and why these numbers (measured 2026-12, gains 1.5 default / 1 dexgraspbench):
- each face's total normal force (the thumb's; index + middle) within **10%** of the plan at
  F = 4 and 8 N: 1.064 / 0.978 (default), 1.093 / 1.022 (dexgraspbench, finger armature 0 as
  DexGraspBench's). These totals are what the squeeze law sets; how the +x face's total splits
  between index and middle also depends on friction at the pads, so each finger is held to 20%
  (worst: dexgraspbench, F = 4 N, index 1.198 and middle 0.984; default at most 7.5%);
- at F = 2 N the pads' stiffening gives 1.22x (default) / 1.21-1.24x (dexgraspbench): the gain
  is calibrated for 4-8 N, where the executor's grip puts real plans (it scales them up to the
  actuators' range); that regime is asserted too, so a change of the pads shows here.
Under ``default`` the force is not steady at that instant: the pads' damped contact (solref -300
-400, a 1.3 s time constant) lets the fingers sink on, and 1 s later the same squeeze holds
0.76-0.95x. The calibration commands the plan's forces exactly (``squeeze_torque_fraction=0``);
the default grip, which scales the plan's squeeze up to the finger actuators' range, is tested
against what it commands (``GraspRecord.squeeze_forces``). The former default gain 3.5 gave
2.43 / 1.96 / 0.60 and fails these tests.
"""

from __future__ import annotations

import numpy as np
import pytest
from sim_support import place

from dexgrasp_env.execution import ExecutionConfig
from dexgrasp_env.execution.approach import GraspRecord
from dexgrasp_env.execution.formation import form_grasp
from dexgrasp_env.execution.bench import floating_object
from dexgrasp_env.execution.phases import PhaseRunner
from dexgrasp_env.execution.squeeze import contact_jacobians
from dexgrasp_env.hand.layout import FINGER_SLICES
from dexgrasp_env.hand.layout import GRASP_FINGERS
from dexgrasp_env.sim.presets import model_preset

TOLERANCE = 0.10  # each face's total normal force, F = 4-8 N
FINGER_TOLERANCE = 0.20  # each finger's (the split of one face's total between two fingers)
GRIP_TOLERANCE = 0.20  # the grip-scaled squeeze's face totals, commanded at the force limit
EXACT = ExecutionConfig(squeeze_torque_fraction=0.0)


def squeeze_and_measure(phys, q, forces, config, record=None):
    config = config.for_preset(model_preset(phys.model))
    record = GraspRecord() if record is None else record
    with floating_object(phys, None, table=False):
        form_grasp(phys, q, forces, config, PhaseRunner(phys, config.control_period), record)
        return phys.pad_forces()


def _pinch(make_physics, box_pinch, preset):
    asset, phys = make_physics("sugar_box", preset)
    place(phys, asset, yaw=np.pi / 2)
    return phys, box_pinch(phys, asset, inset=0.0)


def _normal_ratios(measured, planned):
    """(3,) each finger's delivered normal force over the plan's, and (2,) the same for each
    face: the thumb's (-x) and index + middle (+x)."""
    direction = planned / np.linalg.norm(planned, axis=1, keepdims=True)
    normal = np.einsum("ij,ij->i", measured, direction)
    want = np.linalg.norm(planned, axis=1)
    faces = np.array([normal[0] / want[0], normal[1:].sum() / want[1:].sum()])
    return normal / want, faces


@pytest.mark.parametrize("preset", ["default", "dexgraspbench"])
@pytest.mark.parametrize("thumb_force", [4.0, 8.0])
def test_squeeze_delivers_the_planned_normal_forces(make_physics, box_pinch, preset,
                                                    thumb_force):
    phys, q = _pinch(make_physics, box_pinch, preset)
    planned = np.array([[thumb_force, 0, 0], [-thumb_force / 2, 0, 0], [-thumb_force / 2, 0, 0]])
    measured = squeeze_and_measure(phys, q, planned, EXACT)
    fingers, faces = _normal_ratios(measured, planned)
    assert np.all(np.abs(faces - 1.0) < TOLERANCE), (preset, thumb_force, faces, measured)
    assert np.all(np.abs(fingers - 1.0) < FINGER_TOLERANCE), (preset, thumb_force, fingers)


@pytest.mark.parametrize("preset", ["default", "dexgraspbench"])
def test_a_light_squeeze_is_over_delivered_as_measured(make_physics, box_pinch, preset):
    """F = 2 N, below the calibrated range: the pads deliver 1.21-1.24x (module docstring)."""
    phys, q = _pinch(make_physics, box_pinch, preset)
    planned = np.array([[2.0, 0, 0], [-1.0, 0, 0], [-1.0, 0, 0]])
    _, faces = _normal_ratios(squeeze_and_measure(phys, q, planned, EXACT), planned)
    assert np.all((faces > 1.1) & (faces < 1.3)), (preset, faces)


def test_the_former_gain_over_squeezes(make_physics, box_pinch):
    """Guards the calibration: gain 3.5 delivers about 2.4x a 2 N plan."""
    asset, phys = make_physics("sugar_box")
    place(phys, asset, yaw=np.pi / 2)
    q = box_pinch(phys, asset, inset=0.0)
    planned = np.array([[2.0, 0, 0], [-1.0, 0, 0], [-1.0, 0, 0]])
    measured = squeeze_and_measure(phys, q, planned, ExecutionConfig(squeeze_gain_kp=3.5, squeeze_torque_fraction=0.0))
    assert measured[0, 0] > 2.0 * planned[0, 0]


@pytest.mark.parametrize("preset", ["default", "dexgraspbench"])
def test_the_grip_scales_the_squeeze_to_the_actuator_range_and_delivers_it(make_physics, box_pinch,
                                                                           preset):
    """Under ``default`` the plan's 2 N squeeze is commanded scaled by s > 1 (still balanced), its
    largest finger joint torque at the pads' contacts is exactly the actuator's range, and the
    pads deliver that commanded squeeze within the tolerance; ``dexgraspbench`` commands the
    plan's forces as given."""
    asset, phys = make_physics("sugar_box", preset)
    place(phys, asset, yaw=np.pi / 2)
    q = box_pinch(phys, asset, inset=0.0)
    planned = np.array([[2.0, 0, 0], [-1.0, 0, 0], [-1.0, 0, 0]])
    record = GraspRecord()
    with floating_object(phys, None, table=False):
        config = ExecutionConfig().for_preset(model_preset(phys.model))
        runner = PhaseRunner(phys, config.control_period)
        form_grasp(phys, q, planned, config, runner, record)
        measured = phys.pad_forces()
        jac = contact_jacobians(phys)
    commanded = record.squeeze_forces
    scale = np.linalg.norm(commanded) / np.linalg.norm(planned)
    assert np.allclose(commanded, scale * planned)  # same directions: balanced as planned
    if preset == "dexgraspbench":
        assert scale == pytest.approx(1.0)
        return
    assert scale > 1.5, scale
    act = phys.index.hand_act
    limit = np.abs(phys.model.actuator_forcerange[act]).min(axis=1)
    used = max(np.max(np.abs(jac[i][:, FINGER_SLICES[f]].T @ commanded[i]) / limit[FINGER_SLICES[f]])
               for i, f in enumerate(GRASP_FINGERS))
    assert used == pytest.approx(1.0, rel=0.05), used  # measured at the settled state, not the ramp's
    # at the actuators' force limit the servo saturates: the faces get 0.85x of the command
    # (fingers 0.80-0.90x), which is why the plan's own forces are calibrated without the grip
    fingers, faces = _normal_ratios(measured, commanded)
    assert np.all(np.abs(faces - 1.0) < GRIP_TOLERANCE), (faces, fingers, measured, commanded)
