"""Torch versions of the contact-frame matrix M = G E (see :mod:`dexgrasp_env.grasp.qp`)."""

from __future__ import annotations

import numpy as np
import torch

from dexgrasp_env.grasp.tangents import resolve_tangents
from dexgrasp_env.grasp.validate import check_normals
from dexgrasp_env.validation import as_array


def skew_t(v: torch.Tensor) -> torch.Tensor:
    """(..., 3) -> (..., 3, 3) with ``skew_t(v) @ f = v x f``."""
    z = torch.zeros_like(v[..., 0])
    return torch.stack([torch.stack([z, -v[..., 2], v[..., 1]], -1),
                        torch.stack([v[..., 2], z, -v[..., 0]], -1),
                        torch.stack([-v[..., 1], v[..., 0], z], -1)], -2)


def frames_t(normals: torch.Tensor | np.ndarray, tangents: object, like: torch.Tensor
             ) -> torch.Tensor:
    """Validated (B,3,3,3) local frames, rows (-n, t1, t2), as constants of ``like``'s dtype."""
    n_np = check_normals("normals", as_array("normals", _numpy(normals), (3, 3), lead=1))
    t_np = resolve_tangents(n_np, None if tangents is None else _numpy(tangents))
    e = np.concatenate([-n_np[..., None, :], t_np], axis=-2)
    return torch.as_tensor(e, dtype=like.dtype, device=like.device)


def frame_matrix_t(points: torch.Tensor, frames: torch.Tensor,
                   length_scale: float | None) -> torch.Tensor:
    """(B,3,3) points (differentiable), (B,3,3,3) frames -> M (B,6,9).

    Moments about the centroid divided by L = ``length_scale`` or, if None, the triplet's
    largest distance from the centroid (differentiable almost everywhere).
    """
    r = points - points.mean(dim=1, keepdim=True)
    if length_scale is None:
        ell = torch.linalg.norm(r, dim=-1).amax(dim=-1).clamp_min(1e-12)
    else:
        ell = torch.full(points.shape[:1], float(length_scale), dtype=points.dtype,
                         device=points.device)
    top = frames.transpose(-1, -2)  # (B,3,3xyz,3local)
    bottom = skew_t(r / ell[:, None, None]) @ top
    m = torch.cat([top, bottom], dim=-2)  # (B,3,6,3)
    return torch.cat([m[:, 0], m[:, 1], m[:, 2]], dim=-1)


def _numpy(x: object) -> np.ndarray:
    return x.detach().cpu().numpy() if isinstance(x, torch.Tensor) else np.asarray(x)
