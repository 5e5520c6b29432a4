"""Exact wrench feasibility vs an independent LP, the friction limit, invariance and bad input."""

from __future__ import annotations

import zlib

import numpy as np
import pytest
from grasp_samplers import SAMPLERS, random_triplets, reference_lp_margin
from scipy.spatial.transform import Rotation

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.grasp import friction_tangents, is_wrench_feasible

BAND = 1e-5
"""Tolerance band of the comparison (relative, on mu): a label that differs from the reference LP
counts as a disagreement only when the LP gives the same answer at mu (1 - BAND) and mu (1 + BAND);
the reference LP (HiGHS, 1e-7 feasibility tolerance) cannot resolve labels closer than that. The
exact test's own band is about 1e-8 mu (``ZERO_TOL`` of the kernel)."""


def _seed(shape: str, mu: float) -> int:
    """A stable seed per case (``hash`` of a string differs between processes)."""
    return zlib.crc32(f"{shape}-{mu}".encode()) % 1000


def _disagreements_outside_band(p, n, mu):
    t = friction_tangents(n)
    lab = is_wrench_feasible(p, n, mu, tangents=t)
    ref = np.array([reference_lp_margin(p[b], n[b], t[b], mu) > 1e-9 for b in range(len(p))])
    bad = []
    for b in np.flatnonzero(lab != ref):
        lo = reference_lp_margin(p[b], n[b], t[b], mu * (1 - BAND)) > 1e-9
        hi = reference_lp_margin(p[b], n[b], t[b], mu * (1 + BAND)) > 1e-9
        if lo == hi:
            bad.append(int(b))
    return bad, lab.mean()


def _check(shape: str, mu: float, count: int, seed: int) -> None:
    p, n = random_triplets(np.random.default_rng(seed), shape, count)
    bad, frac = _disagreements_outside_band(p, n, mu)
    assert bad == [], f"{shape} mu={mu}: {len(bad)} disagreements with the LP, e.g. {bad[:5]}"
    assert 0.0 < frac < 1.0  # the sample exercises both labels


@pytest.mark.parametrize("shape", sorted(SAMPLERS))
@pytest.mark.parametrize("mu", [0.5, 1.0])
def test_matches_independent_lp(shape: str, mu: float) -> None:
    _check(shape, mu, 400, seed=_seed(shape, mu))


@pytest.mark.benchmark
@pytest.mark.parametrize("shape", sorted(SAMPLERS))
@pytest.mark.parametrize("mu", [0.5, 1.0])
def test_matches_independent_lp_30k(shape: str, mu: float) -> None:
    _check(shape, mu, 3750, seed=1000 + _seed(shape, mu))  # 8 x 3750 = 30,000 triplets


def tilted_tripod(theta: float, radius: float = 0.04):
    """Three contacts at 120 deg on a circle, normals tilted up by theta; feasible iff tan <= mu."""
    phi = np.array([0.0, 2 * np.pi / 3, 4 * np.pi / 3])
    rhat = np.c_[np.cos(phi), np.sin(phi), np.zeros(3)]
    z = np.array([0.0, 0.0, 1.0])
    n = np.cos(theta) * rhat + np.sin(theta) * z
    t1 = -np.sin(theta) * rhat + np.cos(theta) * z
    t2 = np.cross(n, t1)
    return radius * rhat, n, np.stack([t1, t2], axis=1)


@pytest.mark.parametrize("mu", [0.3, 0.5, 1.0])
@pytest.mark.parametrize("side", [1 - 1e-6, 1 + 1e-6, 1 - 1e-4, 1 + 1e-4])
def test_both_sides_of_friction_limit(mu: float, side: float) -> None:
    rng = np.random.default_rng(3)
    p, n, t = tilted_tripod(np.arctan(mu * side))
    rot = Rotation.random(random_state=rng).as_matrix()
    p, n, t = p @ rot.T + rng.normal(size=3), n @ rot.T, t @ rot.T
    expected = side < 1
    assert is_wrench_feasible(p[None], n[None], mu, tangents=t[None])[0] == expected
    if abs(side - 1) >= 1e-4:  # HiGHS' 1e-7 feasibility tolerance blurs the LP closer than this
        assert (reference_lp_margin(p, n, t, mu) > 1e-9) == expected


def test_rigid_motion_invariance() -> None:
    rng = np.random.default_rng(7)
    for shape in sorted(SAMPLERS):
        p, n = random_triplets(rng, shape, 500)
        t = friction_tangents(n)
        base = is_wrench_feasible(p, n, 1.0, tangents=t)
        for _ in range(3):
            rot = Rotation.random(random_state=rng).as_matrix()
            moved = is_wrench_feasible(p @ rot.T + rng.normal(size=3), n @ rot.T, 1.0,
                                       tangents=t @ rot.T)
            assert np.array_equal(base, moved), shape


def test_antipodal_pinch_and_same_face() -> None:
    p = np.array([[[0.05, 0, 0], [-0.05, 0, 0], [0, 0.05, 0.0]]])
    n = np.array([[[1.0, 0, 0], [-1, 0, 0], [0, 1, 0]]])
    assert is_wrench_feasible(p, n, 0.5)[0]
    same = np.array([[[0, 0, 1.0], [0, 0, 1], [0, 0, 1]]])
    assert not is_wrench_feasible(p, same, 0.5)[0]


def test_collinear_triplets_use_exact_lp() -> None:
    p = np.array([[[-0.05, 0, 0], [0.05, 0, 0], [0.0, 0, 0]]])
    n = np.array([[[-1.0, 0, 0], [1, 0, 0], [0, 0, 1]]])
    # the third contact's push along -z must be held by friction of the pinch (mu s1 + mu s2 >= s3)
    assert is_wrench_feasible(p, n, 0.5)[0]
    n_bad = np.tile([0.0, 0, 1], (1, 3, 1))  # all three push along -z
    assert not is_wrench_feasible(p, n_bad, 0.5)[0]


@pytest.mark.parametrize("mu,match", [(0.0, "mu=0.0"), (-1.0, "mu=-1.0"), (np.nan, "mu=nan")])
def test_bad_mu(mu: float, match: str) -> None:
    p, n = random_triplets(np.random.default_rng(0), "sphere", 2)
    with pytest.raises(InvalidArgumentError, match=match):
        is_wrench_feasible(p, n, mu)


def test_bad_arrays() -> None:
    p, n = random_triplets(np.random.default_rng(0), "sphere", 2)
    with pytest.raises(InvalidArgumentError, match=r"shape \(B, 3, 3\), got shape \(2, 9\)"):
        is_wrench_feasible(p.reshape(2, 9), n, 0.5)
    p[1, 2, 0] = np.nan
    with pytest.raises(InvalidArgumentError, match="nan"):
        is_wrench_feasible(p, n, 0.5)
    p[1, 2, 0] = 0.0
    n[0, 1] = 0.0
    with pytest.raises(InvalidArgumentError, match="zero-length normal"):
        is_wrench_feasible(p, n, 0.5)
