"""Which trials a run holds, and the seeds of each, independent of workers and run order.

A trial is ``(planner, object, mode, index)``; ``mode`` is ``"plan"`` (the planner's normal
output, counted in the success tables) or ``"rejected"`` (a plan the planner's refinement
rejected, executed anyway for Table 3). Seeds come from :func:`dexgrasp_dataset.seeding.stream_seed`
(crc32 of the names): the object's placement from ``(seed, object, mode, index)`` only, so every
planner meets the same placements, and the planner's generator from
``(seed, planner, object, mode, index)``.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from dexgrasp_dataset.seeding import stream_int, stream_seed
from dexgrasp_env.errors import InvalidArgumentError

MODES = ("plan", "rejected")
CVAE_PLANNERS = ("cvae_only", "cvae_kinematics", "bilevel", "bilevel_unrefined")
"""The planners the group name ``cvae`` stands for in ``--trials`` (the paper ran 6 trials per
object for them and 3 for the hardcoded baseline)."""


@dataclass(frozen=True, order=True)
class TrialKey:
    """One trial: planner label, object name, mode (:data:`MODES`) and index within them."""

    planner: str
    object: str
    mode: str
    index: int

    def env_seed(self, seed: int) -> int:
        """The env reset seed (placement yaw/offset, camera noise): the same for every planner."""
        return stream_int(seed, "placement", self.object, self.mode, self.index)

    def planner_rng(self, seed: int) -> np.random.Generator:
        """The generator handed to ``planner.plan``."""
        return np.random.default_rng(stream_seed(seed, "planner", self.planner, self.object,
                                                 self.mode, self.index))

    def file_name(self) -> str:
        """``<mode>-<index:03d>.json`` (inside ``trials/<planner>/<object>/``)."""
        return f"{self.mode}-{self.index:03d}.json"


def parse_trials(spec: str | int, planners: Sequence[str]) -> dict[str, int]:
    """Trials per object for each planner from ``--trials``.

    ``spec`` is a count (``6``) or comma-separated ``name=count`` entries, where ``name`` is a
    planner, ``cvae`` (:data:`CVAE_PLANNERS`) or ``*``; a bare count is the default for planners
    no entry names (``"6,hardcoded=3"``). A planner entry wins over ``cvae``, which wins over the
    default.

    Raises:
        InvalidArgumentError: a count that is not an integer >= 1, a name that is no planner of
            the run, or a planner left without a count.
    """
    if isinstance(spec, int):
        spec = str(spec)
    exact: dict[str, int] = {}
    group: dict[str, int] = {}
    for item in (s.strip() for s in str(spec).split(",") if s.strip()):
        name, sep, count = item.rpartition("=") if "=" in item else ("*", "=", item)
        name = name.strip()
        n = _count(count.strip(), item)
        if name in ("*", "cvae"):
            group[name] = n
        elif name in planners:
            exact[name] = n
        else:
            raise InvalidArgumentError(
                f"--trials entry {item!r} names {name!r}, which is no planner of this run; valid "
                f"names: {', '.join([*planners, 'cvae', '*'])}")
    out = {}
    for p in planners:
        n = exact.get(p, group.get("cvae") if p in CVAE_PLANNERS else None)
        n = group.get("*") if n is None else n
        if n is None:
            raise InvalidArgumentError(
                f"--trials {spec!r} gives no count for planner {p!r}; add '{p}=N' or a default "
                "count (e.g. '6,hardcoded=3')")
        out[p] = n
    return out


def _count(text: str, item: str) -> int:
    if not re.fullmatch(r"\d+", text) or int(text) < 1:
        raise InvalidArgumentError(
            f"--trials entry {item!r}: the count must be an integer >= 1, got {text!r}; expected "
            "'6' or 'cvae=6,hardcoded=3'")
    return int(text)


def trial_keys(planners: Sequence[str], objects: Sequence[str], trials: dict[str, int],
               rejected: dict[str, int] | None = None) -> list[TrialKey]:
    """Every trial of a run in a fixed order (object-major, then planner, mode, index)."""
    rejected = rejected or {}
    return [TrialKey(p, o, mode, i)
            for o in objects for p in planners
            for mode, n in (("plan", trials[p]), ("rejected", rejected.get(p, 0)))
            for i in range(n)]


__all__ = ["CVAE_PLANNERS", "MODES", "TrialKey", "parse_trials", "trial_keys"]
