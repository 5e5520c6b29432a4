"""Deterministic random streams per task: the same (seed, object, pose) gives the same numbers.

Every task seeds its own generator from the run seed and its identity, never from a worker id or
the order in which tasks ran, so the records do not depend on the number of workers.
"""

from __future__ import annotations

import zlib

import numpy as np


def stream_seed(seed: int, *parts: str | int) -> np.random.SeedSequence:
    """A ``SeedSequence`` for the named stream, e.g. ``stream_seed(0, "sugar_box", 2, "ik")``."""
    words = [int(seed) & 0xFFFFFFFF]
    for part in parts:
        if isinstance(part, str):
            words.append(zlib.crc32(part.encode("utf-8")))
        else:
            words.append(int(part) & 0xFFFFFFFF)
    return np.random.SeedSequence(words)


def stream_rng(seed: int, *parts: str | int) -> np.random.Generator:
    """A ``numpy`` generator for the named stream (see :func:`stream_seed`)."""
    return np.random.default_rng(stream_seed(seed, *parts))


def stream_int(seed: int, *parts: str | int) -> int:
    """A 31-bit integer seed for APIs that take ``seed=int`` (e.g. drop simulation)."""
    return int(stream_seed(seed, *parts).generate_state(1)[0] & 0x7FFFFFFF)


__all__ = ["stream_int", "stream_rng", "stream_seed"]
