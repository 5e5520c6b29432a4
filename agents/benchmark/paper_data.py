"""The paper's hardware results, transcribed for printing beside ours.

Source: A. Wu, M. Guo, C. K. Liu, "Learning Diverse and Physically Feasible Dexterous Grasps with
Generative Model and Bilevel Optimization" (CoRL 2022); LaTeX source wu2022_dexgrasp_cvae_bilevel.tex: Table 1
(``tab:grasp_statistics``), Table 2 (``tab:constr_stats``), Table 3
(``tab:dynamic_feasibility_success``) and the supplement's ``tab:seen_obj``,
``tab:familiar_obj``, ``tab:novel_obj``, ``tab:kinematic_stats`` (Table 4 here),
``tab:dynamic_stats`` and ``tab:timing`` (Table 5 here). Each number was transcribed from the
.tex and checked a second time against it; the per-object counts sum to the paper's per-set and
overall totals (tests/bench/test_bench_paper.py). Hardware trials: 6 per object for the CVAE
methods, 3 for the hardcoded baseline; the ablations ran on the seen objects only. Methods are
keyed by our planner names (Ours = ``bilevel``); objects by our catalog names.

Units as in the paper: signed distances in cm, ratios in percent, times in seconds; a spread is
``(median, 25th percentile, 75th percentile)``; None where the paper prints "-" or nothing.
"""

from __future__ import annotations

PAPER_METHODS = {"bilevel": "Ours", "cvae_only": "CVAE only",
                 "cvae_kinematics": "CVAE+kinematics", "hardcoded": "Hardcoded"}
"""Our planner name -> the paper's row label."""

PAPER_OBJECTS = {
    "seen": ("sugar_box", "tomato_soup_can", "mustard_bottle"),
    "familiar": ("webcam_box", "mask_box", "chips_can", "soda_can"),
    "novel": ("glasses_case", "ramen", "pill_bottle", "sandwich_box_upright", "massage_ball",
              "castle", "tetrahedron", "hairspray_bottle", "pear", "alcohol_bottle",
              "condiment_bottle", "sandwich_box_side", "lego"),
}
"""The supplement's column order (Sugar box, Soup Can, Mustard Bottle; Webcam, Mask, Chips,
Soda; Glasses case, Ramen, Pill bottle, Sandwich (upright), Massage ball, Castle, Tetrahedron,
Hairspray bottle, Pear, Alcohol bottle, Condiment bottle, Sandwich (side), Lego)."""

_N = {"bilevel": 6, "cvae_only": 6, "cvae_kinematics": 6, "hardcoded": 3}
_SUCCESSES = {  # successes per object, in PAPER_OBJECTS order (supplement tables)
    "bilevel": {"seen": (6, 6, 5), "familiar": (6, 6, 5, 6),
                "novel": (4, 6, 5, 6, 4, 6, 1, 6, 5, 6, 4, 6, 5)},
    "cvae_only": {"seen": (3, 3, 1)},
    "cvae_kinematics": {"seen": (6, 6, 4)},
    "hardcoded": {"seen": (3, 2, 3), "familiar": (3, 3, 2, 1),
                  "novel": (3, 3, 1, 3, 3, 0, 0, 0, 0, 1, 1, 0, 0)},
}

PAPER_PER_OBJECT: dict[str, dict[str, tuple[int, int]]] = {
    method: {obj: (ok, _N[method]) for cat, oks in sets.items()
             for obj, ok in zip(PAPER_OBJECTS[cat], oks, strict=True)}
    for method, sets in _SUCCESSES.items()}
"""method -> object -> (successes, trials) on hardware (supplement Tables seen/familiar/novel)."""

PAPER_TOTALS: dict[str, dict[str, tuple[int, int]]] = {
    "bilevel": {"seen": (17, 18), "familiar": (23, 24), "novel": (64, 78), "overall": (104, 120)},
    "cvae_only": {"seen": (7, 18)},
    "cvae_kinematics": {"seen": (16, 18)},
    "hardcoded": {"seen": (8, 9), "familiar": (9, 12), "novel": (15, 39), "overall": (32, 60)},
}
"""Table 1 as printed: method -> set (or ``overall``) -> (successes, trials)."""

PAPER_PERCENT = {"bilevel": {"seen": 94.4, "familiar": 95.8, "novel": 82.1, "overall": 86.7},
                 "cvae_only": {"seen": 38.9}, "cvae_kinematics": {"seen": 88.9},
                 "hardcoded": {"seen": 88.9, "familiar": 75.0, "novel": 38.5, "overall": 53.3}}
"""Table 1's printed percentages (one decimal)."""

DISTANCE_BAND_CM = (-0.68, -0.32)
"""The paper's feasible pad signed-distance band [d_min, d_max] (cm)."""

