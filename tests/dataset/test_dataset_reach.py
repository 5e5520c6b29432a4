"""The reach table (pad-triangle descriptor and nearest-sample distance), the IK order it gives a
task's candidates, and the per-task budgets."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from dexgrasp_dataset.caches import cached_kinematics
from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.pipeline.ik_filter import pad_targets
from dexgrasp_dataset.pipeline.order import reach_chunks
from dexgrasp_dataset.pipeline.reach import cached_reach, grasp_descriptor, sample_pad_triangles
from dexgrasp_dataset.pipeline.sampling import PoseCloud
from dexgrasp_dataset.run.task import STOP_REASONS, plan_object, run_pose
from dexgrasp_env.certificate import CertificateConfig
from dexgrasp_env.rotations import quat_to_mat


def _random_rotations(rng: np.random.Generator, n: int) -> np.ndarray:
    q = rng.normal(size=(n, 4))
    return np.stack([quat_to_mat(x / np.linalg.norm(x)) for x in q])


def _unit(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    v = rng.normal(size=shape)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def test_descriptor_is_invariant_to_rigid_motions_but_not_to_mirroring() -> None:
    rng = np.random.default_rng(0)
    p, n = rng.uniform(-0.1, 0.1, (20, 3, 3)), _unit(rng, (20, 3, 3))
    rot, shift = _random_rotations(rng, 20), rng.uniform(-1, 1, (20, 1, 3))
    moved = grasp_descriptor(np.einsum("bij,bkj->bki", rot, p) + shift, np.einsum("bij,bkj->bki", rot, n))
    np.testing.assert_allclose(moved, grasp_descriptor(p, n), atol=1e-9)
    mirror = np.diag([1.0, 1.0, -1.0])  # a left hand's grasp is not the right hand's
    assert not np.allclose(grasp_descriptor(p @ mirror, n @ mirror), grasp_descriptor(p, n), atol=1e-3)


def test_the_hands_own_pad_triangles_are_within_the_prune_distance() -> None:
    """Fresh hand configurations (another seed), moved by random wrist poses, lie within the
    default ``reach_max_distance`` of the table; with their pads facing away from the contacts
    (normals flipped) they lie farther. Breaking the descriptor's sign convention swaps the two."""
    cfg = GenerateConfig()
    table = cached_reach(cfg.hand, cfg.reach_samples, cfg.reach_seed)
    rng = np.random.default_rng(7)
    _, pads, dirs = sample_pad_triangles(cached_kinematics(cfg.hand), 200, rng)
    rot, shift = _random_rotations(rng, 200), rng.uniform(-0.5, 0.5, (200, 1, 3))
    pads = np.einsum("bij,bkj->bki", rot, pads) + shift
    dirs = np.einsum("bij,bkj->bki", rot, dirs)
    own, away = table.distance(pads, -dirs), table.distance(pads, dirs)
    assert (own <= cfg.reach_max_distance).mean() >= 0.98
    assert np.median(away) > np.quantile(own, 0.9)


def _cloud(rng: np.random.Generator, n: int) -> PoseCloud:
    pts = rng.uniform(-0.06, 0.06, (n, 3)) + [0.0, 0.0, 0.1]
    normals = _unit(rng, (n, 3))
    return PoseCloud(points=pts, normals=normals, tangents=np.zeros((n, 2, 3)), rotation=np.eye(3),
                     position=np.array([0.0, 0.0, 0.1]), spacing=0.01, sampled=n)


def test_reach_chunks_prune_by_distance_and_keep_the_seeded_order_within_a_bin() -> None:
    rng = np.random.default_rng(1)
    cloud = _cloud(rng, 40)
    asg = np.array([rng.choice(40, 3, replace=False) for _ in range(500)])
    cfg = replace(GenerateConfig(), reach_chunk=128, reach_bin=0.5, reach_max_distance=3.5)
    table = cached_reach(cfg.hand, cfg.reach_samples, cfg.reach_seed)
    start, pruned_total = 0, 0
    for chunk, pruned in reach_chunks(asg, cloud, cfg, table):
        block = asg[start:start + cfg.reach_chunk]
        assert len(chunk) + pruned == len(block)
        pos = [int(np.flatnonzero((block == a).all(1))[0]) for a in chunk]  # rows of the block
        p, n = cloud.points[chunk], cloud.normals[chunk]
        d = table.distance(pad_targets(p, n, cfg.pad_depth), n)
        assert np.all(d <= cfg.reach_max_distance)
        bins = np.floor(d / cfg.reach_bin)
        assert np.all(np.diff(bins) >= 0)  # nearest bins first
        for b in np.unique(bins):
            assert np.all(np.diff(np.array(pos)[bins == b]) > 0)  # seeded order inside a bin
        start += cfg.reach_chunk
        pruned_total += pruned
    assert start >= len(asg) and 0 < pruned_total < len(asg)


@pytest.fixture(scope="module")
def sugar_pose() -> dict:
    plan = plan_object("sugar_box", GenerateConfig(rest_poses=1))
    assert plan.error is None, plan.error
    return plan.poses[0]


def test_attempt_budget_stops_the_task_after_one_block(sugar_pose: dict) -> None:
    cfg = GenerateConfig(rest_poses=1, points=48, seed=3, certify=False, batch=64,
                         max_ik_attempts=1, hopeless_attempts=None)
    res = run_pose("sugar_box", 0, sugar_pose, cfg)
    assert res.error is None, res.error
    c = res.counts
    assert c["stopped_by"] == "ik_attempt_budget"
    assert c["ik_candidates"] == 64 and c["ik_attempts"] <= 64 * cfg.seeds_per_grasp
    assert c["reach_scored"] >= c["pruned_by_reach"] + c["ik_candidates"]
    lost = sum(c[k] for k in ("lost_no_clear_seed", "lost_ik_residual", "lost_collision", "lost_pad_band"))
    assert lost + c["kinematic_records"] == c["ik_candidates"]


def test_a_task_that_certifies_nothing_stops_with_its_reason(sugar_pose: dict) -> None:
    """A thousand times the object's mass is held by no grasp of this hand: no record certifies,
    and the task ends after ``hopeless_attempts`` instead of trying every candidate."""
    cfg = GenerateConfig(rest_poses=1, points=48, seed=3, batch=64, hopeless_attempts=1,
                         certificate=CertificateConfig(payload_margin=1000.0))
    res = run_pose("sugar_box", 0, sugar_pose, cfg)
    assert res.error is None, res.error
    c = res.counts
    assert "no_record_in_budget" in STOP_REASONS
    assert c["records"] == 0 and c["stopped_by"] == "no_record_in_budget"
    assert c["ik_candidates"] == 64 < c["reach_scored"] - c["pruned_by_reach"]  # candidates left
    assert sum(c["certificate_first_failure"].values()) == c["certificates_evaluated"]
