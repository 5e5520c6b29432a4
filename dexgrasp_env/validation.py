"""Argument validation shared by every public entry point: the one home of the generic checks.

Every check raises :class:`dexgrasp_env.errors.InvalidArgumentError` naming the argument, the bad
value (or shape) and what was expected. Checks run once at the public entry points (or at
construction), never inside compiled or per-step loops. Domain checks built on these live next to
their domain (friction and normals in :mod:`dexgrasp_env.grasp.validate`, batched tensors and
finger names in :mod:`dexgrasp_env.kinematics.checks`).
"""

from __future__ import annotations

import numpy as np

from dexgrasp_env.errors import InvalidArgumentError


def check_positive(name: str, value: object, *, allow_zero: bool = False,
                   integer: bool = False) -> float:
    """``value`` as a float, checked finite and > 0 (>= 0 with ``allow_zero``; a whole number
    with ``integer``)."""
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        number = float("nan")
    ok = bool(np.isfinite(number)) and (number >= 0.0 if allow_zero else number > 0.0)
    if integer:
        ok = ok and number.is_integer() and not isinstance(value, bool)
    if not ok:
        bound = ">= 0" if allow_zero else "> 0"
        kind = "an integer" if integer else "finite and"
        raise InvalidArgumentError(f"{name} must be {kind} {bound}, got {value!r}")
    return number


def check_optional_positive(name: str, value: object | None) -> float | None:
    """``None``, or ``value`` checked as by :func:`check_positive`."""
    return None if value is None else check_positive(name, value)


def as_array(name: str, x: object, tail: tuple[int, ...], lead: int | None = None) -> np.ndarray:
    """``x`` as a finite float64 array whose trailing dims are ``tail``; ``lead`` fixes the
    number of leading dims."""
    a = np.asarray(x, dtype=np.float64)
    ok = a.ndim >= len(tail) and a.shape[a.ndim - len(tail):] == tail
    if ok and lead is not None:
        ok = a.ndim == lead + len(tail)
    if not ok:
        want = ("(" + ", ".join(["B"] * (lead or 0) + [str(t) for t in tail]) + ")") if lead \
            else f"(..., {', '.join(map(str, tail))})"
        raise InvalidArgumentError(f"{name} must have shape {want}, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        bad = np.argwhere(~np.isfinite(a))[0]
        raise InvalidArgumentError(
            f"{name} must be finite, got {a[tuple(bad)]!r} (NaN/inf) at index {tuple(bad.tolist())}"
        )
    return a


__all__ = ["as_array", "check_optional_positive", "check_positive"]
