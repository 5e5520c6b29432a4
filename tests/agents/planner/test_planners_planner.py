"""The CVAE planners: protocol and registry, kinematic checks, certificates that re-certify from
scratch, seeded determinism, the budget, and a run through the benchmark machinery."""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np
import pytest

import dexgrasp_env  # noqa: F401 - registers DexGrasp-v0
from dexgrasp_agents.perception import build_model, segment_object
from dexgrasp_agents.planners import GraspPlanner, make_planner
from dexgrasp_agents.planners.bilevel.planner import BilevelConfig, BilevelPlanner
from dexgrasp_agents.planners.cvae_kinematics import CVAEKinematicsPlanner
from dexgrasp_agents.planners.cvae_only import CVAEOnlyPlanner
from dexgrasp_agents.planners.sampling import LatentBudget
from dexgrasp_env.certificate import Certifier
from dexgrasp_env.errors import InfeasibleError, InvalidArgumentError
from dexgrasp_env.hand.layout import PAD_BAND

NAMES = {"cvae_only": CVAEOnlyPlanner, "cvae_kinematics": CVAEKinematicsPlanner,
         "bilevel": BilevelPlanner}


@pytest.fixture(scope="module")
def bilevel():
    return BilevelPlanner(config=BilevelConfig(budget=LatentBudget(8, 32, 60.0)))


@pytest.fixture(scope="module")
def bilevel_plan(bilevel, observation):
    return bilevel.plan(observation, np.random.default_rng([0, 0]))


@pytest.mark.parametrize("name", sorted(NAMES))
def test_registered_and_protocol(name):
    planner = make_planner(name)
    assert isinstance(planner, NAMES[name]) and isinstance(planner, GraspPlanner)
    assert planner.name == name


def test_cvae_kinematics_plan_passes_its_checks(observation):
    planner = CVAEKinematicsPlanner()
    plan = planner.plan(observation, np.random.default_rng(1))
    sd = np.array(plan.certificate.signed_distances)
    assert np.all((sd >= PAD_BAND[0]) & (sd <= PAD_BAND[1]))
    assert plan.metadata["kinematic_feasible"] and plan.metadata["collision_free"]
    assert plan.metadata["ik_residual"] <= 1e-3
    assert plan.certificate.hand_clearance >= 0.0  # MuJoCo agrees: no hand geom in the model
    again = planner.plan(observation, np.random.default_rng(1))
    assert np.array_equal(plan.q, again.q)


def test_cvae_only_follows_its_rng(observation):
    planner = CVAEOnlyPlanner()
    a, b = (planner.plan(observation, np.random.default_rng(s)) for s in (5, 5))
    c = planner.plan(observation, np.random.default_rng(6))
    assert np.array_equal(a.q, b.q) and not np.array_equal(a.q, c.q)
    assert a.metadata["latents_tried"] == 1


def test_bilevel_plan_is_certified_and_recertifies_from_scratch(bilevel_plan, observation):
    plan = bilevel_plan
    cert = plan.certificate
    assert cert.certified and not cert.failed and plan.planner == "bilevel"
    assert np.all(np.linalg.norm(plan.forces, axis=1) >= 1.0 - 1e-6)  # squeeze_min (3 N), or a third of it
    assert cert.capacity_kg >= cert.required_kg > 0  # simulated on the observed model
    assert plan.metadata["latents_tried"] >= 1 and plan.metadata["refined"]
    assert set(plan.metadata["timings"]) >= {"cvae", "ik", "refine", "total"}
    # a new model from the same observation and a new certifier (its own probe scene)
    model = build_model("convex_hull", segment_object(observation["point_cloud"]))
    fresh = Certifier(model.asset, model.pose, cloud=model.cloud).certify(plan)
    assert fresh.certified, fresh.failed
    assert fresh.residual == pytest.approx(cert.residual, abs=1e-9)
    # the capacity search is a bisection over payload levels, and a formation's outcome near the
    # edge can differ from level to level: started at the plan's capacity, the same simulation
    # run again holds it again
    again = Certifier(model.asset, model.pose, cloud=model.cloud).certify(plan, start=cert.capacity_kg)
    assert again.capacity_kg >= cert.capacity_kg
    assert np.sum(plan.forces, axis=0) == pytest.approx(np.zeros(3), abs=1e-4)


