"""Shared scenes of the bilevel refinement tests: a box on the table and a tripod grasping it."""

from __future__ import annotations

import numpy as np
import torch
import trimesh

from dexgrasp_env.kinematics import HandKinematics

BOX_EXTENTS = (0.06, 0.08, 0.08)  # m, standing on the table (z = 0)
DEPTH = 0.005  # m: the tripod's pads this deep in the box (mid-band)


def box_mesh(extents: tuple[float, float, float] = BOX_EXTENTS) -> trimesh.Trimesh:
    """A box resting on the table z = 0, centred on the z axis (world frame, m)."""
    box = trimesh.creation.box(extents=extents)
    box.apply_translation((0.0, 0.0, extents[2] / 2))
    return box


def tripod_targets() -> tuple[np.ndarray, np.ndarray]:
    """Pad targets (3, 3) m (th, ff, mf) on the box's -x / +x faces, DEPTH inside, and the outward
    normals (3, 3) there: the thumb opposing the two fingers, a force-closure tripod."""
    hx = BOX_EXTENTS[0] / 2 - DEPTH
    targets = np.array([[-hx, 0.0, 0.06], [hx, 0.012, 0.06], [hx, -0.018, 0.06]])
    normals = np.array([[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    return targets, normals


def tripod_q(kin: HandKinematics) -> np.ndarray:
    """(22,) the IK solution of :func:`tripod_targets` (pads within 0.1 mm of the targets)."""
    targets, normals = tripod_targets()
    res = kin.solve_ik(torch.as_tensor(targets[None]), normals=torch.as_tensor(normals[None]),
                       max_iters=300, tol=1e-4)
    assert bool(res.converged.all()), res.residuals
    return res.q[0].numpy()


def seeds_near(q: np.ndarray, rng: np.random.Generator, n: int, offset=(0.003, 0.005),
               joint_noise: float = 0.01) -> np.ndarray:
    """(n, 22) seeds: the wrist moved by ``offset`` [min, max] m in a random direction, every
    angle (wrist rotations, fingers) perturbed by N(0, joint_noise) rad."""
    out = np.repeat(q[None], n, axis=0)
    step = rng.normal(size=(n, 3))
    step *= rng.uniform(*offset, size=(n, 1)) / np.linalg.norm(step, axis=1, keepdims=True)
    out[:, :3] += step
    out[:, 3:] += rng.normal(scale=joint_noise, size=(n, 19))
    return out
