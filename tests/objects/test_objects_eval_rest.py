"""rest_poses: one seeded list per object (env and dataset), the evaluation pose always in it."""

from __future__ import annotations

import dataclasses
import zlib

import numpy as np
import pytest

from dexgrasp_env.errors import SimulationError
from dexgrasp_env.objects import (
    eval_rest_index,
    find_rest_poses,
    load_object,
    rest_pose_seed,
    rest_poses,
)
from dexgrasp_env.objects import eval_rest as module
from dexgrasp_env.rotations import quat_to_mat

DOWN = np.array([0.0, 0.0, -1.0])


def _down(quat) -> np.ndarray:
    """The table's direction in the object frame."""
    return quat_to_mat(np.asarray(quat, float)).T @ DOWN


def test_the_seed_is_the_crc32_of_the_name():
    assert rest_pose_seed("sugar_box") == zlib.crc32(b"sugar_box") == 2713380781
    asset = load_object("gelatin_box")
    poses = rest_poses(asset)
    drops = find_rest_poses(asset, n_drops=24, seed=zlib.crc32(b"gelatin_box"))
    assert [p.quat.tolist() for p in poses[: len(drops)]] == [p.quat.tolist() for p in drops]


@pytest.mark.parametrize("name", ["sugar_box", "tomato_soup_can", "mustard_bottle"])
def test_the_evaluation_pose_is_one_of_the_rest_poses(name):
    asset = load_object(name)
    pose = rest_poses(asset)[eval_rest_index(asset)]
    assert abs(_down(pose.quat) @ _down(asset.eval_quat)) > np.cos(np.radians(5.0))


def test_a_missed_evaluation_pose_is_settled_and_appended(monkeypatch):
    """The mustard bottle without its upright drops: the upright pose is checked in simulation
    and appended with frequency 0."""
    asset = load_object("mustard_bottle")
    upright = _down(asset.eval_quat)
    others = [p for p in rest_poses(asset) if _down(p.quat) @ upright < 0.9]
    monkeypatch.setattr(module, "find_rest_poses", lambda *a, **k: list(others))
    poses = rest_poses(asset)
    assert len(poses) == len(others) + 1 and poses[-1].frequency == 0.0
    assert _down(poses[-1].quat) @ upright > np.cos(np.radians(5.0))
    assert eval_rest_index(asset) == len(others)


def test_an_unstable_evaluation_pose_is_an_error(monkeypatch):
    asset = load_object("sugar_box")
    c, s = np.cos(np.pi / 8), np.sin(np.pi / 8)  # 45 degrees about x: on an edge
    tilted = dataclasses.replace(asset, eval_quat=np.array([c, s, 0.0, 0.0]))
    monkeypatch.setattr(module, "find_rest_poses", lambda *a, **k: [])
    with pytest.raises(SimulationError, match="evaluation pose of 'sugar_box' is not stable"):
        rest_poses(tilted)


def test_a_capsule_standing_on_its_round_end_is_not_a_stable_evaluation_pose(monkeypatch):
    """An unstable equilibrium: settled alone it stands still (symmetry), released 3 degrees off
    it falls over; the eval pose check must release it tilted to see that."""
    asset = dataclasses.replace(load_object("dev_capsule_00"), eval_quat=np.array([1.0, 0.0, 0.0, 0.0]))
    monkeypatch.setattr(module, "find_rest_poses", lambda *a, **k: [])
    with pytest.raises(SimulationError, match=r"released 3 deg off it up to (8|9)\d\.\d deg"):
        rest_poses(asset)


def test_a_standing_can_is_a_stable_evaluation_pose_when_released_tilted(monkeypatch):
    asset = load_object("tomato_soup_can")
    monkeypatch.setattr(module, "find_rest_poses", lambda *a, **k: [])
    pose = rest_poses(asset)[0]
    assert _down(pose.quat) @ _down(asset.eval_quat) > np.cos(np.radians(1.0))
