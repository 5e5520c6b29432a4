"""Calibration arithmetic: Wilson bounds against known values, thresholds chosen as specified."""

from __future__ import annotations

import numpy as np
import pytest

from dexgrasp_env.certificate.calibration import Confusion, lowest_threshold, wilson_lower
from dexgrasp_env.errors import InvalidArgumentError


@pytest.mark.parametrize("k, n, expected", [(20, 20, 0.8389), (95, 100, 0.8882), (0, 10, 0.0),
                                            (73, 73, 0.9500), (50, 100, 0.4038)])
def test_wilson_lower_bound_matches_tabulated_values(k, n, expected):
    assert wilson_lower(k, n) == pytest.approx(expected, abs=5e-4)


def test_wilson_bound_is_below_the_rate_and_tightens_with_trials():
    for n in (10, 100, 1000):
        assert wilson_lower(9 * n // 10, n) < 0.9
    assert wilson_lower(90, 100) < wilson_lower(900, 1000) < 0.9
    with pytest.raises(InvalidArgumentError, match="successes"):
        wilson_lower(5, 3)


def test_confusion_counts_and_rates():
    c = Confusion.of(np.array([1, 1, 0, 0, 1], bool), np.array([1, 0, 1, 0, 1], bool))
    assert (c.tp, c.fp, c.fn, c.tn) == (2, 1, 1, 1)
    assert c.precision == pytest.approx(2 / 3) and c.recall == pytest.approx(2 / 3)
    assert np.isnan(Confusion.of(np.zeros(3, bool), np.ones(3, bool)).precision)


def test_lowest_threshold_is_the_most_permissive_rule_that_stays_precise():
    # 100 records at each score 1.0, 1.5, 2.0, of which 90, 99 and 100 hold
    scores = np.repeat([1.0, 1.5, 2.0], 100)
    actual = np.concatenate([np.arange(100) < 90, np.arange(100) < 99, np.ones(100, bool)])
    # >= 1.0: 289 / 300 (0.963, bound 0.936); >= 1.5: 199 / 200 (0.995, bound 0.972)
    assert lowest_threshold(scores, actual, [1.0, 1.5, 2.0]) == 1.5
    assert lowest_threshold(scores, actual, [1.0, 1.5, 2.0], min_precision=0.9) == 1.0
    assert lowest_threshold(scores[-20:], actual[-20:], [2.0]) is None  # 20 of 20: bound 0.84
