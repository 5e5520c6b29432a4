"""MeshSurface: exact closest points, normals and their Jacobians against a box's closed form and
central finite differences (face, edge and vertex regions)."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_agents.planners.bilevel.surface import MeshSurface

HALF = np.array([0.03, 0.04, 0.05])


def box_closest(p: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Closed-form signed distance, closest point and outward normal of the centred box."""
    inside = np.all(np.abs(p) < HALF, axis=1)
    c = np.clip(p, -HALF, HALF)
    d_out = np.linalg.norm(p - c, axis=1)
    gap = HALF - np.abs(p)  # per axis, > 0 inside
    axis = np.argmin(gap, axis=1)
    c_in = p.copy()
    rows = np.arange(len(p))
    c_in[rows, axis] = np.sign(p[rows, axis]) * HALF[axis]
    c = np.where(inside[:, None], c_in, c)
    d = np.where(inside, -gap[rows, axis], d_out)
    n = np.where(inside[:, None], 0.0, (p - c) / np.maximum(d_out, 1e-300)[:, None])
    n[rows[inside], axis[inside]] = np.sign(p[inside, axis[inside]])
    return d, c, n


@pytest.fixture(scope="module")
def box() -> MeshSurface:
    return MeshSurface(trimesh.creation.box(extents=2 * HALF))


def test_closest_points_and_normals_match_the_closed_form(box):
    p = np.random.default_rng(0).uniform(-2 * HALF, 2 * HALF, size=(400, 3))
    q = box.query(p)
    d, c, n = box_closest(p)
    np.testing.assert_allclose(q.distance, d, atol=1e-12)
    np.testing.assert_allclose(q.closest, c, atol=1e-12)
    np.testing.assert_allclose(q.normals, n, atol=1e-9)
    np.testing.assert_allclose(box.signed_distance(p), d, atol=1e-12)
    cl, nl = box.closest(p)
    np.testing.assert_allclose(cl, c, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(nl, axis=1), 1.0, atol=1e-12)


def test_query_distances_agree_with_the_sign_kernel_on_a_hull():
    """``query`` signs its distances from the closest feature's pseudo-normal itself; the
    project's signed-distance kernel (a separate pass) is the reference, inside and out."""
    rng = np.random.default_rng(5)
    hull = trimesh.convex.convex_hull(rng.normal(scale=0.03, size=(200, 3)))
    surface = MeshSurface(hull)
    p = rng.uniform(-0.08, 0.08, size=(2000, 3))
    q = surface.query(p)
    reference = surface.signed_distance(p)
    assert (reference < 0).sum() > 50 and (reference > 0).sum() > 50
    np.testing.assert_allclose(q.distance, reference, atol=1e-12)
    np.testing.assert_array_equal(hull.contains(p), q.distance < 0)


def _fd(fun, p: np.ndarray, h: float = 1e-7) -> np.ndarray:
    cols = [(fun(p + h * e) - fun(p - h * e)) / (2 * h) for e in np.eye(3)]
    return np.stack(cols, axis=-1)  # (N, 3, 3): d out_i / d p_j


@pytest.mark.parametrize("region", ["face_inside", "face_outside", "edge", "vertex"])
def test_jacobians_match_finite_differences(box, region):
    rng = np.random.default_rng(1)
    if region == "face_inside":
        p = rng.uniform(-0.6 * HALF, 0.6 * HALF, size=(30, 3))
    elif region == "face_outside":
        p = rng.uniform(-0.8 * HALF, 0.8 * HALF, size=(30, 3))
        p[:, 2] = HALF[2] + rng.uniform(0.002, 0.01, size=30)
    elif region == "edge":  # beyond +x and +y, within z: closest on the vertical edge
        p = np.stack([HALF[0] + rng.uniform(0.002, 0.01, 30), HALF[1] + rng.uniform(0.002, 0.01, 30),
                      rng.uniform(-0.8, 0.8, 30) * HALF[2]], axis=1)
    else:
        p = HALF + rng.uniform(0.002, 0.01, size=(30, 3))
    q = box.query(p)
    np.testing.assert_allclose(q.d_closest, _fd(lambda x: box.query(x).closest, p), atol=1e-6)
    np.testing.assert_allclose(q.d_normals, _fd(lambda x: box.query(x).normals, p), atol=1e-4)
    grad = _fd(lambda x: box.query(x).distance[:, None], p)[:, 0]
    np.testing.assert_allclose(q.normals, grad, atol=1e-6)  # the normal is D's gradient
    if region in ("edge", "vertex"):
        assert np.abs(q.d_normals).max() > 1.0  # curvature 1/D: the check is not vacuous


def test_an_open_mesh_is_refused():
    open_box = trimesh.creation.box(extents=2 * HALF)
    open_box.update_faces(np.arange(len(open_box.faces) - 1))
    with pytest.raises(InvalidArgumentError, match="watertight"):
        MeshSurface(open_box)
