"""Batched forward kinematics and point Jacobians over a pytorch-kinematics chain's own data.

:class:`FrameTree` flattens a ``pk.Chain`` (frame offsets, joint axes, joint types, parents) into
a few tensors, frames in breadth-first order so that each depth is one contiguous block. A frame's
transform in its parent is affine in (sin t, 1 - cos t, d) of its joint value (Rodrigues), so all
local transforms come from one contraction with precomputed bases; world transforms then need one
batched product per depth. Plain torch, differentiable in ``q``. Requires joint offsets to be the
identity (joints at their frame origins; checked), as :mod:`dexgrasp_env.kinematics.chain` ensures.
"""

from __future__ import annotations

from dataclasses import dataclass

import pytorch_kinematics as pk
import torch

from dexgrasp_env.kinematics.tree_data import frame_rows, joint_maps, level_parents, local_bases


@dataclass(frozen=True)
class FrameTree:
    """Flat kinematic tree: F frames in breadth-first order (frame 0 the root), nq joints."""

    names: tuple[str, ...]
    offset: torch.Tensor  # (F, 4, 4) static transform of each frame in its parent (m)
    basis: torch.Tensor  # (F, 3, 4, 4) local-transform increments per (sin t, 1 - cos t, d)
    joint: torch.Tensor  # (F,) long, q index of the frame's joint (clamped to 0 if fixed)
    kind: torch.Tensor  # (F, 3) 0/1: [hinge, hinge, slide] selectors of the coefficients
    levels: tuple[tuple[int, int, torch.Tensor | None], ...]  # (start, stop, parent rows in prev level)
    axis: torch.Tensor  # (nq, 3) joint axes in their frames
    joint_frame: torch.Tensor  # (nq,) long, frame of each q entry's joint
    hinge: torch.Tensor  # (nq,) bool
    ancestors: torch.Tensor  # (F, nq) bool: joint j moves frame f

    @classmethod
    def from_chain(cls, chain: pk.Chain, root: str) -> FrameTree:
        """Walk ``chain`` from the frame named ``root`` (public Frame API) and collect its data."""
        rows = frame_rows(chain, root)
        dtype, device = chain.dtype, chain.device
        offset = torch.stack([r.offset for r in rows]).to(dtype=dtype, device=device)
        axes = torch.stack([r.axis for r in rows]).to(dtype=dtype, device=device)
        joint_frame, ancestors = joint_maps([r.parent for r in rows], [r.joint for r in rows])
        jf = torch.tensor(joint_frame, device=device)
        kind = torch.tensor([[r.hinge, r.hinge, r.slide] for r in rows], dtype=dtype, device=device)
        return cls(
            names=tuple(r.name for r in rows), offset=offset, basis=local_bases(offset, axes),
            joint=torch.tensor([max(r.joint, 0) for r in rows], device=device), kind=kind,
            levels=level_parents([r.parent for r in rows], [r.depth for r in rows], device),
            axis=axes[jf], joint_frame=jf, hinge=kind[jf, 0] > 0,
            ancestors=torch.tensor(ancestors, device=device),
        )

    def index(self, name: str) -> int:
        """Frame index of ``name`` (ValueError if absent; callers pass known names)."""
        return self.names.index(name)

    def forward(self, q: torch.Tensor) -> torch.Tensor:
        """World transforms (F, B, 4, 4) of all frames (rotation, translation in m) at q (B, nq)."""
        theta = q[:, self.joint].T  # (F, B)
        coef = torch.stack([torch.sin(theta), 1.0 - torch.cos(theta), theta], dim=-1) * self.kind[:, None]
        local = self.offset[:, None] + torch.einsum("fbk,fkij->fbij", coef, self.basis)
        world = [local[:1]]
        for start, stop, parents in self.levels:
            prev = world[-1] if parents is None else world[-1][parents]
            world.append(prev @ local[start:stop])
        return torch.cat(world)

    def point_jacobian(self, world: torch.Tensor, frames: torch.Tensor,
                       points: torch.Tensor | None = None) -> torch.Tensor:
        """d(world point fixed to each frame in ``frames`` (k,)) / d q: (B, k, 3, nq).

        ``points`` (B, k, 3) are world positions of points rigidly attached to those frames
        (default: the frames' origins), ``world`` comes from :meth:`forward`. Column j is
        ``a_j x (p - o_j)`` for a hinge and ``a_j`` for a slide, where ``a_j`` is the world axis
        and ``o_j`` the world origin of joint j's frame; zero if j is not an ancestor.
        """
        tj = world[self.joint_frame]  # (nq, B, 4, 4)
        a = (tj[..., :3, :3] @ self.axis[:, None, :, None])[..., 0].transpose(0, 1)  # (B, nq, 3)
        o = tj[..., :3, 3].transpose(0, 1)  # (B, nq, 3)
        p = world[frames, :, :3, 3].transpose(0, 1) if points is None else points  # (B, k, 3)
        a = a[:, None].expand(-1, len(frames), -1, -1)
        lever = p[:, :, None, :] - o[:, None]  # (B, k, nq, 3)
        col = torch.where(self.hinge[:, None], torch.linalg.cross(a, lever), a)
        return (col * self.ancestors[frames][None, :, :, None]).transpose(-1, -2)


__all__ = ["FrameTree"]
