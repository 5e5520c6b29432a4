"""Static tables of :class:`~dexgrasp_env.kinematics.tree.FrameTree`, read from a pk chain."""

from __future__ import annotations

from dataclasses import dataclass

import pytorch_kinematics as pk
import torch

from dexgrasp_env.errors import AssetError


@dataclass(frozen=True)
class FrameRow:
    """One chain frame: its parent row (-1 for the root), depth, and joint (-1 if fixed)."""

    name: str
    parent: int
    depth: int
    offset: torch.Tensor  # (4, 4) link offset in the parent
    joint: int
    hinge: bool
    slide: bool
    axis: torch.Tensor  # (3,)


def check_joint_offset(frame: pk.Frame) -> None:
    """Raise AssetError unless the frame's joint sits at the frame origin (identity offset)."""
    off = frame.joint.offset
    if off is not None and not torch.equal(off.get_matrix()[0], torch.eye(4, dtype=off.dtype)):
        raise AssetError(f"joint {frame.joint.name!r} has an offset; FrameTree needs joints at frame origins")


def frame_rows(chain: pk.Chain, root: str) -> list[FrameRow]:
    """Breadth-first rows of the chain's frames below (and including) ``root``."""
    qnames = list(chain.get_joint_parameter_names())
    rows: list[FrameRow] = []
    queue = [(chain.find_frame(root), -1, 0)]
    while queue:
        frame, parent, depth = queue.pop(0)
        check_joint_offset(frame)
        rows.append(_row(frame, parent, depth, qnames))
        queue.extend((child, len(rows) - 1, depth + 1) for child in frame.children)
    return rows


def _row(frame: pk.Frame, parent: int, depth: int, qnames: list[str]) -> FrameRow:
    link = frame.link.offset
    mat = _orthonormal(link.get_matrix()[0] if link is not None else torch.eye(4))
    kind = frame.joint.joint_type
    fixed = kind == "fixed"
    axis = torch.zeros(3, dtype=mat.dtype) if fixed else frame.joint.axis.reshape(3).to(mat.dtype)
    return FrameRow(frame.name, parent, depth, mat, -1 if fixed else qnames.index(frame.joint.name),
                    kind == "revolute", kind == "prismatic", axis)


def _orthonormal(mat: torch.Tensor) -> torch.Tensor:
    """``mat`` (4, 4) in float64 with its rotation block projected onto SO(3) (polar, via SVD).

    pytorch-kinematics builds link offsets from float32 quaternions, leaving rotations off by
    ~1e-8; the geometric Jacobian formula assumes exact rotations, so snap them back.
    """
    mat = mat.to(torch.float64).clone()
    u, _, vt = torch.linalg.svd(mat[:3, :3])
    mat[:3, :3] = u @ vt
    return mat


def local_bases(offset: torch.Tensor, axis: torch.Tensor) -> torch.Tensor:
    """(F, 3, 4, 4): ``S K``, ``S K^2`` (hinge, Rodrigues) and ``S [0 a; 0 0]`` (slide) per frame."""
    x, y, z = axis.unbind(-1)
    zero = torch.zeros_like(x)
    k3 = torch.stack([zero, -z, y, z, zero, -x, -y, x, zero], dim=-1).reshape(-1, 3, 3)
    k = offset.new_zeros(len(axis), 4, 4)
    k[:, :3, :3] = k3
    slide = offset.new_zeros(len(axis), 4, 4)
    slide[:, :3, 3] = axis
    return torch.stack([offset @ k, offset @ k @ k, offset @ slide], dim=1)


def joint_maps(parent: list[int], joint: list[int]) -> tuple[list[int], list[list[bool]]]:
    """Frame of each joint (nq,) and the ancestor table (F, nq) of a flat tree."""
    nq = max(joint) + 1
    joint_frame = [joint.index(j) for j in range(nq)]
    ancestors = []
    for f in range(len(parent)):
        row = [False] * nq
        while f >= 0:
            if joint[f] >= 0:
                row[joint[f]] = True
            f = parent[f]
        ancestors.append(row)
    return joint_frame, ancestors


def level_parents(parent: list[int], depth: list[int],
                  device: torch.device | str) -> tuple[tuple[int, int, torch.Tensor | None], ...]:
    """Per depth >= 1: (start, stop, parent rows within the previous depth, or None if 1:1)."""
    if any(b < a for a, b in zip(depth, depth[1:])):
        raise AssetError(f"chain frames must be in breadth-first order, got depths {depth}")
    bounds = [(d, depth.index(d), len(depth) - depth[::-1].index(d)) for d in range(max(depth) + 1)]
    out = []
    for (_, ps, pe), (_, s, e) in zip(bounds, bounds[1:]):
        rel = [parent[f] - ps for f in range(s, e)]
        same = rel == list(range(pe - ps))
        out.append((s, e, None if same else torch.tensor(rel, device=device)))
    return tuple(out)
