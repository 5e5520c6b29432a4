"""PointNet++ set abstraction in pure torch (no compiled point ops): FPS, ball query, grouping.

Shapes: ``B`` clouds of ``N`` points, ``M`` centres, ``K`` neighbours, ``C`` feature channels.
Coordinates are metres. Index computations (FPS, ball query) depend on xyz only and carry no
gradient; they are invariant under rigid motions of the cloud (distances are), so a moved cloud
gives the same indices for the same start point.
"""

from __future__ import annotations

import numpy as np
import torch
from torch import nn


def farthest_point_sample(xyz: torch.Tensor, m: int, start: torch.Tensor | None = None
                          ) -> torch.Tensor:
    """Farthest-point sampling: (B, N, 3) -> (B, m) int64 indices, the first being ``start``
    (B,) (default index 0). When m > N the order repeats (points are taken again).

    The greedy loop has m steps of a few tiny ops each, so per-op dispatch dominates: on CPU it
    runs in NumPy (about 10x faster than torch here, same arithmetic, same indices); on other
    devices in torch, with all pairwise squared distances precomputed when B N^2 <= 2^24."""
    b, n, _ = xyz.shape
    cur = torch.zeros(b, dtype=torch.long) if start is None else start.long()
    if xyz.device.type == "cpu":
        return torch.from_numpy(_fps_numpy(xyz.detach().numpy(), m, cur.numpy()))
    return _fps_torch(xyz.detach(), m, cur.to(xyz.device))


def _fps_torch(xyz: torch.Tensor, m: int, cur: torch.Tensor) -> torch.Tensor:
    b, n, _ = xyz.shape
    with torch.no_grad():
        idx = torch.empty(b, m, dtype=torch.long, device=xyz.device)
        dist = torch.full((b, n), float("inf"), dtype=xyz.dtype, device=xyz.device)
        rows = torch.arange(b, device=xyz.device)
        table = _sq_dist(xyz, xyz) if b * n * n <= 1 << 24 else None
        for i in range(m):
            idx[:, i] = cur
            d = table[rows, cur] if table is not None else _sq_dist(xyz[rows, cur][:, None], xyz)[:, 0]
            dist = torch.minimum(dist, d)
            cur = dist.argmax(-1)
    return idx


def _fps_numpy(xyz: np.ndarray, m: int, cur: np.ndarray) -> np.ndarray:
    b, n, _ = xyz.shape
    idx = np.empty((b, m), np.int64)
    dist = np.full((b, n), np.inf, xyz.dtype)
    rows = np.arange(b)
    cur = cur.astype(np.int64).copy()
    for i in range(m):
        idx[:, i] = cur
        np.minimum(dist, ((xyz - xyz[rows, cur][:, None]) ** 2).sum(-1), out=dist)
        cur = dist.argmax(-1)
    return idx


