"""The transcribed paper numbers are consistent with themselves and with our catalog."""

from __future__ import annotations

import pytest
from dexgrasp_agents.benchmark.paper_data import (PAPER_OBJECTS, PAPER_PER_OBJECT, PAPER_PERCENT,
                                                  PAPER_TABLE3, PAPER_TABLE4_DISTANCE,
                                                  PAPER_TABLE2, PAPER_TIMING, PAPER_TOTALS)

from dexgrasp_env.objects import list_objects


def test_per_object_counts_sum_to_the_printed_totals():
    for method, totals in PAPER_TOTALS.items():
        per = PAPER_PER_OBJECT[method]
        for key, (ok, n) in totals.items():
            objs = [o for objs in PAPER_OBJECTS.values() for o in objs] if key == "overall" \
                else PAPER_OBJECTS[key]
            cells = [per[o] for o in objs if o in per]
            assert (sum(c[0] for c in cells), sum(c[1] for c in cells)) == (ok, n), (method, key)
            assert round(100 * ok / n, 1) == pytest.approx(PAPER_PERCENT[method][key]), (method, key)
    assert PAPER_TOTALS["bilevel"]["overall"] == (104, 120)  # 86.7 %
    assert PAPER_TOTALS["bilevel"]["novel"] == (64, 78)  # 82.1 %
    assert PAPER_TOTALS["hardcoded"]["overall"] == (32, 60)  # 53.3 %


def test_objects_are_our_catalog_sets_and_trial_counts_the_papers():
    for cat, objs in PAPER_OBJECTS.items():
        assert sorted(objs) == sorted(list_objects(cat)), cat
    assert {n for m in ("bilevel", "cvae_only", "cvae_kinematics") for _, n in
            PAPER_PER_OBJECT[m].values()} == {6}
    assert {n for _, n in PAPER_PER_OBJECT["hardcoded"].values()} == {3}
    assert len(PAPER_PER_OBJECT["bilevel"]) == len(PAPER_PER_OBJECT["hardcoded"]) == 20
    assert set(PAPER_PER_OBJECT["cvae_only"]) == set(PAPER_OBJECTS["seen"])


def test_spreads_are_ordered_and_table4_overall_is_table2():
    spreads = [v for s in PAPER_TIMING.values() for v in s.values()]
    spreads += [r for e in PAPER_TABLE3.values() for r in (*(e["successful"] or ()), *e["failed_ratios"])]
    for med, lo, hi in spreads:
        assert lo <= med <= hi
    for med, lo, hi, violation in PAPER_TABLE4_DISTANCE.values():
        assert lo <= med <= hi and violation == pytest.approx(max(0.0, hi - (-0.32), -0.68 - lo))
    assert PAPER_TABLE4_DISTANCE["overall"] == PAPER_TABLE2["bilevel"]["distance"]
