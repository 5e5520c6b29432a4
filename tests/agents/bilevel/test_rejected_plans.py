"""``execute_rejected``: the plan executed is the first one the planner rejected, and its
metadata says which stage rejected it (Table 3's "rejected by the refinement" row is the
paper's "reported infeasible by BO")."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

import dexgrasp_env  # noqa: F401 - registers DexGrasp-v0
from dexgrasp_agents.planners.bilevel.config import planner_refine_config
from dexgrasp_agents.planners.bilevel.planner import BilevelConfig, BilevelPlanner, BilevelStudy
from dexgrasp_agents.planners.context import SceneOptions
from dexgrasp_agents.planners.sampling import LatentBudget
from dexgrasp_env.certificate.config import CertificateConfig
from dexgrasp_env.errors import InfeasibleError


def _config() -> BilevelConfig:
    """One batch of 2 latents, 30 s, the unreachable refinement, no warm-up."""
    return BilevelConfig(budget=LatentBudget(2, 2, 30.0), refine_config=_unreachable(), warm_up=False)


def _unreachable():
    """A 1 um pad band, no LM iterations and one SQP iteration: no refinement meets it."""
    return replace(planner_refine_config(CertificateConfig()), band=(-0.0045, -0.004499),
                   inner_margin=0.0, lm_iters=0, max_iter=1)


def test_a_rejected_plan_is_where_the_failed_refinement_stopped(observation):
    planner = BilevelPlanner(_nothing_certifies(), _config(), BilevelStudy(execute_rejected=True))
    plan = planner.plan(observation, np.random.default_rng(0))
    assert plan.metadata["refined"] is False
    assert plan.metadata["refine_message"].startswith("LM: infeasible after 0 iterations")
    assert "outside the band" in plan.metadata["refine_message"]
    assert not plan.certificate.certified and plan.certificate.failed
    np.testing.assert_array_equal(plan.q, plan.metadata["seed_q"])  # 0 iterations: the IK seed


def _nothing_certifies() -> SceneOptions:
    """Pads 10 mm deep, gating: no IK seed (aimed 4 mm deep) passes the certificate's pad band."""
    return SceneOptions(certificate=CertificateConfig(pad_penetration=(0.0100, 0.0101),
                                                      gates=("limits", "support", "pad_penetration")))


def test_without_execute_rejected_the_same_budget_is_infeasible(observation):
    planner = BilevelPlanner(_nothing_certifies(), _config())
    with pytest.raises(InfeasibleError):
        planner.plan(observation, np.random.default_rng(0))


def test_attempt_keeps_what_the_refinement_rejected(observation):
    planner = BilevelPlanner(_nothing_certifies(), _config(), BilevelStudy(keep_rejected=2))
    out, _ = planner.attempt(observation, np.random.default_rng(0))
    assert out.plan is None and len(out.rejected) == 2
    assert all(p.metadata["refined"] is False and not p.certificate.certified for p in out.rejected)
