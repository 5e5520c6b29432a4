"""Completing the unseen underside: a model that rests on the table, and only where it must."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from dexgrasp_env.perception import convex_hull_model
from dexgrasp_env.perception.complete import complete_underside
from dexgrasp_env.errors import InvalidArgumentError


def _visible(mesh: trimesh.Trimesh, above: float, n: int = 4000) -> np.ndarray:
    points = trimesh.sample.sample_surface_even(mesh, n, seed=0)[0]
    return points[points[:, 2] >= above]


def test_a_lying_cylinder_gets_its_round_underside_back():
    cyl = trimesh.creation.cylinder(radius=0.03, height=0.15, sections=64)
    cyl.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
    cyl.apply_translation([0, 0, 0.03])  # lying on the table z = 0
    seen = _visible(cyl, 0.012)  # cameras above miss the lowest 12 mm
    fill = complete_underside(seen)
    assert fill.min(axis=0)[2] == pytest.approx(0.0, abs=1e-3) and fill[:, 2].max() <= 0.0121
    model = convex_hull_model(seen)
    assert model.mesh.bounds[0, 2] == pytest.approx(0.0, abs=1e-3)
    assert model.mesh.volume == pytest.approx(cyl.volume, rel=0.03)
    base = model.mesh.vertices[model.mesh.vertices[:, 2] < 1e-3]
    # it rests on a narrow strip (the mirrored top), not on the 46 mm slab that the lowest
    # observed ring projected down would give
    assert np.ptp(base[:, 1]) < 0.02


def test_a_box_continues_its_sides_straight_down():
    box = trimesh.creation.box(extents=(0.09, 0.05, 0.17))
    box.apply_translation([0, 0, 0.085])
    seen = _visible(box, 0.002)
    model = convex_hull_model(seen)
    assert model.mesh.bounds[0, 2] == pytest.approx(0.0, abs=1e-6)
    assert model.mesh.volume == pytest.approx(box.volume, rel=0.03)
    base = model.mesh.vertices[model.mesh.vertices[:, 2] < 1e-6]
    assert np.ptp(base[:, 0]) > 0.08 and np.ptp(base[:, 1]) > 0.04  # the whole footprint


def test_a_cloud_on_the_table_is_left_alone_and_bad_input_is_named():
    box = trimesh.creation.box(extents=(0.05, 0.05, 0.05))
    box.apply_translation([0, 0, 0.025])
    assert len(complete_underside(_visible(box, -1.0))) == 0
    with pytest.raises(InvalidArgumentError, match=r"\(N, 3\)"):
        complete_underside(np.zeros((0, 3)))
