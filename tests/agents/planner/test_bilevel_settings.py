"""The bilevel planner's method (``BilevelConfig``) apart from its study knobs
(``BilevelStudy``): both validated, and ``make_planner``'s flat keywords routed to them."""

from __future__ import annotations

import pytest

from dexgrasp_agents.planners import make_planner
from dexgrasp_agents.planners.bilevel.planner import BilevelPlanner
from dexgrasp_agents.planners.bilevel.settings import (CONFIG_FIELDS, STUDY_FIELDS, BilevelConfig,
                                                       BilevelStudy)
from dexgrasp_agents.planners.sampling import LatentBudget
from dexgrasp_env.errors import InvalidArgumentError


def test_the_two_dataclasses_split_the_knobs():
    assert set(CONFIG_FIELDS) == {"budget", "refine_config", "seeds_per_latent", "seed_max_residual",
                                  "capacity_goal", "capacity_patience", "refine", "cvae_path", "warm_up"}
    assert set(STUDY_FIELDS) == {"keep_rejected", "execute_rejected", "quick_sqp_iters", "quick_share",
                                 "load_row", "probes"}


def test_make_planner_routes_each_flat_keyword_to_its_dataclass():
    budget = LatentBudget(4, 8, 5.0)
    planner = make_planner("bilevel", budget=budget, seeds_per_latent=3, probes=1,
                           execute_rejected=True, model_source="privileged", warm_up=False)
    assert planner.config.budget == budget and planner.config.seeds_per_latent == 3
    assert not planner.config.warm_up and planner.config.refine_config == BilevelPlanner().refine_config
    assert planner.study == BilevelStudy(probes=1, execute_rejected=True)
    assert planner.options.model_source == "privileged"
    assert make_planner("bilevel").study == BilevelStudy()  # the defaults are the method's


def test_flat_keywords_replace_fields_of_a_given_config():
    base = BilevelConfig(seeds_per_latent=4, capacity_patience=1.0)
    planner = make_planner("bilevel", config=base, capacity_patience=2.0, study=BilevelStudy(probes=2),
                           quick_share=0.8)
    assert (planner.config.seeds_per_latent, planner.config.capacity_patience) == (4, 2.0)
    assert (planner.study.probes, planner.study.quick_share) == (2, 0.8)


def test_the_unrefined_ablation_is_the_method_without_refinement():
    planner = make_planner("bilevel_unrefined", probes=1)
    assert planner.name == "bilevel_unrefined" and planner.config.refine is False
    assert planner.study.probes == 1


def test_an_unknown_keyword_names_the_valid_ones():
    with pytest.raises(InvalidArgumentError, match=r"unknown bilevel planner keyword 'probe'; valid "
                                                   r"keywords: options, config, study, timer, budget, "
                                                   r".*probes.*model_source"):
        make_planner("bilevel", probe=1)


def test_the_planner_refuses_a_knob_given_as_a_scene_keyword():
    with pytest.raises(InvalidArgumentError, match="'probes' is a setting of BilevelConfig or BilevelStudy"):
        BilevelPlanner(probes=1)
    with pytest.raises(InvalidArgumentError, match="config must be a BilevelConfig, got BilevelStudy"):
        BilevelPlanner(config=BilevelStudy())


@pytest.mark.parametrize("kwargs, match", [
    ({"seeds_per_latent": 0}, "seeds_per_latent must be an integer > 0, got 0"),
    ({"seed_max_residual": -0.01}, "seed_max_residual must be finite and > 0"),
    ({"capacity_goal": 0.0}, "capacity_goal must be finite and > 0"),
    ({"capacity_patience": -1.0}, "capacity_patience must be finite and >= 0"),
    ({"budget": (8, 64, 30.0)}, "budget must be a LatentBudget, got tuple"),
    ({"refine_config": {}}, "refine_config must be a RefineConfig or None, got dict"),
    ({"refine": "no"}, "refine must be True or False, got 'no'"),
    ({"cvae_path": 3}, "cvae_path must be a path string or None, got 3"),
])
def test_the_config_is_validated(kwargs, match):
    with pytest.raises(InvalidArgumentError, match=match):
        BilevelConfig(**kwargs)


@pytest.mark.parametrize("kwargs, match", [
    ({"keep_rejected": -1}, "keep_rejected must be an integer >= 0, got -1"),
    ({"execute_rejected": 1}, "execute_rejected must be True or False, got 1"),
    ({"quick_sqp_iters": 1.5}, "quick_sqp_iters must be an integer >= 0"),
    ({"quick_share": 0.0}, "quick_share must be finite and > 0"),
    ({"probes": -1}, "probes must be an integer >= 0"),
])
def test_the_study_is_validated(kwargs, match):
    with pytest.raises(InvalidArgumentError, match=match):
        BilevelStudy(**kwargs)


def test_execute_rejected_keeps_one_rejected_plan():
    assert BilevelStudy().kept == 0 and BilevelStudy(execute_rejected=True).kept == 1
    assert BilevelStudy(keep_rejected=3, execute_rejected=True).kept == 3
