"""The full method's plans hold in the simulator, on a shape the project has never seen, and the
refinement is doing work.

The object is a development-family shape drawn with a seed of its own and written as a mesh
file: it is in neither catalog, so nothing was tuned on it. A certified plan for a stated mass
holds that mass x the payload margin on the observed model; executed on the real object in
``DexGrasp-v0`` it must lift it.
"""

from __future__ import annotations

from dataclasses import replace

import gymnasium as gym
import numpy as np
import pytest

import dexgrasp_env  # noqa: F401 - registers DexGrasp-v0
from dexgrasp_agents.planners.bilevel.planner import BilevelConfig, BilevelPlanner
from dexgrasp_agents.planners.sampling import LatentBudget
from dexgrasp_env.errors import InfeasibleError
from dexgrasp_env.objects.dev_set import FAMILIES
from dexgrasp_env.objects.builders import BUILDERS

MASS = 0.35  # kg: heavy enough that a weak grasp drops it


@pytest.fixture(scope="module")
def unseen_box(tmp_path_factory) -> str:
    kind, args, _ = FAMILIES["box"](np.random.default_rng(42))  # not the dev set's seed: 8 x 7 x 18 cm
    shape = BUILDERS[kind](**args)
    path = tmp_path_factory.mktemp("unseen") / "unseen_box.obj"
    shape.mesh.export(path)
    return str(path)


def _trial(path: str, seed: int, stated: bool):
    env = gym.make("DexGrasp-v0", object_name="unseen_box", object_path=path, object_mass=MASS)
    try:
        obs, _ = env.reset(seed=seed)
        if stated:
            obs = {**obs, "object_mass": MASS}
        planner = BilevelPlanner(config=BilevelConfig(budget=LatentBudget(8, 32, 40.0), warm_up=False))
        plan = planner.plan(obs, np.random.default_rng(seed))
        return plan, env.step(plan.action())[4]
    finally:
        env.close()


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_certified_plans_for_a_stated_mass_lift_an_unseen_object(unseen_box, seed):
    plan, info = _trial(unseen_box, seed, stated=True)
    cert = plan.certificate
    assert cert.certified and cert.assumed_mass == MASS
    assert cert.capacity_kg >= cert.required_kg >= MASS
    assert info["is_success"], (cert, info["finger_contact"], info["lift_height"])
    assert all(info["finger_contact"].values())


def test_with_the_mass_unknown_the_plan_states_its_capacity_and_it_holds(unseen_box):
    plan, info = _trial(unseen_box, 3, stated=False)
    cert = plan.certificate
    assert cert.certified and np.isnan(cert.assumed_mass) and cert.capacity_kg >= cert.required_kg
    assert info["is_success"] or cert.capacity_kg < MASS, (
        "a plan certified to hold more than the object's mass dropped it", cert)


@pytest.mark.parametrize("name, seed", [("tomato_soup_can", 0), ("dev_cup_00", 1)])
def test_certified_plans_lift_catalog_objects(name, seed):
    """Two more objects (an evaluation can, a development cup), the mass stated: the certified
    plan, executed on the real object, lifts it with thumb, index and middle still on it."""
    env = gym.make("DexGrasp-v0", object_name=name)
    try:
        obs, _ = env.reset(seed=seed)
        obs = {**obs, "object_mass": float(env.unwrapped.asset.mass)}
        plan = BilevelPlanner(config=BilevelConfig(budget=LatentBudget(8, 32, 40.0), warm_up=False)).plan(
            obs, np.random.default_rng(seed))
        assert plan.certificate.certified
        info = env.step(plan.action())[4]
    finally:
        env.close()
    assert info["is_success"] and all(info["finger_contact"].values()), info["lift_height"]


def test_the_refinement_moves_the_seed_and_saves_latents():
    """On a development ellipsoid (seed 1, its mass stated) the refinement turns an IK seed the
    certificate rejects into a certified plan that lifts, within 8 latents (measured with the
    20,468-record CVAE: 2, q moved 0.17 rad); the same search without it (``refine=False``: every
    seed straight to the certificate) finds nothing in 16 (measured: its first certified plan
    at latent 34)."""
    env = gym.make("DexGrasp-v0", object_name="dev_ellipsoid_00")
    obs, _ = env.reset(seed=1)
    obs = {**obs, "object_mass": float(env.unwrapped.asset.mass)}
    budget = LatentBudget(8, 64, 60.0)
    refined = BilevelPlanner(config=BilevelConfig(budget=budget, warm_up=False)).plan(
        obs, np.random.default_rng(1))
    moved = np.abs(refined.q - np.asarray(refined.metadata["seed_q"])).max()
    assert refined.metadata["refined"] and moved > 0.01, moved
    assert refined.metadata["latents_tried"] <= 8
    info = env.step(refined.action())[4]
    env.close()
    assert info["is_success"]
    plain = BilevelPlanner(config=BilevelConfig(budget=replace(budget, max_latents=16), refine=False,
                                               warm_up=False))
    with pytest.raises(InfeasibleError):
        plain.plan(obs, np.random.default_rng(1))
