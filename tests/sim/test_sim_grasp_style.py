"""The grasp style is its own setting: the physics preset sets physics, and only the default
style (``grasp_style=None``) depends on it (``lift``: scripted; ``six_direction`` and
``tabletop``: the preset's, DexGraspBench's staged formation under its physics)."""

from __future__ import annotations

import numpy as np
import pytest

from sim_support import place
from dexgrasp_env.errors import UnknownNameError
from dexgrasp_env.execution import ExecutionConfig, execute_plan, get_protocol

NO_FORCE = np.zeros((3, 3))
SCRIPTED = {"approach", "close", "squeeze", "settle"}
STAGED = {"grasp", "squeeze"}


@pytest.mark.parametrize(("protocol", "preset", "style"), [
    ("lift", "default", "scripted"), ("lift", "dexgraspbench", "scripted"),
    ("six_direction", "default", "scripted"), ("six_direction", "dexgraspbench", "staged"),
    ("tabletop", "default", "scripted"), ("tabletop", "dexgraspbench", "staged")])
def test_the_default_style_per_protocol_and_preset(protocol, preset, style):
    config = get_protocol(protocol).configure(ExecutionConfig(), preset)
    assert config.grasp_style == style
    chosen = ExecutionConfig(grasp_style="staged" if style == "scripted" else "scripted")
    assert get_protocol(protocol).configure(chosen, preset).grasp_style == chosen.grasp_style


def test_an_unknown_style_names_the_choices():
    with pytest.raises(UnknownNameError, match="unknown grasp style 'fast'; valid choices: "
                                               "scripted, staged"):
        ExecutionConfig(grasp_style="fast")


@pytest.mark.parametrize(("protocol", "preset"), [("six_direction", "default"),
                                                   ("six_direction", "dexgraspbench"),
                                                   ("lift", "dexgraspbench")])
def test_the_style_set_is_the_formation_run(make_physics, box_pinch, protocol, preset):
    """Each style runs its own phases whatever the preset: the default one, then the other."""
    asset, phys = make_physics("sugar_box", preset)
    place(phys, asset, yaw=np.pi / 2)
    q = box_pinch(phys, asset)
    default = get_protocol(protocol).configure(ExecutionConfig(), preset).grasp_style
    for style in (default, "staged" if default == "scripted" else "scripted"):
        place(phys, asset, yaw=np.pi / 2)
        info = execute_plan(phys, q, NO_FORCE, protocol=protocol,
                            config=ExecutionConfig(grasp_style=style, lift_time=0.2,
                                                   hold_time=0.1, push_time=0.1))
        formed = set(info["phase_times"]) & (SCRIPTED | STAGED)
        assert formed == (SCRIPTED if style == "scripted" else STAGED), (style, info["phase_times"])
        assert info["physics"] == preset and not info["diverged"]


@pytest.mark.parametrize(("protocol", "preset"), [("lift", "default"), ("tabletop", "default"),
                                                   ("tabletop", "dexgraspbench")])
def test_a_protocol_runs_the_phases_it_declares(make_physics, box_pinch, protocol, preset):
    asset, phys = make_physics("sugar_box", preset)
    place(phys, asset, yaw=np.pi / 2)
    q = box_pinch(phys, asset)
    chosen = get_protocol(protocol)
    config = ExecutionConfig(lift_time=0.2, hold_time=0.1)
    declared = [p.name for p in chosen.all_phases(chosen.configure(config, preset))]
    info = execute_plan(phys, q, NO_FORCE, protocol=protocol, config=config)
    assert list(info["phase_times"]) == declared
