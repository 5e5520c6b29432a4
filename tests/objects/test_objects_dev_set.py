"""The development set: apart from the paper's objects, varied, reproducible and loadable."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from dexgrasp_env.errors import UnknownNameError
from dexgrasp_env.objects import eval_rest_index, list_objects, load_object, rest_poses
from dexgrasp_env.objects.catalog import catalog_entry
from dexgrasp_env.objects.catalog_data import CATALOG
from dexgrasp_env.objects.dev_set import DEV_SEED, MASS_RANGE, MAX_GRASP_WIDTH, dev_catalog, is_copy
from dexgrasp_env.rotations import quat_to_mat

DEV = list_objects("dev")


def test_the_dev_set_is_large_varied_and_apart_from_the_paper_sets():
    assert len(DEV) >= 30 and len(set(DEV)) == len(DEV)
    assert not set(DEV) & set(CATALOG)
    assert list_objects() == list(CATALOG)  # the paper's 23 stay the default listing
    entries = [catalog_entry(n) for n in DEV]
    assert len({e["family"] for e in entries}) >= 12
    assert any(e.get("down") == (1.0, 0.0, 0.0) for e in entries)  # lying ...
    assert any("down" not in e for e in entries)  # ... and standing
    assert all(e["sets"] == ("dev",) for e in entries)


def test_the_dev_set_is_reproducible_from_its_seed_and_changes_with_it():
    assert dev_catalog() == dev_catalog(DEV_SEED)
    other = dev_catalog(DEV_SEED + 1)
    assert [e["args"] for e in other.values()] != [e["args"] for e in dev_catalog().values()]


def test_no_dev_object_copies_a_paper_object():
    for name in DEV:
        entry = catalog_entry(name)
        assert is_copy(entry["family"], np.asarray(entry["size"])) is None, name


def test_the_copy_check_finds_copies():
    # the sugar box's own size as a box, and a can within 10% of the soup can
    assert is_copy("box", np.array([0.092, 0.045, 0.176])) == "sugar_box"
    assert is_copy("can", np.array([0.07, 0.07, 0.095])) == "tomato_soup_can"
    assert is_copy("box", np.array([0.03, 0.03, 0.03])) is None


def test_an_unknown_dev_name_says_where_the_dev_names_are():
    with pytest.raises(UnknownNameError, match="dev_"):
        load_object("dev_no_such_object_99")


@pytest.mark.parametrize("name", DEV)
def test_dev_objects_load_rest_and_fit_the_hand(name):
    asset = load_object(name)
    assert asset.watertight and asset.mesh.volume > 0 and asset.sets == frozenset({"dev"})
    assert MASS_RANGE[0] - 1e-9 <= asset.mass <= MASS_RANGE[1] + 1e-9
    assert float(asset.extents.min()) <= MAX_GRASP_WIDTH
    world = asset.mesh.vertices @ quat_to_mat(asset.eval_quat).T + asset.rest_position(asset.eval_quat)
    assert world[:, 2].min() == pytest.approx(0.0, abs=1e-6)
    np.testing.assert_allclose(asset.mesh.center_mass, 0.0, atol=1e-6)


@pytest.mark.parametrize("name", DEV)
def test_dev_objects_stay_put_in_the_pose_the_env_places(name, table_model):
    """After the settle that ``reset`` gives it (0.5 s), the evaluation rest pose holds still for
    2 s: a standing capsule, balanced on its round end, toppled about a second in."""
    asset = load_object(name)
    pose = rest_poses(asset)[eval_rest_index(asset)]
    _, _, model = table_model(asset)
    data = mujoco.MjData(model)
    data.qpos[:7] = np.concatenate([pose.position, pose.quat])
    mujoco.mj_step(model, data, nstep=round(0.5 / model.opt.timestep))
    start = data.qpos[:7].copy()
    mujoco.mj_step(model, data, nstep=round(2.0 / model.opt.timestep))
    assert np.linalg.norm(data.qpos[:3] - start[:3]) < 1e-3  # m
    assert 2 * np.arccos(min(1.0, abs(float(data.qpos[3:7] @ start[3:7])))) < np.deg2rad(1.0)
