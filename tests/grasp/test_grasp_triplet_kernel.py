"""The compiled triplet kernel: the branch-free SIMD label path agrees with the scalar loop path
(same minors -> same label), and the exhaustive filter agrees with the batch test on degenerate
inputs (exact friction-limit ties, duplicated and collinear points)."""

from __future__ import annotations

import itertools

import numpy as np
from grasp_samplers import box_surface

from dexgrasp_env.grasp import feasible_triplets, friction_tangents, is_wrench_feasible
from dexgrasp_env.grasp.exact_kernel import SUBSET_TOL, cover_label, kernel_cover


def random_minors(rng: np.random.Generator) -> np.ndarray:
    """20 minors mixing O(1) values, exact zeros, values inside the tolerance bands and tiny ones."""
    m = rng.normal(size=20) * rng.choice([1.0, 1e-9, 0.0, 0.5 * SUBSET_TOL, 1e-12], size=20,
                                         p=[0.6, 0.1, 0.2, 0.05, 0.05])
    return m * rng.choice([1.0, 1e-10, 1e-12], p=[0.8, 0.1, 0.1])


def test_cover_label_equals_loop_form() -> None:
    rng = np.random.default_rng(0)
    weights = np.empty(6)
    seen = set()
    for _ in range(20000):
        m = random_minors(rng)
        lab = cover_label(tuple(m))
        assert lab == kernel_cover(m, weights), m
        seen.add(int(lab))
    assert seen == {0, 1, 2}  # all three outcomes exercised


def test_filter_equals_batch_on_degenerate_points() -> None:
    rng = np.random.default_rng(5)
    p, n = box_surface(rng, 40)
    p[::7, 1:] = np.round(p[::7, 1:], 2)  # shared coordinates: exact 45-degree ties at mu = 1
    p = np.concatenate([p, p[:2], [[0.04, 0.0, 0.0], [0.04, 0.0, 0.01], [0.04, 0.0, 0.02]]])
    n = np.concatenate([n, n[:2], np.tile([1.0, 0, 0], (3, 1))])  # duplicates + a collinear row
    t = friction_tangents(n)
    combos = np.array(list(itertools.combinations(range(len(p)), 3)))
    assert len(set(map(tuple, p))) < len(p)
    for mu in (0.5, 1.0):
        expected = combos[is_wrench_feasible(p[combos], n[combos], mu, tangents=t[combos])]
        assert np.array_equal(feasible_triplets(p, n, mu, tangents=t), expected)


def test_tiny_point_sets() -> None:
    p = np.array([[0.05, 0, 0], [-0.05, 0, 0], [0, 0.05, 0.0]])
    n = np.array([[1.0, 0, 0], [-1, 0, 0], [0, 1, 0]])
    assert feasible_triplets(p[:2], n[:2], 0.5).shape == (0, 3)
    assert feasible_triplets(p, n, 0.5).tolist() == [[0, 1, 2]]
    assert feasible_triplets(p, np.tile([0.0, 0, 1], (3, 1)), 0.5).shape == (0, 3)
