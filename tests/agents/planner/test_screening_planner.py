"""The placement screen: the exact friction ratio, the ranking, rejection on a real scene, the
seeder primed with the screen's IK seeds, and latent_batches yielding only what passed."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import dexgrasp_env  # noqa: F401 - registers DexGrasp-v0
from dexgrasp_agents.planners.context import PlanningScene, SceneOptions, StageClock
from dexgrasp_agents.planners.proposals import Proposals
from dexgrasp_agents.planners.sampling import LatentBudget, latent_batches
from dexgrasp_agents.planners.screening import (PlacementScreen, ScreenConfig, ScreenResult,
                                                mu_ratio_batch)
from dexgrasp_env.certificate.certify import critical_mu
from dexgrasp_env.errors import InvalidArgumentError

RATIOS = (0.5, 1.0, 1.5, 2.0, 3.0)


def _triplets(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(n, 3, 3)) * 0.05
    normals = -p + 0.03 * rng.normal(size=p.shape)  # roughly outward from the origin
    return p, normals / np.linalg.norm(normals, axis=2, keepdims=True)


def test_mu_ratio_is_the_smallest_ratio_at_which_the_exact_test_passes():
    p, n = _triplets(60, 0)
    closure = 0.19
    got = mu_ratio_batch(p, n, closure, RATIOS)
    crit = np.array([critical_mu(p[i], n[i], steps=20) for i in range(len(p))]) / closure
    assert np.isfinite(got).any() and np.isinf(got).any()
    for g, c in zip(got, crit):
        if np.isinf(g):
            assert c > RATIOS[-1] * (1 - 1e-5)
        else:
            smaller = [r for r in RATIOS if r < g]
            assert c <= g * (1 + 1e-5) and (not smaller or c > smaller[-1] * (1 - 1e-5))


def test_ranking_puts_load_then_kinematics_then_friction_first():
    res = ScreenResult(mu_ratio=np.array([1.5, 1.0, 0.5, 1.0, 3.0, np.inf, 2.0]), closure_mu=0.19,
                       kinematic=np.array([True, False, True, True, True, True, False]),
                       best_residual=np.zeros(7),
                       load=np.array([True, True, False, True, True, True, False]),
                       passed=np.array([True, True, True, True, True, False, True]))
    # load (0, 1, 3, 4; 5 did not pass) before not (2, 6); kinematic (3, 0, 4) before not (1);
    # then the smaller friction ratio
    assert res.ranking().tolist() == [3, 0, 4, 1, 2, 6]


def test_config_errors_name_the_bad_value():
    with pytest.raises(InvalidArgumentError, match="mu_ratios"):
        ScreenConfig(max_mu_ratio=4.0)
    with pytest.raises(InvalidArgumentError, match="ascending"):
        mu_ratio_batch(*_triplets(2, 1), 0.19, (2.0, 1.0))


@pytest.fixture(scope="module")
def scene():
    from dexgrasp_env.kinematics import HandKinematics
    import torch

    env = gym.make("DexGrasp-v0", object_name="sugar_box")
    obs, _ = env.reset(seed=0)
    env.close()
    kin = HandKinematics(dtype=torch.float64)
    return PlanningScene.from_observation(obs, SceneOptions(), kin, np.random.default_rng(0))


def _placements(scene) -> Proposals:
    """[0] a pinch across the box (thumb on one side, index and middle opposite: closes at
    little friction); [1] three contacts on the top face (normals all up: no friction closes)."""
    lo, hi = scene.model.mesh.bounds
    c = 0.5 * (lo + hi)
    dx = hi[0] - lo[0]
    pinch = np.array([c + [dx, 0, 0], c + [-dx, 0.015, 0.0], c + [-dx, -0.015, 0.0]])
    top = np.array([[c[0], c[1], hi[2] + 0.01], [c[0] + 0.01, c[1] + 0.01, hi[2] + 0.01],
                    [c[0] - 0.01, c[1] - 0.01, hi[2] + 0.01]])
    raw = np.stack([pinch, top])
    contacts, normals = scene.surface.closest(raw.reshape(-1, 3))
    return Proposals(raw, contacts.reshape(2, 3, 3), normals.reshape(2, 3, 3), np.zeros((2, 4)))


def test_scene_builds_its_screen_on_its_certifier_and_seeder(scene):
    assert isinstance(scene.screen, PlacementScreen) and scene.screen.certifier is scene.certifier
    assert scene.screen.seeder is scene.seeder
    assert scene.screen.closure_mu == pytest.approx(
        scene.certifier.config.closure_margin * scene.certifier.config.pyramid_mu)


def test_screen_rejects_the_placement_no_friction_closes_and_primes_the_seeder(scene):
    batch = _placements(scene)
    clock = StageClock()
    result, _ = scene.screen.evaluate(batch, clock)
    assert result.mu_ratio[0] <= 1.0 and np.isinf(result.mu_ratio[1])
    assert result.passed.tolist() == [True, False]
    assert np.isfinite(result.best_residual[0]) and np.isinf(result.best_residual[1])
    assert clock.seconds["screen"] > 0 and clock.seconds["ik"] > 0

    kept = scene.screen.select(batch, clock)
    assert len(kept) == 1 and kept.sampled == 2 and kept.indices.tolist() == [0]
    assert np.array_equal(kept.contacts[0], batch.contacts[0]) and kept.screen is not None
    primed = scene.seeder.solve(kept.contacts, kept.normals)  # the screen's seeds, not a new IK
    again = scene.seeder.solve(kept.contacts, kept.normals)  # primed once only: solved again
    assert primed is not again
    # the seeds are the unscreened planner's: rows of the whole batch's one IK (the batched LM
    # couples its problems, so a solve of the kept rows alone may differ)
    whole = scene.seeder.solve(batch.contacts, batch.normals)
    assert np.array_equal(primed.q, whole.q[kept.indices])
    assert np.array_equal(primed.residual, whole.residual[kept.indices])


def test_latent_batches_yield_only_what_the_screen_passed(scene):
    from dexgrasp_agents.models import load_cvae

    cvae = load_cvae(None)
    budget = LatentBudget(latents_per_batch=8, max_latents=24, max_seconds=120.0)
    clock = StageClock()
    seen = drawn = 0
    for batch in latent_batches(cvae, scene.cloud, scene.surface, budget,
                                np.random.default_rng(3), clock, scene.screen):
        res = batch.screen
        assert isinstance(res, ScreenResult) and len(res.passed) == 8
        assert batch.sampled % 8 == 0 and batch.sampled >= 8  # with any wholly rejected batches
        assert sorted(batch.indices.tolist()) == np.flatnonzero(res.passed).tolist()
        assert batch.indices.tolist() == res.ranking().tolist()
        assert np.all(res.mu_ratio[batch.indices] <= ScreenConfig().max_mu_ratio)
        seen += len(batch)
        drawn += batch.sampled
    assert drawn <= 24 and seen <= drawn
    assert seen > 0