PAPER_TABLE2 = {
    # method: (median D, min D, max D, max violation) cm; force ratio, torque ratio % spreads.
    # The .tex prints Ours' force ratio as "(0.00, 0.02)" without a median (Table 4's overall
    # row of the supplement, tab:dynamic_stats, gives 0.00 (0.00, 0.02)).
    "bilevel": {"scope": "all objects", "distance": (-0.32, -0.68, -0.24, 0.08),
                "force_ratio": (None, 0.00, 0.02), "torque_ratio": (0.01, 0.00, 2.68)},
    "cvae_kinematics": {"scope": "seen objects", "distance": (-0.32, -0.64, -0.32, 0.04),
                        "force_ratio": (0.00, 0.00, 0.12), "torque_ratio": (0.01, 0.00, 19.54)},
    "cvae_only": {"scope": "seen objects", "distance": (0.33, -1.10, 1.71, 2.03),
                  "force_ratio": None, "torque_ratio": None},
}

PAPER_TABLE3 = {
    # row: failed count, trials, {outcome: (force ratio spread, torque ratio spread)}
    "bilevel_rejected": {"label": "BO rejected", "failed": 12, "trials": 12,
                         "successful": None,
                         "failed_ratios": ((61.81, 25.51, 91.65), (48.53, 39.89, 78.68))},
    "cvae_kinematics": {"label": "CVAE-kinematics", "failed": 7, "trials": 12,
                        "successful": ((0.00, 0.00, 0.00), (0.00, 0.00, 0.01)),
                        "failed_ratios": ((50.71, 19.13, 128.85), (36.75, 30.48, 131.82))},
}
"""Table 3 (ramen and mustard bottle, hardware). "7 of 12 failed" is as printed; the
commented-out revision in the .tex says 7 of 12 *succeeded* for CVAE-kinematics."""

PAPER_TABLE4_DISTANCE = {  # Ours, per set: (median, min, max, max violation) cm
    "seen": (-0.32, -0.68, -0.24, 0.08), "familiar": (-0.32, -0.68, -0.32, 0.00),
    "novel": (-0.32, -0.68, -0.24, 0.08), "overall": (-0.32, -0.68, -0.24, 0.08)}
PAPER_TABLE4_RATIOS = {  # Ours, per set: force ratio spread, torque ratio spread (%)
    "seen": ((0.00, 0.00, 0.01), (0.01, 0.00, 0.27)),
    "familiar": ((0.00, 0.00, 0.00), (0.00, 0.00, 0.00)),
    "novel": ((0.00, 0.00, 0.03), (0.01, 0.00, 8.48)),
    "overall": ((0.00, 0.00, 0.02), (0.01, 0.00, 2.68))}

PAPER_TIMING = {  # Ours, per set: stage -> (median, p25, p75); repeats too. Paper "BO" = refine.
    "seen": {"cvae": (0.95, 0.94, 0.97), "cvae_repeats": (2, 1, 3.75), "ik": (13.02, 6.64, 18.88),
             "ik_repeats": (2, 1, 4), "refine": (1.99, 0.85, 2.90),
             "refine_repeats": (1.5, 1, 2.75), "total": (14.99, 9.04, 23.60)},
    "familiar": {"cvae": (0.95, 0.93, 0.97), "cvae_repeats": (2, 1, 4),
                 "ik": (10.91, 3.91, 21.52), "ik_repeats": (2, 1, 4),
                 "refine": (0.78, 0.50, 2.25), "refine_repeats": (1.5, 1, 2.25),
                 "total": (13.73, 5.49, 31.68)},
    "novel": {"cvae": (0.95, 0.93, 0.97), "cvae_repeats": (2, 1, 4), "ik": (8.07, 1.47, 20.55),
              "ik_repeats": (2, 1, 4), "refine": (2.61, 1.05, 5.35), "refine_repeats": (2, 1, 3),
              "total": (14.40, 5.59, 34.85)},
    "overall": {"cvae": (0.95, 0.93, 0.97), "cvae_repeats": (2, 1, 4), "ik": (9.81, 2.16, 20.07),
                "ik_repeats": (2, 1, 4), "refine": (2.22, 0.82, 4.03),
                "refine_repeats": (2, 1, 3), "total": (14.40, 5.67, 34.71)},
}

__all__ = ["DISTANCE_BAND_CM", "PAPER_METHODS", "PAPER_OBJECTS", "PAPER_PERCENT",
           "PAPER_PER_OBJECT", "PAPER_TABLE2", "PAPER_TABLE3", "PAPER_TABLE4_DISTANCE",
           "PAPER_TABLE4_RATIOS", "PAPER_TIMING", "PAPER_TOTALS"]
