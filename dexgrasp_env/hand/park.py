"""Where the hand waits while an object settles: parked high above the table, open."""

from __future__ import annotations

import numpy as np

from dexgrasp_env.hand.catalog import resolve_hand
from dexgrasp_env.hand.spec import N_WRIST, HandSpec

PARK_WRIST = np.array([0.0, 0.0, 0.6])
"""The default parked wrist position (m, world): 0.6 m above the table centre, top-down, open
(each hand's :attr:`HandSpec.park_wrist`)."""


def park_q(limits: np.ndarray, hand: str | HandSpec | None = None) -> np.ndarray:
    """(nq,) ``hand``'s parked configuration (its ``park_wrist`` and ``park_fingers``), clipped
    into ``limits`` (nq, 2)."""
    spec = resolve_hand(hand)
    q = np.zeros(len(limits))
    q[0:3] = spec.park_wrist
    q[N_WRIST:] = spec.park_fingers
    return np.clip(q, limits[:, 0], limits[:, 1])


__all__ = ["PARK_WRIST", "park_q"]
