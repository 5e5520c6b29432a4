"""What the certificate promised and what happened: the certified plans of each planner.

Per planner (trials whose plan carries a certificate that holds): how many lifted, how many
ended with all three planned fingers on the object, the certified capacity (kg) against the
object's true mass, the largest distance of a plan's contacts from the true surface (the
simulator knows it: ``info["contact_true_distance"]``, m, negative inside), and whether the
planner knew the mass (``--object-mass``).
"""

from __future__ import annotations

import numpy as np

from dexgrasp_agents.benchmark.report.stats import frac
from dexgrasp_agents.benchmark.report.table import Table
from dexgrasp_agents.benchmark.results import BenchmarkResult


def _certified(trial) -> bool:
    return bool(trial.plan) and bool(trial.certificate.get("certified"))


def _median(values: list[float], scale: float = 1.0, digits: int = 2) -> str:
    v = np.asarray([x for x in values if x is not None and np.isfinite(x)], float)
    return f"{np.median(v) * scale:.{digits}f}" if len(v) else "-"


def _largest(values) -> float:
    """The largest finite value (NaN when none: Python's ``max`` would depend on NaN's place)."""
    v = np.asarray([x for x in (values or []) if x is not None], float)
    v = v[np.isfinite(v)]
    return float(v.max()) if len(v) else float("nan")


def _fingers(trial) -> int:
    return sum(bool(v) for v in (trial.info or {}).get("finger_contact", {}).values())


def certified_table(result: BenchmarkResult) -> Table:
    """One row per planner with certified plans (module docstring)."""
    header = ["Planner", "Certified plans", "Lifted", "Three fingers after the lift",
              "Capacity (kg), median", "Capacity >= true mass", "Contact to true surface (mm), "
              "median of each plan's largest", "Largest (mm)"]
    rows = []
    for p in result.planners():
        trials = [t for t in result.select(p) if t.mode == "plan" and _certified(t)]
        if not trials:
            continue
        caps = [t.certificate.get("capacity_kg") for t in trials]
        masses = [(t.info or {}).get("true_mass") for t in trials]
        enough = [c is not None and m is not None and c >= m for c, m in zip(caps, masses)]
        far = [_largest((t.info or {}).get("contact_true_distance")) for t in trials]
        rows.append([p, len(trials), frac(sum(t.success for t in trials), len(trials)),
                     frac(sum(_fingers(t) == 3 for t in trials), len(trials)), _median(caps),
                     frac(sum(enough), len(trials)), _median(far, 1000.0, 1),
                     _median([_largest(far)], 1000.0, 1)])
    mass = result.settings.get("object_mass", "assumed")
    note = ("Certified: every check of the plan's certificate held on the planner's model; "
            f"object mass {mass} ('assumed': none stated, the planner certifies the payload it "
            "found; 'known': the observation stated the simulator's mass). Contact distances are "
            "signed (negative inside the object); a contact far outside it rests on model surface "
            "the object does not have.")
    return Table("certified", "Certified plans: what the certificate promised and what happened",
                 header, rows, note)


__all__ = ["certified_table"]
