"""Catalog invariants: names and sets, geometry, mass properties, evaluation poses."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from dexgrasp_env.errors import UnknownNameError
from dexgrasp_env.objects import list_objects, load_object
from dexgrasp_env.objects.catalog import expected_size
from dexgrasp_env.objects.catalog_data import CATALOG
from dexgrasp_env.rotations import quat_to_mat

ALL = list_objects()


def test_sets_have_the_papers_sizes():
    assert len(ALL) == 23 and len(set(ALL)) == 23
    assert set(list_objects("seen")) == {"sugar_box", "tomato_soup_can", "mustard_bottle"}
    sizes = {s: len(list_objects(s)) for s in ("training", "seen", "familiar", "novel")}
    assert sizes == {"training": 6, "seen": 3, "familiar": 4, "novel": 13}
    assert set(list_objects("seen")) <= set(list_objects("training"))
    evaluated = list_objects("seen") + list_objects("familiar") + list_objects("novel")
    assert len(evaluated) == 20


def test_unknown_set_lists_the_valid_sets():
    with pytest.raises(UnknownNameError, match="unseen.*familiar, novel, seen, training"):
        list_objects("unseen")


@pytest.mark.parametrize("name", ALL)
def test_catalog_object_geometry(name):
    asset = load_object(name)
    assert asset.kind == "procedural" and asset.watertight and asset.sdf_source == "mesh"
    assert asset.mesh.volume > 0
    assert len(asset.mesh.faces) <= 20_000
    # bounding box within 1 mm of the catalog size (build frame = object frame up to a shift)
    np.testing.assert_allclose(asset.extents, expected_size(name), atol=1e-3)
    # origin at the centre of mass
    np.testing.assert_allclose(asset.mesh.center_mass, 0.0, atol=1e-6)
    # the convex parts tile the mesh: their hull volumes add up to at least the mesh volume
    # (overlaps count twice) and every mesh vertex lies in some part
    hulls = [trimesh.convex.convex_hull(p) for p in asset.collision_parts]
    assert sum(h.volume for h in hulls) >= 0.999 * asset.mesh.volume
    inside = np.zeros(len(asset.mesh.vertices), dtype=bool)
    for hull in hulls:
        inside |= hull.contains(asset.mesh.vertices) | (
            np.abs(trimesh.proximity.signed_distance(hull, asset.mesh.vertices)) < 1e-6
        )
    assert inside.all()


@pytest.mark.parametrize("name", ALL)
def test_catalog_mass_and_inertia(name):
    asset = load_object(name)
    assert asset.mass == pytest.approx(CATALOG[name]["mass"])
    density = asset.mass / asset.mesh.volume
    assert 50.0 < density < 3000.0, f"{name}: implausible density {density:.0f} kg/m^3"
    eig = np.linalg.eigvalsh(asset.inertia)
    assert np.all(eig > 0)
    assert eig[0] + eig[1] >= eig[2] * (1 - 1e-9)  # triangle inequality of a real body
    np.testing.assert_allclose(asset.inertia, asset.inertia.T, atol=1e-15)


@pytest.mark.parametrize("name", ALL)
def test_eval_pose_rests_on_the_table(name):
    asset = load_object(name)
    quat = asset.eval_quat
    assert quat.shape == (4,) and np.linalg.norm(quat) == pytest.approx(1.0)
    pos = asset.rest_position(quat, xy=(0.1, -0.2))
    world = asset.mesh.vertices @ quat_to_mat(quat).T + pos
    assert world[:, 2].min() == pytest.approx(0.0, abs=1e-6)  # 1 um
    np.testing.assert_allclose(pos[:2], [0.1, -0.2])


def test_eval_poses_named_in_the_paper():
    side, upright = load_object("sandwich_box_side"), load_object("sandwich_box_upright")
    # side lies on its largest (hypotenuse) face: the lowest height of the three rectangle faces
    assert side.resting_height(side.eval_quat) < upright.resting_height(upright.eval_quat)
    assert upright.resting_height(upright.eval_quat) == pytest.approx(0.125 / 3, abs=1e-6)
    case = load_object("glasses_case")  # lies flat: its thinnest extent is vertical
    height = 2 * case.resting_height(case.eval_quat)
    assert height == pytest.approx(0.035, abs=1e-6)
    for slender in ("hairspray_bottle", "lego", "castle"):
        asset = load_object(slender)
        top = (asset.mesh.vertices @ quat_to_mat(asset.eval_quat)[2]).max()
        assert top + asset.resting_height(asset.eval_quat) == pytest.approx(asset.extents.max())


def test_scale_and_density_change_mass_consistently():
    base = load_object("sugar_box")
    big = load_object("sugar_box", scale=2.0)
    np.testing.assert_allclose(big.extents, 2 * base.extents)
    assert big.mass == pytest.approx(8 * base.mass)
    dense = load_object("sugar_box", density=1000.0)
    assert dense.mass == pytest.approx(1000.0 * base.mesh.volume)
    np.testing.assert_allclose(dense.inertia, base.inertia * dense.mass / base.mass)
