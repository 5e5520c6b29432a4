"""The planners with another hand: ``make_planner(name, hand=...)`` plans with a hand registered
in a test (its pad band reaches the certificate and the refinement, its model the kinematics),
and an unknown hand is refused naming the registered ones."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from dexgrasp_agents.planners import make_planner
from dexgrasp_agents.planners.sampling import LatentBudget
from dexgrasp_env.errors import UnknownNameError
from dexgrasp_env.hand import HANDS
from dexgrasp_env.hand.allegro import allegro_spec

COPY = replace(allegro_spec(), name="allegro_test", pad_band=(-0.0070, -0.0030), pad_depth=0.0045,
               squeeze_force=(2.5, 14.0))
"""The Allegro under another name with its own pad band, IK depth and squeeze bounds."""


def test_a_hand_registered_in_a_test_plans(observation) -> None:
    with HANDS.registered(COPY):
        planner = make_planner("bilevel", hand="allegro_test", budget=LatentBudget(8, 32, 60.0))
        assert planner.options.hand == "allegro_test"
        cert = planner.options.certificate
        assert (cert.pad_penetration, cert.squeeze_min, cert.squeeze_max) == ((0.0030, 0.0070), 2.5, 14.0)
        assert planner.refine_config.band == COPY.pad_band
        plan = planner.plan(observation, np.random.default_rng([0, 0]))
        assert planner.models.kinematics.hand is COPY
    assert plan.certificate.certified
    assert all(0.0030 <= d <= 0.0070 for d in plan.certificate.pad_penetrations)


@pytest.mark.parametrize("name", ["bilevel", "cvae_kinematics", "cvae_only", "hardcoded"])
def test_unknown_hands_are_refused_by_the_planners(name: str) -> None:
    with pytest.raises(UnknownNameError, match=r"unknown hand 'shadow'; valid choices: allegro, builtin"):
        make_planner(name, hand="shadow")


def test_the_bilevel_planner_plans_for_the_leap_hand() -> None:
    """``make_planner("bilevel", hand="leap")`` on the sugar box: the shipped CVAE's placements,
    LEAP's kinematics (its flexion joints in the wrist seeds), its 1 mm pad band and its 0.6-3 N
    squeeze; the certified plan runs in the LEAP scene."""
    import gymnasium as gym

    import dexgrasp_env  # noqa: F401 - registers DexGrasp-v0

    env = gym.make("DexGrasp-v0", object_name="sugar_box", hand="leap")
    try:
        obs, _ = env.reset(seed=0)
        planner = make_planner("bilevel", hand="leap", budget=LatentBudget(8, 32, 60.0))
        cert = planner.options.certificate
        assert (cert.pad_penetration, cert.squeeze_min, cert.squeeze_max) == ((0.0001, 0.0011), 0.6, 3.0)
        assert planner.refine_config.band == (-0.0011, -0.0001)
        plan = planner.plan(obs, np.random.default_rng([0, 0]))
        info = env.step(plan.action())[4]
    finally:
        env.close()
    assert planner.models.kinematics.hand.name == "leap"
    assert plan.certificate.certified and plan.certificate.capacity_kg >= 0.05
    limits = env.unwrapped._hand_limits
    assert np.all((plan.q >= limits[:, 0] - 1e-9) & (plan.q <= limits[:, 1] + 1e-9))
    assert not info["diverged"] and info["sim_steps"] > 0
