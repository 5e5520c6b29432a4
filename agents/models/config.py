"""``CVAEConfig``: every architecture number of the fingertip-placement CVAE (frozen, stored in
checkpoints; a checkpoint loads only into the same config)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields
from typing import Any

from dexgrasp_env.errors import InvalidArgumentError, unknown_name


@dataclass(frozen=True)
class CVAEConfig:
    """Architecture of :class:`~dexgrasp_agents.models.cvae.FingertipCVAE` (lengths in metres).

    Attributes:
        num_points: clouds are resampled to this many points by farthest-point sampling.
        latent_dim: size d of z.
        alpha: weight of the KL term (the L1 reconstruction term is in metres, summed over the
            9 coordinates of a placement, so alpha trades nats against metres).
        centres: FPS centres of the two local set-abstraction levels.
        radii: ball-query radii (m) of the two local levels.
        neighbours: neighbours per centre of the two local levels.
        sa_widths: shared-MLP widths of the two local levels.
        global_widths: shared-MLP widths of the global level (the last is the cloud feature).
        head_widths: hidden widths of the encoder and decoder heads (z joins the cloud feature
            here: late fusion, so many samples share one cloud encoding).
        canonical_yaw: rotate the centred cloud about z onto its principal horizontal axis.
    """

    num_points: int = 128
    latent_dim: int = 4
    alpha: float = 1e-3
    centres: tuple[int, int] = (64, 16)
    radii: tuple[float, float] = (0.04, 0.08)
    neighbours: tuple[int, int] = (16, 16)
    sa_widths: tuple[tuple[int, ...], tuple[int, ...]] = ((32, 32, 64), (64, 64, 128))
    global_widths: tuple[int, ...] = (128, 256)
    head_widths: tuple[int, ...] = (256, 256)
    canonical_yaw: bool = True

    def __post_init__(self) -> None:
        for name in ("num_points", "latent_dim"):
            if int(getattr(self, name)) < 1:
                raise InvalidArgumentError(f"{name} must be >= 1, got {getattr(self, name)}")
        if not self.alpha >= 0:
            raise InvalidArgumentError(f"alpha must be >= 0, got {self.alpha}")
        if self.centres[0] > self.num_points or self.centres[1] > self.centres[0]:
            raise InvalidArgumentError(
                f"centres must satisfy centres[1] <= centres[0] <= num_points, got {self.centres} "
                f"with num_points={self.num_points}")
        if min(self.radii) <= 0:
            raise InvalidArgumentError(f"radii must be > 0 m, got {self.radii}")

    def to_dict(self) -> dict[str, Any]:
        """Plain Python values (lists for tuples), as stored in checkpoints."""
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> CVAEConfig:
        """Inverse of :meth:`to_dict`; unknown keys raise InvalidArgumentError naming them."""
        names = {f.name for f in fields(cls)}
        extra = sorted(set(d) - names)
        if extra:
            raise InvalidArgumentError(f"unknown CVAEConfig fields {extra}; valid: {sorted(names)}")
        return cls(**{k: _tuples(v) for k, v in d.items()})

    def differences(self, other: CVAEConfig) -> list[str]:
        """``'field: self_value != other_value'`` for every field that differs."""
        a, b = self.to_dict(), other.to_dict()
        return [f"{k}: {a[k]!r} != {b[k]!r}" for k in a if a[k] != b[k]]


def _tuples(v: Any) -> Any:
    return tuple(_tuples(x) for x in v) if isinstance(v, (list, tuple)) else v


PRESETS: dict[str, dict[str, Any]] = {
    # the design probe's "small, 64 centres x 16 neighbours"
    "small": {},
    # half widths
    "tiny": {"sa_widths": ((16, 16, 32), (32, 32, 64)), "global_widths": (64, 128),
             "head_widths": (128, 128)},
    # for tests: a few thousand parameters
    "test": {"num_points": 32, "centres": (16, 4), "neighbours": (8, 8),
             "sa_widths": ((8, 16), (16, 32)), "global_widths": (32, 64), "head_widths": (64,)},
}


def preset(name: str, **overrides: Any) -> CVAEConfig:
    """A named architecture ('small', 'tiny', 'test') with field overrides."""
    if name not in PRESETS:
        raise unknown_name("CVAE preset", name, PRESETS)
    return CVAEConfig(**{**PRESETS[name], **overrides})


__all__ = ["PRESETS", "CVAEConfig", "preset"]
