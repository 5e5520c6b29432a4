"""Small statistics and table helpers shared by the report's tables."""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

Spread = tuple[float, float, float]
"""(median, 25th percentile, 75th percentile)."""


def finite(values: Iterable[object]) -> np.ndarray:
    """The finite numbers among ``values`` (None and NaN dropped), as a float array."""
    out = [float(v) for v in values if v is not None and np.isfinite(float(v))]
    return np.asarray(out, float)


def spread(values: Iterable[object]) -> Spread | None:
    """(median, p25, p75) of the finite values, or None when there are none."""
    v = finite(values)
    if not v.size:
        return None
    p25, med, p75 = np.percentile(v, [25, 50, 75])
    return float(med), float(p25), float(p75)


def fmt_spread(s: Sequence[float | None] | None, digits: int = 2) -> str:
    """``"m (p25, p75)"`` as the paper prints it; ``"-"`` for None; a missing median is left out."""
    if s is None:
        return "-"
    med, lo, hi = s
    head = "" if med is None else f"{med:.{digits}f} "
    return f"{head}({lo:.{digits}f}, {hi:.{digits}f})"


def fmt_num(x: float | None, digits: int = 2) -> str:
    """A number with ``digits`` decimals, ``"-"`` for None / NaN."""
    return "-" if x is None or not np.isfinite(x) else f"{x:.{digits}f}"


def frac(ok: int, n: int) -> str:
    """``"k/n"``; ``"-"`` without trials."""
    return f"{ok}/{n}" if n else "-"


def pct(ok: int, n: int) -> str:
    """Percent with one decimal; ``"-"`` without trials."""
    return f"{100.0 * ok / n:.1f}%" if n else "-"


__all__ = ["Spread", "finite", "fmt_num", "fmt_spread", "frac", "pct", "spread"]
