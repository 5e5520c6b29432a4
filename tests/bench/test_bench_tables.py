"""Tables 2-5 and the diversity count computed from known certificates, timings and contacts."""

from __future__ import annotations

import numpy as np
import pytest
from dexgrasp_agents.benchmark.report.constraints import distance_stats, table2, table3
from dexgrasp_agents.benchmark.report.diversity import cluster, object_frame_contacts
from dexgrasp_agents.benchmark.report.timing import table5
from dexgrasp_agents.benchmark.results import BenchmarkResult, TrialResult


def _plan(d, force, torque, certified, timings=None, contacts=None):
    return {"q": [0.0] * 22, "fingers": ["th", "ff", "mf"],
            "contacts": contacts if contacts is not None else [[None] * 3] * 3,
            "certificate": {"certified": certified, "signed_distances": d,
                            "force_ratio": force, "torque_ratio": torque},
            "metadata": {"timings": timings or {}, "repeats": {"ik": 2}}}


def _result():
    rng = np.random.default_rng(3)
    trials = []
    for i in range(8):
        d = list(rng.uniform(-0.008, -0.002, 3))
        ok, cert = bool(i % 2), i < 5
        trials.append(TrialResult("bilevel", "ramen", "novel", i, i, ok,
                                  plan=_plan(d, 10.0 * i, 1.0 * i, cert,
                                             {"cvae": 0.1 * i, "total": 1.0 + i}),
                                  plan_time=2.0 + i))
    trials.append(TrialResult("bilevel", "ramen", "novel", 0, 9, False, mode="rejected",
                              plan=_plan([-0.005] * 3, 60.0, 40.0, False)))
    return BenchmarkResult(trials)


def test_table2_distance_and_ratio_statistics():
    result = _result()
    plans = result.select("bilevel")
    d = 100 * np.array([t.plan["certificate"]["signed_distances"] for t in plans]).ravel()
    med, lo, hi, violation = distance_stats(plans)
    assert (med, lo, hi) == pytest.approx((np.median(d), d.min(), d.max()))
    assert violation == pytest.approx(max(0.0, -0.68 - d.min(), d.max() + 0.32))
    row = table2(result).rows[0]
    assert row[1:3] == [8, "5/8"]
    ratios = 10.0 * np.arange(8)
    assert row[7] == f"{np.median(ratios):.2f} ({np.percentile(ratios, 25):.2f}, {np.percentile(ratios, 75):.2f})"
    assert table2(result).rows[1][0].startswith("Ours (paper")


def test_table3_splits_by_certificate_outcome_and_mode():
    rows = {r[0]: r for r in table3(_result()).rows}
    plan, rej = rows["bilevel (sim)"], rows["bilevel rejected, executed (sim)"]
    # certified: trials 0-4 (successes 1, 3), not certified 5-7 (success 5, 7)
    assert plan[1:4] == ["4 of 8", "2/5", "2/3"]
    assert plan[4] == "40.00 (25.00, 55.00)"  # successful force ratios 10, 30, 50, 70
    assert rej[1:4] == ["1 of 1", "-", "0/1"] and rej[6] == "60.00 (60.00, 60.00)"
    assert rows["BO rejected (paper)"][1] == "12 of 12"


def test_table3_splits_rejected_plans_by_the_stage_that_rejected_them():
    """``metadata["refined"]`` False: the refinement rejected the plan (the paper's "BO
    rejected" row); True: the certificate rejected a refined plan."""
    trials = []
    for i, (refined, ok) in enumerate([(False, False), (False, False), (False, True),
                                       (True, True)]):
        plan = _plan([-0.005] * 3, 60.0, 40.0, False)
        plan["metadata"]["refined"] = refined
        trials.append(TrialResult("bilevel", "ramen", "novel", i, i, ok, mode="rejected", plan=plan))
    rows = {r[0]: r for r in table3(BenchmarkResult(trials)).rows}
    by_refinement = rows["bilevel rejected by the refinement, executed (sim)"]
    by_certificate = rows["bilevel rejected by the certificate, executed (sim)"]
    assert by_refinement[1:4] == ["2 of 3", "-", "1/3"]
    assert by_certificate[1:4] == ["0 of 1", "-", "1/1"]
    labels = [r[0] for r in table3(BenchmarkResult(trials)).rows]
    assert labels.index("bilevel rejected by the refinement, executed (sim)") < labels.index(
        "bilevel rejected by the certificate, executed (sim)")


def test_table5_reads_the_planner_timings():
    t = table5(_result())
    assert t.header[2:] == ["cvae time (s)", "ik time (s)", "ik repeats", "total time (s)",
                            "plan() wall time (s, measured)"]
    novel = t.rows[0]
    assert novel[:2] == ["bilevel (sim)", "novel"]
    assert novel[2] == "0.35 (0.18, 0.53)" and novel[3] == "-" and novel[4] == "2.0 (2.0, 2.0)"
    assert novel[5] == "4.50 (2.75, 6.25)" and novel[6] == "5.500 (3.750, 7.250)"
    paper = [r for r in t.rows if r[0].startswith("Ours (paper") and r[1] == "overall"][0]
    assert paper[2:] == ["0.95 (0.93, 0.97)", "9.81 (2.16, 20.07)", "2.0 (1.0, 4.0)",
                         "14.40 (5.67, 34.71)", "-"]


def test_table5_shows_when_the_first_plan_certified():
    result = _result()
    for i, t in enumerate(result.trials):
        t.plan["metadata"].update(first_certified_seconds=0.5 * i, first_certified_latents=i)
    t = table5(result)
    assert t.header[-3:] == ["first certified plan (s)", "first certified latents",
                             "plan() wall time (s, measured)"]
    novel = t.rows[0]
    assert novel[-3] == "1.75 (0.88, 2.62)" and novel[-2] == "3.5 (1.8, 5.2)"
    paper = [r for r in t.rows if r[0].startswith("Ours (paper")][0]
    assert paper[-3:] == ["-", "-", "-"] and len(paper) == len(t.header)


def test_clusters_are_complete_linkage_at_2cm():
    base = np.array([[0.0, 0.03, 0.0], [0.02, -0.03, 0.0], [-0.02, -0.03, 0.0]])
    shift = np.array([0.0, 0.0, 1.0])
    grasps = [base, base + 0.015 * shift, base + 0.03 * shift, base + 0.045 * shift, base[[0, 2, 1]]]
    labels = cluster(grasps)
    # chained 1.5 cm steps: complete linkage keeps every pair within 2 cm of each other
    assert len(set(labels)) == 3 and labels[0] == labels[1] and labels[2] == labels[3]
    assert labels[4] not in labels[:4]  # index and middle swapped: another grasp
    assert list(cluster([base])) == [0] and cluster([]).size == 0


def test_contacts_in_the_object_frame():
    yaw = 0.7
    quat = [np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]
    local = np.array([[0.01, 0.02, 0.03], [0.0, -0.02, 0.0], [0.02, 0.0, 0.01]])
    rot = np.array([[np.cos(yaw), -np.sin(yaw), 0], [np.sin(yaw), np.cos(yaw), 0], [0, 0, 1]])
    pos = np.array([0.1, -0.2, 0.05])
    world = local @ rot.T + pos
    t = TrialResult("p", "sugar_box", "seen", 0, 0, True,
                    info={"initial_object_pose": [*pos, *quat]},
                    plan={"q": [0.0] * 22, "fingers": ["ff", "th", "mf"],
                          "contacts": world[[1, 0, 2]].tolist()})
    assert object_frame_contacts(t) == pytest.approx(local)
