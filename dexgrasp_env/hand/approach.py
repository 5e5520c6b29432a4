"""The approach of a grasp, as hand configurations: its pre-grasp and the path to the grasp.

The executor and the certificate share these functions, so the path a certificate checks is the
path the executor drives. A grasp at ``q`` (22,) is approached in two straight segments of joint
space (the executor ramps its servo targets linearly along them):

1. **approach**: the wrist (its 3 positions and 3 angles) moves from the pre-grasp's to ``q``'s
   while the fingers hold the pre-grasp's pre-shape;
2. **close**: the wrist holds ``q``'s, the fingers move from the pre-shape to ``q``'s.

A pre-grasp backs the wrist off by ``backoff`` m against an approach direction (the hand moves
along ``+direction`` into the grasp) and opens the fingers by the fraction ``preshape`` of the way
from ``q`` to the hand's open pose :attr:`~dexgrasp_env.hand.HandSpec.open_fingers` (1 = fully
open, 0 = already closed).
"""

from __future__ import annotations

import numpy as np

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.hand.pose import palm_rotation_from_q
from dexgrasp_env.hand.catalog import resolve_hand
from dexgrasp_env.hand.spec import N_WRIST, HandSpec


def palm_normal(q: np.ndarray) -> np.ndarray:
    """(3,) the palm's grasping-side normal in the world (the palm frame's +x) at ``q`` (22,)."""
    return palm_rotation_from_q(q)[:, 0]


def pregrasp_configuration(q: np.ndarray, backoff: float, preshape: float = 1.0,
                           direction: np.ndarray | None = None,
                           hand: str | HandSpec | None = None) -> np.ndarray:
    """(nq,) pre-grasp of the grasp ``q`` (nq,) of ``hand`` (None: the default hand).

    Args:
        q: the grasp configuration (m, rad).
        backoff: distance (m) the wrist starts away from ``q``'s, against ``direction``.
        preshape: fraction in [0, 1] of the way from ``q``'s fingers to the open hand.
        direction: (3,) approach direction in the world (normalised here); None = the palm
            normal at ``q`` (the hand moves palm-first into the grasp).
        hand: whose open pose the fingers open towards.

    Raises:
        InvalidArgumentError: a bad shape, a negative backoff, preshape outside [0, 1], or a
            zero direction.
    """
    spec = resolve_hand(hand)
    q = np.asarray(q, float)
    if q.shape != (spec.nq,) or not np.all(np.isfinite(q)):
        raise InvalidArgumentError(f"q must be a finite ({spec.nq},) array, got shape {q.shape}")
    if not (np.isfinite(backoff) and backoff >= 0):
        raise InvalidArgumentError(f"backoff must be finite and >= 0 m, got {backoff!r}")
    if not 0.0 <= preshape <= 1.0:
        raise InvalidArgumentError(f"preshape must be in [0, 1], got {preshape!r}")
    d = palm_normal(q) if direction is None else np.asarray(direction, float).reshape(3)
    norm = float(np.linalg.norm(d))
    if not np.isfinite(norm) or norm < 1e-9:
        raise InvalidArgumentError(f"direction must be a non-zero finite (3,) vector, got {d.tolist()}")
    pre = q.copy()
    pre[0:3] -= backoff * d / norm
    opened = spec.open_q_fingers()
    fingers = q[N_WRIST:]
    pre[N_WRIST:] = opened if preshape == 1.0 else fingers + preshape * (opened - fingers)
    return pre


def approach_path(pregrasp: np.ndarray, q: np.ndarray, n_approach: int = 20,
                  n_close: int = 20) -> np.ndarray:
    """(n_approach + n_close + 1, nq) configurations from ``pregrasp`` to ``q`` along the two
    segments of the module docstring, both end points included (row 0 is the pre-grasp, the
    last row ``q``)."""
    pre, q = np.asarray(pregrasp, float), np.asarray(q, float)
    mid = pre.copy()
    mid[:N_WRIST] = q[:N_WRIST]
    s1 = np.linspace(0.0, 1.0, int(n_approach) + 1)[:, None]
    s2 = np.linspace(0.0, 1.0, int(n_close) + 1)[1:, None]
    return np.concatenate([pre + s1 * (mid - pre), mid + s2 * (q - mid)])


__all__ = ["approach_path", "palm_normal", "pregrasp_configuration"]
