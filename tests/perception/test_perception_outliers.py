"""The outlier filter on clouds with non-finite rows and absurdly far points."""

from __future__ import annotations

import numpy as np
import pytest

from dexgrasp_env.perception import remove_outliers, segment_object
from dexgrasp_env.errors import InvalidArgumentError


def _box_cloud(n: int = 1000) -> np.ndarray:
    rng = np.random.default_rng(0)
    return rng.uniform((-0.04, -0.02, 0.01), (0.04, 0.02, 0.17), size=(n, 3))


def test_mask_has_one_entry_per_point_and_drops_nan_rows():
    """Before, the mask covered only the finite rows: shorter than the cloud (callers indexing
    the cloud with it raised IndexError)."""
    cloud = _box_cloud()
    cloud[[3, 500, 999]] = [[np.nan, 0.0, 0.1], [0.0, np.inf, 0.1], [np.nan] * 3]
    cloud[10] = [0.5, 0.5, 0.5]  # one stray point
    keep = remove_outliers(cloud)
    assert keep.shape == (len(cloud),)
    assert not keep[[3, 500, 999]].any() and not keep[10]
    assert keep.sum() >= 950
    assert np.isfinite(cloud[keep]).all()
    finite = np.isfinite(cloud).all(axis=1)
    assert np.array_equal(keep[finite], remove_outliers(cloud[finite]))  # same verdicts


def test_far_off_points_are_refused_naming_them():
    """20 coinciding points at 1e30 m are each other's neighbours: before they passed the
    filter and reached the hull (volume -9.6e57 m^3)."""
    cloud = _box_cloud()
    cloud[-20:] = 1e30
    for call in (remove_outliers, lambda c: segment_object(c, table_height=0.0)):
        with pytest.raises(InvalidArgumentError,
                           match=r"within 100 m of the origin.*got 20 of 1000 farther, e.g. point "
                                 r"980 = \[1e\+30, 1e\+30, 1e\+30\]: check the units"):
            call(cloud)


def test_small_and_bad_inputs():
    assert remove_outliers(np.array([[0.0, 0.0, 0.1], [np.nan, 0, 0]])).tolist() == [True, False]
    with pytest.raises(InvalidArgumentError, match=r"points must have shape \(N, 3\)"):
        remove_outliers(np.zeros((4, 2)))
