"""The executor starts from the plan's pre-grasp and follows approach_path; divergence is never a
measurement."""

from __future__ import annotations

import numpy as np
import pytest
from sim_support import place

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.execution import ExecutionConfig, execute_plan
from dexgrasp_env.execution.divergence import DIVERGENCE_WARNINGS
from dexgrasp_env.hand.approach import pregrasp_configuration

NO_FORCE = np.zeros((3, 3))
SHORT = ExecutionConfig(lift_time=0.4, hold_time=0.2)


@pytest.fixture
def pinch(make_physics, box_pinch):
    def make():
        asset, phys = make_physics("sugar_box")
        place(phys, asset, yaw=np.pi / 2)
        return phys, box_pinch(phys, asset)

    return make


def test_the_default_pregrasp_is_the_backed_off_open_hand(pinch):
    phys, q = pinch()
    implicit = execute_plan(phys, q, NO_FORCE, config=SHORT)
    phys, q = pinch()
    explicit = execute_plan(phys, q, NO_FORCE, config=SHORT,
                            pregrasp=pregrasp_configuration(q, SHORT.pregrasp_backoff))
    assert implicit["pregrasp_source"] == "default" and explicit["pregrasp_source"] == "plan"
    for key in ("lift_height", "object_displacement", "max_penetration", "sim_steps"):
        assert implicit[key] == explicit[key], key


def test_the_plan_pregrasp_is_where_the_hand_starts_and_the_path_is_two_segments(pinch):
    """A pre-grasp 10 cm to the side (the open hand sweeps sideways through the box) and half
    pre-shaped: every approach target keeps the pre-shape on the wrist's straight segment, every
    close target keeps the grasp's wrist, and the sweep hits the box (the default does not)."""
    phys, q = pinch()
    pre = pregrasp_configuration(q, 0.10, preshape=0.5, direction=np.array([1.0, 0.0, 0.0]))
    seen: list[tuple[str, np.ndarray]] = []
    info = execute_plan(phys, q, NO_FORCE, config=SHORT, pregrasp=pre, callback_every=1,
                        frame_callback=lambda p, phase: seen.append((phase, p.hand_ctrl())))
    assert info["pregrasp_source"] == "plan" and info["approach_collision"]
    approach = np.array([c for phase, c in seen if phase == "approach"])
    close = np.array([c for phase, c in seen if phase == "close"])
    assert len(approach) > 5 and len(close) > 5
    assert np.allclose(approach[:, 6:], pre[6:]) and np.allclose(close[:, :6], q[:6])
    s = (approach[:, 0] - pre[0]) / (q[0] - pre[0])  # fraction along the wrist segment
    assert np.allclose(approach[:, :6], pre[:6] + s[:, None] * (q[:6] - pre[:6]), atol=1e-9)
    phys, q = pinch()
    assert not execute_plan(phys, q, NO_FORCE, config=SHORT)["approach_collision"]


def test_a_bad_pregrasp_names_the_value(pinch):
    phys, q = pinch()
    with pytest.raises(InvalidArgumentError, match=r"shape \(22,\)"):
        execute_plan(phys, q, NO_FORCE, pregrasp=np.zeros(21))


@pytest.mark.parametrize("protocol", ["lift", "six_direction", "tabletop"])
def test_a_blown_up_simulation_is_diverged_not_measured(pinch, protocol):
    """A 1e-9 kg object (inertia 1e-14 kg m^2) makes MuJoCo's accelerations blow up on first
    contact; MuJoCo resets the state itself, so only its warning counters tell."""
    phys, q = pinch()
    body = phys.index.object_body
    mass, inertia = phys.model.body_mass[body], phys.model.body_inertia[body].copy()
    phys.model.body_mass[body], phys.model.body_inertia[body] = 1e-9, 1e-14
    try:
        info = execute_plan(phys, q, NO_FORCE, protocol=protocol, config=SHORT)
    finally:
        phys.model.body_mass[body], phys.model.body_inertia[body] = mass, inertia
    assert info["diverged"] and not info["is_success"]
    assert info["warnings"] and set(info["warnings"]) <= {*DIVERGENCE_WARNINGS,
                                                          "NONFINITE_STATE"}
    assert np.isnan(info["object_displacement"])
    phys, q = pinch()
    normal = execute_plan(phys, q, NO_FORCE, protocol=protocol, config=SHORT)
    assert not normal["diverged"] and normal["warnings"] == []
    assert info["sim_steps"] < normal["sim_steps"]  # it ended early


def test_warning_counters_and_nonfinite_states_are_read(make_physics):
    import mujoco

    from dexgrasp_env.execution.divergence import clear_warnings, fired_warnings

    _, phys = make_physics("sugar_box")
    data = phys.data
    clear_warnings(data)
    assert fired_warnings(data) == []
    data.warning[int(mujoco.mjtWarning.mjWARN_BADQACC)].number = 1
    data.warning[int(mujoco.mjtWarning.mjWARN_CONTACTFULL)].number = 3  # not a divergence
    assert fired_warnings(data) == ["BADQACC"]
    clear_warnings(data)
    data.qvel[0] = np.inf
    assert fired_warnings(data) == ["NONFINITE_STATE"]
