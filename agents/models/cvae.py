"""The fingertip-placement CVAE (paper Sec. 3.2, Eq. 3), GraspNet-style, PointNet++ backbones.

One PointNet++ backbone encodes the cloud O into a global feature g(O), shared by both halves
(one backbone pass per training step instead of two: the probe found the first level's shared MLP
dominates the step on 2 CPU cores). Encoder ``E(z | P, O)``: an MLP on [g(O), P] -> (mu,
log var); the placement P enters as its 9 local coordinates, so the encoder needs no per-point
grasp features. Decoder ``D(P | O, z)``: z joins g(O) (late fusion) and an MLP regresses the 9
coordinates, so n samples cost one cloud encoding. Both predict in the object-centred frame
of :mod:`dexgrasp_agents.models.frames`; :meth:`FingertipCVAE.sample` returns world points.
Loss (Eq. 3): element-wise L1 of the placement (m) + alpha * KL(E || N(0, I)).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch
from torch import nn

from dexgrasp_agents.models.config import CVAEConfig
from dexgrasp_agents.models.frames import object_frame, to_local, to_world
from dexgrasp_agents.models.pointnet2 import PointNet2, farthest_point_sample, gather
from dexgrasp_env.errors import InvalidArgumentError


def kl_normal(mu: torch.Tensor, logvar: torch.Tensor) -> torch.Tensor:
    """KL(N(mu, diag exp(logvar)) || N(0, I)) per row: (B, d) -> (B,) nats."""
    return 0.5 * (mu.pow(2) + logvar.exp() - 1.0 - logvar).sum(-1)


def resample(cloud: torch.Tensor, n: int, start: torch.Tensor | None = None) -> torch.Tensor:
    """(B, N, 3) -> (B, n, 3) by farthest-point sampling from ``start`` (B,) (default point 0);
    a cloud with fewer than n points is cycled in FPS order."""
    m = min(n, cloud.shape[1])
    idx = farthest_point_sample(cloud, m, start)
    if m < n:
        idx = idx.repeat(1, -(-n // m))[:, :n]
    return gather(cloud, idx)


def _head(widths: tuple[int, ...], out: int) -> nn.Sequential:
    layers: list[nn.Module] = []
    for a, b in zip(widths[:-1], widths[1:]):
        layers += [nn.Linear(a, b), nn.ReLU()]
    layers.append(nn.Linear(widths[-1], out))
    return nn.Sequential(*layers)


@dataclass(frozen=True)
class CVAESamples:
    """Prior samples: ``points`` (..., n, 3, 3) world frame, m, ordered (thumb, index, middle);
    ``latents`` (..., n, d), the z that gave each placement."""

    points: torch.Tensor
    latents: torch.Tensor


class FingertipCVAE(nn.Module):
    """Conditional VAE over three-finger placements given an object point cloud."""

    OUTPUT_SCALE = 0.1  # m: placements enter the encoder and leave the decoder in decimetres

    def __init__(self, config: CVAEConfig) -> None:
        super().__init__()
        self.config = c = config
        levels = tuple(zip(c.centres, c.radii, c.neighbours, c.sa_widths))
        self.net = PointNet2(0, levels, c.global_widths)
        g = c.global_widths[-1]
        self.enc_head = _head((g + 9, *c.head_widths), 2 * c.latent_dim)
        self.dec_head = _head((g + c.latent_dim, *c.head_widths), 9)

    # --- object frame -------------------------------------------------------------------------
    def frame(self, cloud: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """(B, num_points, 3) world cloud -> (local cloud, origin (B, 3), R (B, 3, 3))."""
        origin, rot = object_frame(cloud, self.config.canonical_yaw)
        return to_local(cloud, origin, rot), origin, rot

    # --- networks, local frame -----------------------------------------------------------------
    def cloud_feature(self, local: torch.Tensor) -> torch.Tensor:
        """(B, N, 3) local cloud -> (B, C) cloud feature g(O) (computed once per cloud)."""
        return self.net(local)

    def encode(self, feature: torch.Tensor, contacts: torch.Tensor
               ) -> tuple[torch.Tensor, torch.Tensor]:
        """(B, C) cloud features, (B, 3, 3) local contacts -> (mu, logvar), each (B, d)."""
        p = contacts.flatten(1) / self.OUTPUT_SCALE
        mu, logvar = self.enc_head(torch.cat([feature, p], -1)).chunk(2, -1)
        return mu, logvar.clamp(-12.0, 6.0)

    def decode(self, feature: torch.Tensor, z: torch.Tensor) -> torch.Tensor:
        """(B, C) cloud features, (B, d) latents -> (B, 3, 3) local placements, m."""
        return self.OUTPUT_SCALE * self.dec_head(torch.cat([feature, z], -1)).view(-1, 3, 3)

    def forward(self, local: torch.Tensor, contacts: torch.Tensor, eps: torch.Tensor
                ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Training pass in the local frame: z = mu + exp(logvar / 2) * eps.
        Returns (predicted local placements (B, 3, 3), mu, logvar)."""
        feat = self.cloud_feature(local)
        mu, logvar = self.encode(feat, contacts)
        z = mu + (0.5 * logvar).exp() * eps
        return self.decode(feat, z), mu, logvar

    def loss(self, local: torch.Tensor, contacts: torch.Tensor, eps: torch.Tensor
             ) -> dict[str, torch.Tensor]:
        """Eq. 3 averaged over the batch: ``rec`` (L1 summed over 9 coordinates, m), ``kl``
        (nats), ``loss`` = rec + alpha kl, and ``point_error`` (mean contact distance, m)."""
        pred, mu, logvar = self(local, contacts, eps)
        rec = (pred - contacts).abs().flatten(1).sum(-1).mean()
        kl = kl_normal(mu, logvar).mean()
        err = (pred - contacts).norm(dim=-1).mean()
        return {"loss": rec + self.config.alpha * kl, "rec": rec, "kl": kl, "point_error": err}

    # --- world-frame API ---------------------------------------------------------------------
    def _cloud(self, point_cloud: torch.Tensor | np.ndarray) -> tuple[torch.Tensor, bool]:
        p = next(self.parameters())
        cloud = torch.as_tensor(np.asarray(point_cloud) if not torch.is_tensor(point_cloud)
                                else point_cloud, dtype=p.dtype, device=p.device)
        if cloud.dim() not in (2, 3) or cloud.shape[-1] != 3 or cloud.shape[-2] < 3:
            raise InvalidArgumentError(
                f"point_cloud must have shape (N, 3) or (B, N, 3) with N >= 3, got "
                f"{tuple(cloud.shape)}")
        single = cloud.dim() == 2
        cloud = cloud.unsqueeze(0) if single else cloud
        if not torch.isfinite(cloud).all():
            raise InvalidArgumentError("point_cloud contains NaN or inf; expected finite metres")
        return resample(cloud, self.config.num_points), single

    @torch.no_grad()
    def sample(self, point_cloud: torch.Tensor | np.ndarray, n: int,
               generator: torch.Generator | None = None) -> CVAESamples:
        """``n`` prior samples z ~ N(0, I) per cloud, decoded to world-frame placements.

        Args:
            point_cloud: (N, 3) or (B, N, 3) world frame, m; any N >= 3 (resampled to
                ``config.num_points`` by FPS from point 0, so the same cloud always gives the
                same encoding).
            n: samples per cloud (>= 1).
            generator: the source of z (default: torch's global generator).

        Returns:
            :class:`CVAESamples` with ``points`` (n, 3, 3) (or (B, n, 3, 3)) and ``latents``
            (n, d) (or (B, n, d)).
        """
        if int(n) < 1:
            raise InvalidArgumentError(f"n must be >= 1 sample, got {n}")
        cloud, single = self._cloud(point_cloud)
        b, d = cloud.shape[0], self.config.latent_dim
        local, origin, rot = self.frame(cloud)
        feat = self.cloud_feature(local)
        z = torch.randn(b, n, d, generator=generator, dtype=cloud.dtype,
                        device="cpu" if generator is None else generator.device).to(cloud.device)
        pts = self.decode(feat.repeat_interleave(n, 0), z.reshape(b * n, d)).view(b, n * 3, 3)
        out = CVAESamples(to_world(pts, origin, rot).view(b, n, 3, 3), z)
        return CVAESamples(out.points[0], out.latents[0]) if single else out

    @torch.no_grad()
    def reconstruct(self, point_cloud: torch.Tensor | np.ndarray,
                    contacts: torch.Tensor | np.ndarray) -> torch.Tensor:
        """Posterior-mean reconstruction: (B, N, 3) clouds, (B, 3, 3) world contacts ->
        (B, 3, 3) world placements decoded from z = mu of the encoder."""
        cloud, single = self._cloud(point_cloud)
        c = torch.as_tensor(np.asarray(contacts) if not torch.is_tensor(contacts) else contacts,
                            dtype=cloud.dtype, device=cloud.device).reshape(cloud.shape[0], 3, 3)
        local, origin, rot = self.frame(cloud)
        feat = self.cloud_feature(local)
        mu, _ = self.encode(feat, to_local(c, origin, rot))
        out = to_world(self.decode(feat, mu), origin, rot)
        return out[0] if single else out


__all__ = ["CVAESamples", "FingertipCVAE", "kl_normal", "resample"]
