"""Placement proposals: CVAE samples, projected onto the object model (paper Sec. 3.3).

``P' = argmin_{p_o in dO} |p_o - p_i|`` for each CVAE point ``p_i`` (thumb, index, middle), with
the outward normal of the model there; the IK then aims each pad ``pad_depth`` inside it.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import torch

from dexgrasp_env.errors import InvalidArgumentError


@dataclass(frozen=True)
class Proposals:
    """B proposed placements, world frame (m), ordered (thumb, index, middle).

    Attributes:
        raw: (B, 3, 3) the CVAE's points. contacts: (B, 3, 3) their projections on the model.
        normals: (B, 3, 3) outward unit normals there. latents: (B, d) the latents that gave them.
        sampled: latents drawn for this batch (B, or more when a screen rejected some;
            :func:`~dexgrasp_agents.planners.sampling.latent_batches` also counts the batches
            the screen rejected entirely since the previous yielded one).
        indices: (B,) each placement's index among the ``sampled``.
        screen: the :class:`~dexgrasp_agents.planners.screening.ScreenResult` of the ``sampled``
            placements, or None when unscreened.
    """

    raw: np.ndarray
    contacts: np.ndarray
    normals: np.ndarray
    latents: np.ndarray
    sampled: int | None = None
    indices: np.ndarray | None = None
    screen: Any = None

    def __post_init__(self) -> None:
        if self.sampled is None:
            object.__setattr__(self, "sampled", len(self.raw))
        if self.indices is None:
            object.__setattr__(self, "indices", np.arange(len(self.raw)))

    def __len__(self) -> int:
        return len(self.raw)

    def subset(self, rows, screen: Any = None) -> Proposals:
        """The placements ``rows`` (indices into this batch, in that order), the same
        ``sampled``; ``screen`` replaces the screen result when given."""
        r = np.asarray(rows, dtype=int).reshape(-1)
        return replace(self, raw=self.raw[r], contacts=self.contacts[r], normals=self.normals[r],
                       latents=self.latents[r], indices=self.indices[r],
                       screen=self.screen if screen is None else screen)


def torch_generator(rng: np.random.Generator) -> torch.Generator:
    """A torch generator seeded from ``rng`` (one draw), so a planner's samples follow its rng."""
    return torch.Generator().manual_seed(int(rng.integers(0, 2**62)))


def project_placements(points: np.ndarray, surface) -> tuple[np.ndarray, np.ndarray]:
    """Closest surface points (B, 3, 3) and outward normals (B, 3, 3) of ``points`` (B, 3, 3)
    on ``surface`` (a :class:`~dexgrasp_agents.planners.bilevel.surface.MeshSurface`)."""
    p = np.asarray(points, dtype=float)
    if p.ndim != 3 or p.shape[1:] != (3, 3):
        raise InvalidArgumentError(f"points must have shape (B, 3, 3), got {p.shape}")
    closest, normals = surface.closest(p.reshape(-1, 3))
    return closest.reshape(p.shape), normals.reshape(p.shape)


def propose(cvae, cloud: np.ndarray, surface, n: int, generator: torch.Generator) -> Proposals:
    """``n`` CVAE samples for ``cloud`` (N, 3) world (m), projected onto ``surface``."""
    samples = cvae.sample(np.asarray(cloud, dtype=np.float32), int(n), generator=generator)
    raw = samples.points.detach().cpu().numpy().astype(float)
    contacts, normals = project_placements(raw, surface)
    return Proposals(raw, contacts, normals, samples.latents.detach().cpu().numpy().astype(float))


__all__ = ["Proposals", "project_placements", "propose", "torch_generator"]
