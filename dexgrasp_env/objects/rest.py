"""Stable rest poses of an object on the table, found by dropping it in MuJoCo."""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np
import trimesh

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.objects.asset import ObjectAsset
from dexgrasp_env.objects.cache import cache_root, content_key, load_arrays, save_arrays
from dexgrasp_env.objects.dropsim import FRICTION, SOLREF, TIMESTEP, simulate_drops
from dexgrasp_env.objects.rest_cluster import ANGLE_TOL, SHAPE_TOL, cluster_poses
from dexgrasp_env.rotations import canonical_yaw, mat_to_quat, quat_to_mat, random_quats

DROP_HEIGHT = 0.01  # m: lowest point above the table at release
MAX_TIME = 3.0  # s of simulated time per batch of drops
N_SAMPLES = 2048  # surface samples describing a pose


@dataclass(frozen=True, eq=False)
class RestPose:
    """A stable pose of an object on the table (world frame, table top z = 0).

    Attributes:
        quat: (4,) w, x, y, z object -> world, yaw canonicalised (see rotations.canonical_yaw).
        position: (3,) origin position (m), xy = 0, the object touching z = 0.
        frequency: fraction of the drops that ended in this pose (the poses' frequencies sum to 1).
    """

    quat: np.ndarray
    position: np.ndarray
    frequency: float


def find_rest_poses(
    asset: ObjectAsset,
    *,
    n_drops: int = 24,
    seed: int = 0,
    cache_dir: str | os.PathLike[str] | None = None,
) -> list[RestPose]:
    """Drop ``asset`` ``n_drops`` times from seeded uniform random orientations (1 cm above the
    table), simulate until it rests, and group the final orientations into distinct poses.

    Returns the poses sorted by frequency, most frequent first. Cached on disk (key: collision
    geometry, mass, inertia, parameters and seed).
    """
    if not isinstance(n_drops, (int, np.integer)) or n_drops < 1:
        raise InvalidArgumentError(f"n_drops={n_drops!r}: expected an integer >= 1")
    key = _key(asset, n_drops, seed)
    path = cache_root(cache_dir) / "rest_poses" / f"{key}.npz"
    cached = load_arrays(path)
    if cached is None:
        cached = _compute(asset, n_drops, seed)
        save_arrays(path, cached)
    return [
        RestPose(quat=q, position=asset.rest_position(q), frequency=float(f))
        for q, f in zip(cached["quats"], cached["frequencies"])
    ]


def _compute(asset: ObjectAsset, n_drops: int, seed: int) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    final, _ = simulate_drops(asset, random_quats(rng, n_drops), DROP_HEIGHT, MAX_TIME)
    samples = _surface_samples(asset, seed)
    groups = cluster_poses(final, samples, float(np.linalg.norm(asset.extents)))
    groups.sort(key=len, reverse=True)
    # Each pose is represented by its lowest member (least potential energy: the best settled).
    leads = [min(g, key=lambda i: asset.resting_height(final[i])) for g in groups]
    quats = np.array([mat_to_quat(canonical_yaw(quat_to_mat(final[i]))) for i in leads])
    freqs = np.array([len(g) / n_drops for g in groups])
    return {"quats": quats, "frequencies": freqs}


def _surface_samples(asset: ObjectAsset, seed: int) -> np.ndarray:
    """Seeded area-uniform samples (N_SAMPLES, 3) of the watertight surface (object frame, m)."""
    points, _ = trimesh.sample.sample_surface(asset.sdf_mesh, N_SAMPLES, seed=seed)
    return np.asarray(points, dtype=float)


def _key(asset: ObjectAsset, n_drops: int, seed: int) -> str:
    params = dict(v=1, n=n_drops, seed=seed, h=DROP_HEIGHT, t=MAX_TIME, dt=TIMESTEP, f=FRICTION,
                  s=SOLREF, a=float(ANGLE_TOL), tol=SHAPE_TOL, ns=N_SAMPLES, m=asset.mass)
    return content_key("rest-v1", *asset.collision_parts, np.asarray(asset.inertia), params)
