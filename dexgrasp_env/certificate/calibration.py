"""Measuring a certificate against the simulator: confusion counts, precision bounds, thresholds.

A certificate predicts an outcome (a grasp lifts, or survives the six pushes); the simulator's
outcome is the truth. The certificate's margins are chosen as the lowest threshold whose
precision is still high with confidence: the Wilson score lower bound of the precision at 95%
confidence (``z`` = 1.96) must reach ``min_precision``, so a threshold that rests on a handful of
positives is never chosen (all of 20 certified grasps lifting bounds the precision at 0.84 only).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from dexgrasp_env.errors import InvalidArgumentError

Z95 = 1.959963984540054
"""The two-sided 95% normal quantile."""


def wilson_lower(successes: int, trials: int, z: float = Z95) -> float:
    """Wilson score lower bound of a binomial proportion (``successes`` of ``trials``); 0 for
    no trials."""
    if trials < 0 or not 0 <= successes <= trials:
        raise InvalidArgumentError(f"need 0 <= successes <= trials, got {successes} of {trials}")
    if trials == 0:
        return 0.0
    p, n, z2 = successes / trials, float(trials), z * z
    centre = p + z2 / (2 * n)
    spread = z * np.sqrt(p * (1 - p) / n + z2 / (4 * n * n))
    return float((centre - spread) / (1 + z2 / n))


@dataclass(frozen=True)
class Confusion:
    """Counts of predicted (certified) against actual (held in the simulator)."""

    tp: int
    fp: int
    fn: int
    tn: int

    @classmethod
    def of(cls, predicted: np.ndarray, actual: np.ndarray) -> Confusion:
        """The counts of boolean arrays ``predicted`` and ``actual`` (same shape)."""
        p, a = np.asarray(predicted, bool), np.asarray(actual, bool)
        if p.shape != a.shape:
            raise InvalidArgumentError(f"predicted {p.shape} and actual {a.shape} differ in shape")
        return cls(int((p & a).sum()), int((p & ~a).sum()), int((~p & a).sum()), int((~p & ~a).sum()))

    @property
    def precision(self) -> float:
        """Of the predicted positives, the fraction that held (NaN without any)."""
        return self.tp / (self.tp + self.fp) if self.tp + self.fp else float("nan")

    @property
    def recall(self) -> float:
        """Of what held, the fraction predicted (NaN when nothing held)."""
        return self.tp / (self.tp + self.fn) if self.tp + self.fn else float("nan")

    @property
    def precision_lower(self) -> float:
        """The precision's Wilson lower bound at 95% confidence."""
        return wilson_lower(self.tp, self.tp + self.fp)


def lowest_threshold(scores: np.ndarray, actual: np.ndarray, thresholds: Sequence[float],
                     min_precision: float = 0.95) -> float | None:
    """The lowest of ``thresholds`` whose rule ``score >= threshold`` has a precision lower bound
    (:attr:`Confusion.precision_lower`) of at least ``min_precision`` against ``actual``; None
    when none has (NaN scores never pass)."""
    s = np.asarray(scores, float)
    for t in sorted(float(x) for x in thresholds):
        with np.errstate(invalid="ignore"):
            predicted = s >= t
        if Confusion.of(predicted, actual).precision_lower >= min_precision:
            return t
    return None


__all__ = ["Confusion", "Z95", "lowest_threshold", "wilson_lower"]