def test_a_stated_mass_is_the_certificates_mass(bilevel, bilevel_plan, observation):
    assert bilevel_plan.metadata["mass_source"] == "unknown"
    assert bilevel_plan.metadata["stated_mass"] is None and np.isnan(bilevel_plan.certificate.assumed_mass)
    light = bilevel.plan({**observation, "object_mass": 0.2}, np.random.default_rng([0, 0]))
    assert light.metadata["mass_source"] == "stated" and light.metadata["stated_mass"] == 0.2
    assert light.certificate.certified and light.certificate.assumed_mass == pytest.approx(0.2)
    margin = light.certificate.required_kg / 0.2
    assert margin > 1 and light.certificate.capacity_kg >= margin * 0.2
    for bad in (-1.0, float("nan"), [0.2, 0.3]):
        with pytest.raises(InvalidArgumentError, match="object_mass must be one finite number"):
            bilevel.plan({**observation, "object_mass": bad}, np.random.default_rng(0))


def test_the_first_certified_plan_is_recorded(bilevel, observation):
    """With a stated mass the first certified plan ends the search, so the latents it drew are
    all the latents tried; with the mass unknown the search for a stronger grasp follows it."""
    light = bilevel.plan({**observation, "object_mass": 0.2}, np.random.default_rng([0, 1]))
    meta = light.metadata
    assert meta["certified_plans"] == 1
    assert meta["first_certified_latents"] == meta["latents_tried"] >= 1
    assert 0 < meta["first_certified_seconds"] <= meta["timings"]["total"]
    # mass unknown, an rng whose search certifies three plans over 13 latents (measured): the
    # first is recorded, not a later one, and a search without patience, which stops at its
    # first certified plan, drew exactly that many latents (the same rng, the same latents)
    # (CPU-time clocks, so that a loaded machine does not shorten the 3 s patience)
    rng = [0, 2]
    patient = BilevelPlanner(config=bilevel.config, timer=time.thread_time)
    meta = patient.plan(observation, np.random.default_rng(rng)).metadata
    assert meta["certified_plans"] > 1 and meta["latents_tried"] > meta["first_certified_latents"]
    assert meta["first_certified_seconds"] <= meta["timings"]["total"]
    hasty = BilevelPlanner(config=replace(bilevel.config, capacity_patience=0.0), timer=time.thread_time)
    first = hasty.plan(observation, np.random.default_rng(rng)).metadata
    assert first["latents_tried"] == first["first_certified_latents"] == meta["first_certified_latents"]


def test_bilevel_is_deterministic_given_its_rng(bilevel, bilevel_plan, observation):
    again = bilevel.plan(observation, np.random.default_rng([0, 0]))
    assert np.array_equal(again.q, bilevel_plan.q)
    assert np.array_equal(again.forces, bilevel_plan.forces)


@pytest.mark.parametrize("name", ["bilevel", "cvae_kinematics"])
def test_budget_exhaustion_raises(name, observation):
    planner = make_planner(name, budget=LatentBudget(max_seconds=1e-6))
    with pytest.raises(InfeasibleError, match="max_seconds"):
        planner.plan(observation, np.random.default_rng(0))


@pytest.mark.parametrize("name", sorted(NAMES))
def test_planners_run_through_the_benchmark(name):
    from dexgrasp_agents.benchmark.runner import run_benchmark

    kwargs = {} if name == "cvae_only" else {"budget": LatentBudget(8, 8, 5.0)}
    result = run_benchmark(make_planner(name, **kwargs), "sugar_box", trials=1, render=False,
                           progress=False)
    (trial,) = result.trials
    if trial.error is None:  # planned and executed: the plan is recorded with its certificate
        assert trial.plan is not None and trial.plan["planner"] == name
    else:  # only a spent budget may stop a CVAE planner
        assert "InfeasibleError" in trial.error and name != "cvae_only"


def test_bilevel_refines_at_the_certificates_closure_friction():
    """The refinement's lower level asks for equilibrium at the friction the certificate's
    ``wrench`` check grants (closure_margin x mu), not at the full pyramid mu: a refinement
    feasible only at the full mu is a plan the certificate rejects."""
    from dexgrasp_env.certificate import CertificateConfig
    from dexgrasp_agents.planners.context import SceneOptions

    for cert in (CertificateConfig(), CertificateConfig(closure_margin=0.8)):
        planner = BilevelPlanner(SceneOptions(certificate=cert))
        assert planner.refine_config.pyramid_mu == pytest.approx(cert.closure_margin * cert.pyramid_mu)
        assert planner.refine_config.contact == "pad_geom"


@pytest.mark.parametrize("planner", ["bilevel", "cvae_only", "cvae_kinematics"])
def test_scene_keywords_beside_options_are_refused_not_dropped(planner):
    from dexgrasp_agents.planners.context import SceneOptions

    with pytest.raises(InvalidArgumentError, match="model_source"):
        make_planner(planner, options=SceneOptions(), model_source="privileged")
    assert make_planner(planner, model_source="privileged").options.model_source == "privileged"