def _sq_dist(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """(B, M, 3), (B, N, 3) -> (B, M, N) squared distances, exact differences (no expansion)."""
    return ((a.unsqueeze(2) - b.unsqueeze(1)) ** 2).sum(-1)


def ball_query(xyz: torch.Tensor, centres: torch.Tensor, radius: float, k: int) -> torch.Tensor:
    """The first ``k`` points (in index order) within ``radius`` of each centre: (B, N, 3),
    (B, M, 3) -> (B, M, K) indices, padded with the first neighbour found (the nearest point
    when none is within the radius), as in the reference CUDA kernel."""
    with torch.no_grad():
        d2 = torch.cdist(centres, xyz) ** 2  # (B, M, N)
        n = xyz.shape[1]
        ar = torch.arange(n, device=xyz.device).expand_as(d2)
        key = torch.where(d2 <= radius * radius, ar, torch.full_like(ar, n))
        idx = key.topk(min(k, n), dim=-1, largest=False).values  # sorted ascending
        first = torch.where(idx[..., :1] < n, idx[..., :1], d2.argmin(-1, keepdim=True))
        idx = torch.where(idx < n, idx, first)
        if idx.shape[-1] < k:
            idx = torch.cat([idx, first.expand(*idx.shape[:-1], k - idx.shape[-1])], -1)
    return idx


def gather(x: torch.Tensor, idx: torch.Tensor) -> torch.Tensor:
    """(B, N, C) gathered by (B, ...) indices -> (B, ..., C)."""
    b = x.shape[0]
    flat = idx.reshape(b, -1)
    out = torch.gather(x, 1, flat.unsqueeze(-1).expand(-1, -1, x.shape[-1]))
    return out.reshape(*idx.shape, x.shape[-1])


def shared_mlp(widths: tuple[int, ...]) -> nn.Sequential:
    """Per-point MLP (Linear + ReLU on the last axis), ``widths`` = (in, h1, ..., out)."""
    layers: list[nn.Module] = []
    for a, c in zip(widths[:-1], widths[1:]):
        layers += [nn.Linear(a, c), nn.ReLU()]
    return nn.Sequential(*layers)


class SetAbstraction(nn.Module):
    """One single-scale level: M centres by FPS, K neighbours within ``radius``, a shared MLP on
    ((neighbour - centre) / radius, neighbour features), max-pooled per centre. ``m=None``
    groups all points around the origin (the global level), offsets divided by
    ``GLOBAL_SCALE``. Dividing the offsets keeps the MLP inputs O(1) for clouds in metres."""

    GLOBAL_SCALE = 0.1  # m

    def __init__(self, m: int | None, radius: float, k: int, in_ch: int,
                 widths: tuple[int, ...]) -> None:
        super().__init__()
        self.m, self.radius, self.k = m, radius, k
        self.mlp = shared_mlp((3 + in_ch, *widths))
        self.out_ch = widths[-1]

    def indices(self, xyz: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(centre indices (B, M), neighbour indices (B, M, K)) of a (B, N, 3) cloud."""
        centre = farthest_point_sample(xyz, self.m)
        return centre, ball_query(xyz, gather(xyz, centre), self.radius, self.k)

    def forward(self, xyz: torch.Tensor, feats: torch.Tensor | None,
                idx: tuple[torch.Tensor, torch.Tensor] | None = None
                ) -> tuple[torch.Tensor, torch.Tensor]:
        """(B, N, 3), (B, N, C) or None -> (centres (B, M, 3), features (B, M, C'))."""
        if self.m is None:
            grouped = xyz.unsqueeze(1) / self.GLOBAL_SCALE
            centres = xyz.new_zeros(xyz.shape[0], 1, 3)
            f = None if feats is None else feats.unsqueeze(1)
        else:
            centre_idx, nbr = self.indices(xyz) if idx is None else idx
            centres = gather(xyz, centre_idx)
            grouped = (gather(xyz, nbr) - centres.unsqueeze(2)) / self.radius
            f = None if feats is None else gather(feats, nbr)
        x = grouped if f is None else torch.cat([grouped, f], -1)
        return centres, self.mlp(x).amax(dim=2)


class PointNet2(nn.Module):
    """Two local levels and one global level -> a (B, C_out) feature of a centred cloud.

    Args:
        in_ch: extra per-point input features (0 for xyz only).
        levels: ((M, radius, K, widths), (M, radius, K, widths)) of the two local levels.
        global_widths: widths of the global level's MLP.
    """

    def __init__(self, in_ch: int, levels: tuple[tuple[int, float, int, tuple[int, ...]], ...],
                 global_widths: tuple[int, ...]) -> None:
        super().__init__()
        mods, ch = [], in_ch
        for m, r, k, w in levels:
            mods.append(SetAbstraction(m, r, k, ch, w))
            ch = w[-1]
        mods.append(SetAbstraction(None, 0.0, 0, ch, global_widths))
        self.levels = nn.ModuleList(mods)
        self.out_ch = global_widths[-1]

    def indices(self, xyz: torch.Tensor) -> list[tuple[torch.Tensor, torch.Tensor]]:
        """The FPS and ball-query indices of every local level (xyz only; reusable)."""
        out = []
        for level in self.levels[:-1]:
            centre, nbr = level.indices(xyz)
            out.append((centre, nbr))
            xyz = gather(xyz, centre)
        return out

    def forward(self, xyz: torch.Tensor, feats: torch.Tensor | None = None,
                idx: list[tuple[torch.Tensor, torch.Tensor]] | None = None) -> torch.Tensor:
        """(B, N, 3) centred cloud, optional (B, N, in_ch) features -> (B, out_ch)."""
        idx = self.indices(xyz) if idx is None else idx
        for level, i in zip(self.levels[:-1], idx):
            xyz, feats = level(xyz, feats, i)
        return self.levels[-1](xyz, feats)[1][:, 0]


__all__ = ["PointNet2", "SetAbstraction", "ball_query", "farthest_point_sample", "gather",
           "shared_mlp"]
