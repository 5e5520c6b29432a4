"""The shipped CVAE samples graspable placements, not just points on the cloud.

Its 3 x 64 placements on an observed sugar box (DexGrasp-v0's cloud, seed 0), each snapped to
the nearest cloud point with the true mesh's normal there, are wrench-feasible at mu = 0.5 (the
exact test) far more often than random triplets of the same cloud (MODEL_CARD.md: 0.71 against
0.13 held out). Before this test, a sampler that returned random cloud points was caught only by a
latent round-trip test.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import torch
import trimesh
from scipy.spatial import cKDTree

import dexgrasp_env  # noqa: F401 - registers DexGrasp-v0
from dexgrasp_agents.models import load_cvae
from dexgrasp_env.grasp import is_wrench_feasible
from dexgrasp_env.objects import load_object
from dexgrasp_env.rotations import quat_to_mat

MU = 0.5


def _feasible(triplets: np.ndarray, mesh: trimesh.Trimesh, pose: np.ndarray) -> np.ndarray:
    rot = quat_to_mat(pose[3:7])
    distinct = np.ones(len(triplets), bool)
    for a, b in ((0, 1), (0, 2), (1, 2)):
        distinct &= np.linalg.norm(triplets[:, a] - triplets[:, b], axis=1) > 1e-6
    out = np.zeros(len(triplets), bool)
    t = triplets[distinct]
    local = (t.reshape(-1, 3) - pose[:3]) @ rot
    _, _, face = trimesh.proximity.closest_point(mesh, local)
    normals = (mesh.face_normals[face] @ rot.T).reshape(t.shape)
    out[distinct] = is_wrench_feasible(t, normals, MU)
    return out


def test_shipped_cvae_placements_are_feasible_far_more_often_than_random_triplets():
    env = gym.make("DexGrasp-v0", object_name="sugar_box")
    try:
        obs, info = env.reset(seed=0)
    finally:
        env.close()
    cloud = np.asarray(obs["point_cloud"], float)
    pose = np.asarray(info["object_pose"], float)
    mesh = load_object("sugar_box").mesh
    model = load_cvae()
    samples = model.sample(cloud, 64, generator=torch.Generator().manual_seed(0))
    placements = samples.points.double().numpy()
    snapped = cloud[cKDTree(cloud).query(placements.reshape(-1, 3))[1]].reshape(-1, 3, 3)
    rng = np.random.default_rng(0)
    random = cloud[np.array([rng.choice(len(cloud), 3, replace=False) for _ in range(1000)])]
    ours, chance = _feasible(snapped, mesh, pose).mean(), _feasible(random, mesh, pose).mean()
    # measured 2026-12: 0.672 against 0.082 (x8.2)
    assert ours >= 0.4 and ours >= 3.0 * chance, f"CVAE {ours:.3f}, random triplets {chance:.3f}"
