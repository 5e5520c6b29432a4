"""What only the simulator knows about a plan: the object's true mass and how far the plan's
contacts lie from its true surface."""

from __future__ import annotations

from typing import Any

import numpy as np

from dexgrasp_env.grasp.mesh_distance import MeshDistance
from dexgrasp_env.rotations import quat_to_mat


def truth_terms(env: Any, plan: Any, object_pose: np.ndarray) -> dict[str, Any]:
    """``true_mass`` (kg) of the env's object and ``contact_true_distance`` (3,): the signed
    distance (m, negative inside) of the plan's contacts (th, ff, mf; world) to the object's
    true surface at ``object_pose`` (7,) (position m, quaternion w, x, y, z: where it was
    observed); NaN for contacts the plan does not carry."""
    asset = env.unwrapped.asset
    pose = np.asarray(object_pose, float)
    contacts = np.asarray(plan.contacts, float)
    local = (contacts - pose[:3]) @ quat_to_mat(pose[3:])  # world -> object frame
    out = np.full(3, np.nan)
    ok = np.isfinite(local).all(axis=1)
    if ok.any():
        out[ok] = MeshDistance.of(asset.sdf_mesh).signed_distance(local[ok])
    return {"true_mass": float(asset.mass), "contact_true_distance": out.tolist()}


__all__ = ["truth_terms"]
