"""Argument validation for the kinematics API (done once per call, before any computation)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import torch

from dexgrasp_env.errors import InvalidArgumentError, unknown_name
from dexgrasp_env.hand import FINGERS, NQ, HandSpec


def as_batch(x: torch.Tensor | np.ndarray, shape: tuple[int, ...], name: str,
             dtype: torch.dtype, device: torch.device) -> torch.Tensor:
    """``x`` as a finite (B, *shape) tensor; a single (*shape) input becomes B = 1.

    Keeps the autograd graph of a tensor input (only dtype/device are converted).
    """
    t = torch.as_tensor(x).to(dtype=dtype, device=device)
    if tuple(t.shape) == shape:
        t = t.unsqueeze(0)
    if t.dim() != len(shape) + 1 or tuple(t.shape[1:]) != shape:
        want = ", ".join(str(s) for s in shape)
        raise InvalidArgumentError(f"{name} must have shape (B, {want}) or ({want}), got {tuple(t.shape)}")
    if not bool(torch.isfinite(t).all()):
        raise InvalidArgumentError(f"{name} must be finite, got NaN or inf in {name} of shape {tuple(t.shape)}")
    return t


def as_q(q: torch.Tensor | np.ndarray, dtype: torch.dtype, device: torch.device,
         nq: int = NQ) -> torch.Tensor:
    """Hand configuration(s) as a finite (B, nq) tensor."""
    return as_batch(q, (nq,), "q", dtype, device)


def finger_indices(fingers: Sequence[str], hand: HandSpec | None = None) -> list[int]:
    """Indices into the hand's fingers (default: the Allegro's ff, mf, rf, th) of ``fingers``:
    non-empty, known, no repeats."""
    known = hand.fingers if hand is not None else FINGERS
    if isinstance(fingers, str):
        raise InvalidArgumentError(f"fingers must be a sequence of finger names, got the string {fingers!r}")
    names = list(fingers)
    if not names:
        raise InvalidArgumentError(f"fingers must name at least one of {', '.join(known)}, got []")
    for f in names:
        if f not in known:
            raise unknown_name("finger", f, known)
    if len(set(names)) != len(names):
        raise InvalidArgumentError(f"fingers must not repeat, got {names}")
    return [known.index(f) for f in names]


__all__ = ["as_batch", "as_q", "finger_indices"]
