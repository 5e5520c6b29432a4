"""Why a trial failed, read from its recorded terms (no threshold of ours decides an outcome).

The cause of a failed trial is the first that applies of: a crash (an unexpected exception in
planning or execution), the planning error (for a planner
that raised :class:`~dexgrasp_env.errors.InfeasibleError` with its rejection counts, the reason
that rejected the most candidates), the execution
error, a divergence, an approach collision (``info["approach_collision"]``), joints clipped at
their limits, the fingers that lost contact (``finger_contact``), the object left behind
(``lift_height`` below half the wrist's rise: it slipped out or was never held), or, for the
six-direction and tabletop protocols, the push directions or the rotation that failed.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

from dexgrasp_agents.benchmark.results import TrialResult


def failure_cause(t: TrialResult) -> str | None:
    """A short cause for a failed trial (None for a success)."""
    if t.success:
        return None
    info = t.info or {}
    if t.error:
        stage, _, rest = t.error.partition(": ")
        kind = rest.split(":", 1)[0]
        if t.crashed:
            return f"crashed in {stage} ({kind.replace(' (unexpected)', '')})"
        top = _top_rejection(info.get("plan_rejections") or {})
        if stage == "plan" and top:
            return f"plan failed ({kind}; most rejected by {top})"
        return f"{stage} failed ({kind})" if stage in ("plan", "execute") else t.error
    if info.get("approach_collision"):
        return "approach collision"
    if info.get("clipped_joints"):
        return "joints clipped (" + ", ".join(map(str, info["clipped_joints"][:3])) + ")"
    lost = [f for f, ok in (info.get("finger_contact") or {}).items() if not ok]
    directions = info.get("directions") or {}
    bad_dirs = [d for d, v in directions.items() if isinstance(v, dict) and not v.get("success")]
    if bad_dirs:
        return "failed pushes " + ",".join(bad_dirs)
    if lost:
        return "lost contact " + ",".join(lost)
    rise, wrist = info.get("lift_height"), info.get("wrist_rise")
    if rise is not None and wrist and rise < 0.5 * wrist:
        return "object left behind"
    return "other (see trial info)"


def _top_rejection(rejections: dict[str, int]) -> str | None:
    """The reason that rejected the most candidates, ``"certificate:load"`` read as the
    certificate's ``load`` check; bookkeeping counts (``not_refined``: seeds never refined) and
    the certificate's summary count (``certificate``: its checks are listed separately) are
    skipped."""
    named = {k: v for k, v in rejections.items()
             if v > 0 and k not in ("not_refined", "certificate")}
    if not named:
        return None
    reason, n = max(sorted(named.items()), key=lambda kv: kv[1])
    check = reason.split(":")[-1] if reason.startswith(("certificate:", "load_repair:")) else reason
    where = "certificate " if "certificate" in reason else ""
    return f"{where}{check} ({n})"


def main_cause(trials: Sequence[TrialResult]) -> str:
    """The most frequent cause among the failed trials, with its count (``"-"``: none failed)."""
    causes = Counter(c for c in map(failure_cause, trials) if c)
    if not causes:
        return "-"
    cause, n = causes.most_common(1)[0]
    return f"{cause} ({n}/{sum(causes.values())} failures)"


__all__ = ["failure_cause", "main_cause"]
