"""feasible_triplets equals the brute-force loop over is_wrench_feasible."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from grasp_samplers import SAMPLERS

import dexgrasp_env.grasp.triplets as triplets_mod
from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.grasp import feasible_triplets, friction_tangents, is_wrench_feasible


@pytest.mark.parametrize("shape", sorted(SAMPLERS))
@pytest.mark.parametrize("mu", [0.5, 1.0])
def test_equals_brute_force(shape: str, mu: float, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(triplets_mod, "CHUNK_TRIPLETS", 500)  # exercise several chunks
    p, n = SAMPLERS[shape](np.random.default_rng(11), 30)
    t = friction_tangents(n)
    combos = np.array(list(itertools.combinations(range(30), 3)))
    expected = combos[is_wrench_feasible(p[combos], n[combos], mu, tangents=t[combos])]
    got = feasible_triplets(p, n, mu, tangents=t)
    assert got.dtype == np.int64 and got.shape[1] == 3
    assert np.array_equal(got, expected)
    assert 0 < len(got) < len(combos)


def test_collinear_points_go_through_lp() -> None:
    p = np.array([[-0.05, 0, 0], [0.05, 0, 0], [0.0, 0, 0], [0.0, 0.05, 0]])
    n = np.array([[-1.0, 0, 0], [1, 0, 0], [0, 0, 1], [0, 1, 0]])
    got = feasible_triplets(p, n, 0.5)
    combos = np.array(list(itertools.combinations(range(4), 3)))
    assert np.array_equal(got, combos[is_wrench_feasible(p[combos], n[combos], 0.5)])
    assert [0, 1, 2] in got.tolist()


def test_shape_mismatch() -> None:
    with pytest.raises(InvalidArgumentError, match=r"normals must have the shape of points"):
        feasible_triplets(np.zeros((5, 3)), np.tile([0.0, 0, 1], (4, 1)), 0.5)
