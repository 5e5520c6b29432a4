"""Where the hand waits while an object settles: parked high above the table, open."""

from __future__ import annotations

import numpy as np

from dexgrasp_env.hand.layout import FINGER_SLICES, OPEN_FINGERS, WRIST_POS

PARK_WRIST = np.array([0.0, 0.0, 0.6])
"""Wrist position (m, world) of the parked hand: 0.6 m above the table centre, top-down, open."""


def park_q(limits: np.ndarray) -> np.ndarray:
    """(22,) parked hand configuration, clipped into ``limits`` (22, 2)."""
    q = np.zeros(len(limits))
    q[WRIST_POS] = PARK_WRIST
    q[FINGER_SLICES["ff"].start :] = OPEN_FINGERS
    return np.clip(q, limits[:, 0], limits[:, 1])


__all__ = ["PARK_WRIST", "park_q"]
