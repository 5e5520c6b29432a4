"""The object-centred frame the CVAE predicts in.

Origin: the centroid of the (resampled) cloud. Axes: world z stays up (the table is horizontal
and clouds come in the world frame); with ``canonical_yaw`` the local x axis is the principal
axis of the cloud's horizontal spread (largest eigenvector of the 2x2 xy covariance), its sign
chosen so that the third moment of the points along it is >= 0, and y = z x x. Translating the
cloud and rotating it about the vertical therefore moves the frame with it, so predictions are
equivariant to those motions (exactly, except where the cloud is symmetric enough that the axis
or its sign is decided by rounding: round objects standing up, symmetric boxes).

``world = local @ R.T + origin``; ``local = (world - origin) @ R``; R (B, 3, 3) has the local
axes as columns.
"""

from __future__ import annotations

import torch


def object_frame(cloud: torch.Tensor, canonical_yaw: bool) -> tuple[torch.Tensor, torch.Tensor]:
    """(B, N, 3) world cloud -> (origin (B, 3), R (B, 3, 3))."""
    origin = cloud.mean(dim=1)
    b = cloud.shape[0]
    rot = torch.eye(3, dtype=cloud.dtype, device=cloud.device).repeat(b, 1, 1)
    if not canonical_yaw:
        return origin, rot
    xy = (cloud - origin.unsqueeze(1))[..., :2].double()
    cov = xy.transpose(1, 2) @ xy / cloud.shape[1]
    axis = torch.linalg.eigh(cov).eigenvectors[..., :, 1]  # (B, 2), largest eigenvalue last
    skew = ((xy @ axis.unsqueeze(-1)).squeeze(-1) ** 3).sum(-1)
    axis = torch.where((skew < 0).unsqueeze(-1), -axis, axis).to(cloud.dtype)
    rot[:, 0, 0], rot[:, 1, 0] = axis[:, 0], axis[:, 1]
    rot[:, 0, 1], rot[:, 1, 1] = -axis[:, 1], axis[:, 0]
    return origin, rot


def to_local(x: torch.Tensor, origin: torch.Tensor, rot: torch.Tensor) -> torch.Tensor:
    """World points (B, ..., 3) -> local, for frames (B, 3), (B, 3, 3)."""
    shape = x.shape
    flat = x.reshape(shape[0], -1, 3)
    return ((flat - origin.unsqueeze(1)) @ rot).reshape(shape)


def to_world(x: torch.Tensor, origin: torch.Tensor, rot: torch.Tensor) -> torch.Tensor:
    """Local points (B, ..., 3) -> world."""
    shape = x.shape
    flat = x.reshape(shape[0], -1, 3)
    return (flat @ rot.transpose(1, 2) + origin.unsqueeze(1)).reshape(shape)


__all__ = ["object_frame", "to_local", "to_world"]
