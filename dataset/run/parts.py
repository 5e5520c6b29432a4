"""A pose task cut into parts, so that every worker stays busy until the run ends.

With ``GenerateConfig.parts_per_pose`` P > 1 each (object, rest pose) becomes P tasks. Part j
takes the chunks ``j, j + P, j + 2P, ...`` of the pose's seeded candidate order (chunks of
``reach_chunk`` assignments, the reach order's own), and its share of the pose's cap and IK
budgets (:func:`share`: the counts differ by at most one between parts). The parent merges the
P results, in part order, into the pose's one shard (:func:`merge_parts`). The records depend on
P, never on the worker count or on which worker ran which part.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, replace
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Limits:
    """One part's stopping rules: records ``cap``, IK attempt ``budget`` and ``hopeless``
    attempts without a kept record (each None: no limit)."""

    cap: int | None
    budget: int | None
    hopeless: int | None


def share(total: int | None, part: int, parts: int) -> int | None:
    """Part ``part``'s share of ``total`` (None stays None): ``total // parts``, plus one for the
    first ``total % parts`` parts, so the shares add up to ``total``."""
    if total is None:
        return None
    return total // parts + int(part < total % parts)


def part_limits(cap: int | None, budget: int | None, hopeless: int | None, part: int,
                parts: int) -> Limits:
    """The :class:`Limits` of one part of a pose task."""
    return Limits(share(cap, part, parts), share(budget, part, parts), share(hopeless, part, parts))


def part_candidates(asg: np.ndarray, chunk: int, part: int, parts: int) -> np.ndarray:
    """The candidates (K, 3) of part ``part``: chunks ``part, part + parts, ...`` of ``asg``
    (chunks of ``chunk`` rows), in order."""
    if parts == 1:
        return asg
    starts = range(part * chunk, len(asg), parts * chunk)
    pieces = [asg[s:s + chunk] for s in starts]
    return np.concatenate(pieces) if pieces else asg[:0]


_SHARED = ("object", "rest_pose", "rest_pose_index", "point_cloud")


def merge_parts(results: list[Any]) -> Any:
    """The pose's :class:`~dexgrasp_dataset.run.task.PoseResult` from those of its parts (sorted
    by ``part``): rows concatenated in part order,
    counts and stage times summed; ``stopped_by`` is the parts' reasons joined (one name when
    all agree). The first part's error, if any, is the pose's."""
    results = sorted(results, key=lambda r: r.part)
    first = results[0]
    failed = next((r for r in results if r.error is not None or r.columns is None), None)
    if failed is not None:
        return replace(first, columns=None, error=failed.error or "no records returned", part=0)
    cols = [r.columns for r in results]
    merged = {k: first.columns[k] for k in _SHARED}
    for key in first.columns:
        if key not in _SHARED and key != "certificate":
            merged[key] = np.concatenate([c[key] for c in cols])
    certs = [c.get("certificate") or {} for c in cols]
    names = sorted({k for c in certs for k in c})
    merged["certificate"] = {k: _join([c[k] for c in certs if k in c]) for k in names}
    return replace(first, columns=merged, times=_sum([r.times for r in results]),
                   counts=_counts([r.counts for r in results]), part=0)


def _join(values: list) -> object:
    """One certificate column from the parts that have rows (a part without rows has none)."""
    if isinstance(values[0], list):  # ``failed``: the failed checks' names, one string per row
        return [x for v in values for x in v]
    return np.concatenate(values)


def _sum(dicts: list[dict[str, float]]) -> dict[str, float]:
    out: Counter = Counter()
    for d in dicts:
        out.update(d)
    return dict(out)


def _counts(dicts: list[dict]) -> dict:
    out: dict = {}
    for key in dicts[0]:
        values = [d.get(key) for d in dicts]
        if key == "stopped_by":
            out[key] = values[0] if len(set(values)) == 1 else "+".join(map(str, values))
        elif key == "attempts_to_first_record":
            found = [v for v in values if v is not None and v >= 0]
            out[key] = min(found) if found else -1
        elif all(isinstance(v, dict) for v in values):
            out[key] = _sum(values)
        else:
            out[key] = sum(int(v) for v in values)
    return out


__all__ = ["Limits", "merge_parts", "part_candidates", "part_limits", "share"]
