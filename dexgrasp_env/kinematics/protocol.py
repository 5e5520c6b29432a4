"""``KinematicModel``: what IK, its seeding and the wrench residual J(q) need of a hand model.

:class:`dexgrasp_env.kinematics.HandKinematics` implements it; the solvers depend on this protocol
only, so they never import the concrete class (and a user's own hand model can drive them).
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np
import torch

from dexgrasp_env.hand import HandSpec


@runtime_checkable
class KinematicModel(Protocol):
    """Batched, differentiable kinematics of the hand on its 6-DoF wrist (world frame, SI units).

    ``q`` is (B, nq) or (nq,) in the hand's layout; outputs are batched. Pads are in the hand's
    finger order (Allegro and LEAP: ff, mf, rf, th).

    Attributes:
        hand: the :class:`HandSpec` (finger slices, idle fingers' pose).
        dtype, device: of every tensor returned.
        lower, upper: (nq,) joint limits (m for the wrist slides, rad for the hinges).
    """

    hand: HandSpec
    dtype: torch.dtype
    device: torch.device
    lower: torch.Tensor
    upper: torch.Tensor

    def fingertips(self, q: torch.Tensor | np.ndarray) -> torch.Tensor:
        """Pad positions (B, 4, 3), m."""
        ...

    def fingertips_and_jacobians(self, q: torch.Tensor | np.ndarray) -> tuple[torch.Tensor, torch.Tensor]:
        """Pad positions (B, 4, 3) and their Jacobians (B, 4, 3, 22)."""
        ...

    def pads_and_normal_points(self, q: torch.Tensor, lever: float) -> tuple[torch.Tensor, ...]:
        """Pads (B, 4, 3), their Jacobians (B, 4, 3, 22), ``pad + lever * pad normal`` (B, 4, 3)
        and its Jacobians (B, 4, 3, 22) (``lever`` in m)."""
        ...

    def clamp(self, q: torch.Tensor) -> torch.Tensor:
        """``q`` (..., 22) clamped into [lower, upper]."""
        ...


__all__ = ["KinematicModel"]
