"""The one perception pipeline: a raw tabletop cloud becomes the model every consumer uses."""

from __future__ import annotations

import numpy as np
import pytest

from dexgrasp_agents.perception import PerceptionConfig, perceive
from dexgrasp_agents.planners.context import SceneOptions, observation_model
from dexgrasp_env.errors import InvalidArgumentError, UnknownNameError


def _scene(rng: np.random.Generator, table: float = 0.03) -> np.ndarray:
    """A 6 x 4 x 10 cm box standing on a table at z = ``table`` (its visible sides from 1 cm up
    and its top) and 6,000 table points around it."""
    sides = np.c_[rng.uniform(-0.03, 0.03, 3000), rng.choice([-0.02, 0.02], 3000),
                  rng.uniform(0.01, 0.1, 3000)]
    top = np.c_[rng.uniform(-0.03, 0.03, 1000), rng.uniform(-0.02, 0.02, 1000), np.full(1000, 0.1)]
    board = np.c_[rng.uniform(-0.25, 0.25, (6000, 2)), np.zeros(6000)]
    board = board[(np.abs(board[:, 0]) > 0.035) | (np.abs(board[:, 1]) > 0.025)]
    return np.concatenate([sides, top, board]) + [0.0, 0.0, table]


def test_a_fitted_table_is_removed_and_the_model_reaches_it():
    seen = perceive(_scene(np.random.default_rng(0)), PerceptionConfig(), np.random.default_rng(1))
    assert seen.table_found and seen.table_height == pytest.approx(0.03, abs=1e-4)
    assert seen.points[:, 2].min() > 0.035  # no table point is left on the object
    assert seen.model.mesh.bounds[0, 2] == pytest.approx(0.03, abs=2e-4)  # completed down to it
    assert seen.model.mesh.volume == pytest.approx(0.06 * 0.04 * 0.1, rel=0.05)


def test_a_cloud_without_a_table_is_completed_down_to_the_default_height():
    rng = np.random.default_rng(0)
    box = _scene(rng, table=0.0)
    box = box[box[:, 2] > 0.005]  # an already segmented cloud, as DexGrasp-v0 observes
    seen = perceive(box, PerceptionConfig(), np.random.default_rng(1))
    assert not seen.table_found and seen.table_height == 0.0
    assert seen.model.mesh.bounds[0, 2] == pytest.approx(0.0, abs=1e-9)
    raised = perceive(box + [0, 0, 0.1], PerceptionConfig(default_table_height=0.1), np.random.default_rng(1))
    assert raised.model.mesh.bounds[0, 2] == pytest.approx(0.1, abs=1e-9)


def test_the_digest_names_the_model():
    cloud = _scene(np.random.default_rng(0))
    a = perceive(cloud, PerceptionConfig(), np.random.default_rng(1)).model
    b = perceive(cloud, PerceptionConfig(), np.random.default_rng(1)).model
    assert a.digest == b.digest and len(a.digest) == 16
    moved = perceive(cloud + [0.01, 0, 0], PerceptionConfig(), np.random.default_rng(1)).model
    heavier = perceive(cloud, PerceptionConfig(), np.random.default_rng(1), mass=0.3).model
    assert len({a.digest, moved.digest, heavier.digest}) == 3


def test_a_planner_plans_on_the_model_it_is_handed_and_perceives_once_otherwise():
    cloud = _scene(np.random.default_rng(0))
    handed = perceive(cloud, PerceptionConfig(smoothing_neighbours=16), np.random.default_rng(1)).model
    model, points = observation_model({"point_cloud": cloud, "object_model": handed}, SceneOptions(),
                                      np.random.default_rng(2))
    assert model is handed and points is handed.cloud
    own, _ = observation_model({"point_cloud": cloud}, SceneOptions(), np.random.default_rng(1))
    assert own.digest != handed.digest  # the planner's own settings (no smoothing) differ
    assert own.digest == perceive(cloud, SceneOptions().perception, np.random.default_rng(1)).model.digest
    with pytest.raises(InvalidArgumentError, match="object_model"):
        observation_model({"point_cloud": cloud, "object_model": "box"}, SceneOptions(),
                          np.random.default_rng(2))


def test_bad_settings_are_named():
    with pytest.raises(UnknownNameError, match="convex_hull"):
        PerceptionConfig(model_source="hull")
    with pytest.raises(InvalidArgumentError, match="table_height"):
        PerceptionConfig(table_height=float("nan"))
    with pytest.raises(InvalidArgumentError, match=r"\(N, 3\)"):
        perceive(np.zeros((10, 2)), PerceptionConfig(), np.random.default_rng(0))
