"""Segmentation of a raw cloud and the object models built from it."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import dexgrasp_env  # noqa: F401 - registers DexGrasp-v0
from dexgrasp_env.perception import (build_model, convex_hull_model, fit_table_plane,
                                     privileged_model, segment_object)
from dexgrasp_env.errors import InvalidArgumentError, UnknownNameError


@pytest.fixture(scope="module")
def observed():
    """A camera cloud of the sugar box in DexGrasp-v0 and its true pose."""
    env = gym.make("DexGrasp-v0", object_name="sugar_box")
    obs, info = env.reset(seed=3)
    env.close()
    return obs["point_cloud"].astype(float), info["object_pose"]


def _raw(cloud: np.ndarray, rng: np.random.Generator) -> tuple[np.ndarray, int, int]:
    """The object cloud with 1 mm noise, 2000 table points (z ~ N(0, 1 mm)) and 30 strays."""
    table = np.c_[rng.uniform(-0.3, 0.3, (2000, 2)), rng.normal(0.0, 0.001, 2000)]
    stray = rng.uniform([-0.3, -0.3, 0.05], [0.3, 0.3, 0.4], (30, 3))
    obj = cloud + rng.normal(0.0, 0.001, cloud.shape)
    return np.concatenate([obj, table, stray]), len(obj), len(table)


def test_segmentation_removes_table_and_outliers(observed):
    cloud, pose = observed
    raw, n_obj, n_table = _raw(cloud, np.random.default_rng(0))
    seg = segment_object(raw, rng=np.random.default_rng(1))
    truth = privileged_model("sugar_box", pose)
    dist = np.abs(truth.signed_distance(seg))
    assert dist.max() < 0.006  # every kept point lies on the object (no table point, no stray)
    assert np.min(seg[:, 2]) > 0.004
    assert len(seg) >= 0.9 * n_obj  # the object itself survives


def test_object_cloud_without_table_keeps_its_faces(observed):
    cloud, _ = observed
    assert fit_table_plane(cloud, np.random.default_rng(0)) is None  # the box top is no table
    seg = segment_object(cloud, rng=np.random.default_rng(0))
    assert len(seg) >= 0.95 * len(cloud)
    assert seg[:, 2].max() == pytest.approx(cloud[:, 2].max(), abs=0.005)


def test_known_table_height_and_crop(observed):
    cloud, _ = observed
    raw, _, _ = _raw(cloud, np.random.default_rng(2))
    lo, hi = cloud.min(0), cloud.max(0)
    seg = segment_object(raw, table_height=0.0, crop=(lo - 0.01, hi + 0.01))
    assert np.all(seg[:, 2] > 0.004) and np.all(seg >= lo - 0.01) and np.all(seg <= hi + 0.01)
    with pytest.raises(InvalidArgumentError, match="crop"):
        segment_object(raw, crop=(hi, lo))
    with pytest.raises(InvalidArgumentError, match="min_points"):
        segment_object(raw, crop=((5, 5, 5), (6, 6, 6)))


def test_convex_hull_model_encloses_the_cloud(observed):
    cloud, pose = observed
    model = build_model("convex_hull", cloud)
    assert model.source == "convex_hull" and model.mesh.is_watertight
    assert np.all(model.signed_distance(cloud) <= 1e-9)
    assert model.stated_mass is None and model.mass_source == "unknown"  # no mass guessed
    assert build_model("convex_hull", cloud, mass=0.3).stated_mass == 0.3
    # the asset is the same surface in its own frame (origin at the centre of mass)
    local = np.asarray(model.asset.sdf_mesh.vertices) + model.pose[:3]
    assert np.allclose(np.sort(local, axis=0), np.sort(model.mesh.vertices, axis=0), atol=1e-12)
    truth = privileged_model("sugar_box", pose)
    assert truth.source == "privileged"
    assert model.mesh.volume == pytest.approx(truth.mesh.volume, rel=0.1)


def test_model_errors(observed):
    cloud, _ = observed
    with pytest.raises(UnknownNameError, match="convex_hull"):
        build_model("poisson", cloud)
    with pytest.raises(InvalidArgumentError, match="object_pose"):
        build_model("privileged", cloud)
    with pytest.raises(InvalidArgumentError, match="volume"):
        convex_hull_model(np.c_[cloud[:, :2], np.zeros(len(cloud))])
