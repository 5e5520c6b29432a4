"""Mesh files, YCB folders, CoACD decomposition cache, and the loader's errors."""

from __future__ import annotations

import warnings

import mujoco
import numpy as np
import pytest
import trimesh

from dexgrasp_env.errors import AssetError, InvalidArgumentError, UnknownNameError
from dexgrasp_env.objects import decompose, load_object


def l_shape() -> trimesh.Trimesh:
    """A small non-convex watertight L (two 6 x 2 x 2 cm boxes)."""
    a = trimesh.creation.box((0.06, 0.02, 0.02))
    b = trimesh.creation.box((0.02, 0.06, 0.02))
    b.apply_translation((0.02, 0.02, 0.0))
    return trimesh.boolean.union([a, b], engine="manifold")


def footprint(vertices: np.ndarray) -> np.ndarray:
    """Sorted sides (2,) of the smallest-area rectangle around the points' xy (1-degree sweep)."""
    sides = []
    for a in np.deg2rad(np.arange(0.0, 90.0, 1.0)):
        u, v = np.array([np.cos(a), np.sin(a)]), np.array([-np.sin(a), np.cos(a)])
        sides.append((np.ptp(vertices[:, :2] @ u), np.ptp(vertices[:, :2] @ v)))
    return np.sort(min(sides, key=lambda s: s[0] * s[1]))


def test_cube_file_loads_with_mass(tmp_path):
    path = tmp_path / "cube.obj"
    cube = trimesh.creation.box((0.05, 0.05, 0.05))
    cube.apply_translation((0.3, -0.1, 0.02))  # the loader moves the origin to the COM
    cube.export(path)
    asset = load_object(path, mass=0.25, cache_dir=tmp_path)
    assert asset.name == "cube" and asset.kind == "mesh" and asset.sets == frozenset()
    assert asset.watertight and asset.sdf_source == "mesh" and len(asset.collision_parts) == 1
    assert asset.mass == 0.25
    np.testing.assert_allclose(asset.mesh.bounds, [[-0.025] * 3, [0.025] * 3], atol=1e-9)
    np.testing.assert_allclose(asset.inertia, np.eye(3) * 0.25 * 0.05**2 / 6, rtol=1e-9)
    assert asset.resting_height(asset.eval_quat) == pytest.approx(0.025)


def test_density_and_scale(tmp_path):
    path = tmp_path / "cube.stl"
    trimesh.creation.box((0.05, 0.05, 0.05)).export(path)
    asset = load_object(path, density=800.0, scale=2.0, cache_dir=tmp_path)
    assert asset.mass == pytest.approx(800.0 * 0.1**3)


def test_gltf_is_turned_z_up(tmp_path):
    path = tmp_path / "tall.glb"
    trimesh.creation.box((0.02, 0.10, 0.04)).export(path)  # tall along y, as glTF's up axis
    asset = load_object(path, mass=0.1, cache_dir=tmp_path)
    np.testing.assert_allclose(asset.extents, [0.02, 0.04, 0.10], atol=1e-9)


def test_missing_path_names_it(tmp_path):
    missing = tmp_path / "nowhere" / "mug.obj"
    with pytest.raises(AssetError, match="nowhere/mug.obj"):
        load_object(missing, mass=0.1)


def test_unknown_name_lists_the_catalog():
    with pytest.raises(UnknownNameError, match="'teapot'.*cracker_box.*sugar_box"):
        load_object("teapot")


@pytest.mark.parametrize("mass", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_mass(mass):
    with pytest.raises(InvalidArgumentError, match="mass must be finite and > 0, got"):
        load_object("sugar_box", mass=mass)


def test_file_needs_mass_or_density(tmp_path):
    path = tmp_path / "cube.ply"
    trimesh.creation.box((0.05, 0.05, 0.05)).export(path)
    with pytest.raises(InvalidArgumentError, match="mass= or density="):
        load_object(path)
    with pytest.raises(InvalidArgumentError, match="not both"):
        load_object(path, mass=1.0, density=10.0)


def test_coacd_cache_returns_the_same_parts_without_recomputing(tmp_path, monkeypatch):
    mesh = l_shape()
    parts = decompose.convex_parts(mesh, cache_dir=tmp_path)
    assert len(parts) >= 2  # non-convex: more than one piece
    assert sum(trimesh.convex.convex_hull(p).volume for p in parts) == pytest.approx(
        mesh.volume, rel=0.05
    )

    def no_coacd(*args, **kwargs):
        raise AssertionError("cache miss: CoACD ran again")

    monkeypatch.setattr(decompose, "run_coacd", no_coacd)
    again = decompose.convex_parts(mesh, cache_dir=tmp_path)
    assert len(again) == len(parts)
    for a, b in zip(parts, again):
        np.testing.assert_array_equal(a, b)
    with pytest.raises(AssertionError, match="cache miss"):  # other parameters: another key
        decompose.convex_parts(mesh, threshold=0.2, cache_dir=tmp_path)


def test_nonconvex_file_gets_several_parts(tmp_path):
    path = tmp_path / "ell.obj"
    l_shape().export(path)
    asset = load_object(path, mass=0.05, cache_dir=tmp_path)
    assert len(asset.collision_parts) >= 2 and asset.sdf_source == "mesh"


def test_ycb_flat_layout(ycb_dir, tmp_path, table_model):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        asset = load_object("ycb:gelatin_box", ycb_dir=ycb_dir, cache_dir=tmp_path)
    assert asset.kind == "ycb" and asset.name == "ycb:gelatin_box"
    assert asset.mass == pytest.approx(0.097) and "training" in asset.sets
    assert not asset.watertight and asset.sdf_source != "mesh"
    assert asset.sdf_mesh.is_watertight and asset.sdf_mesh.volume > 0
    assert any(asset.sdf_source.replace("_", " ") in str(w.message) for w in caught)
    # z-up after the glTF rotation: lying flat, 3.0 cm tall; the other sides 7.3 x 8.9 cm
    assert asset.extents[2] == pytest.approx(0.030, abs=2e-3)
    np.testing.assert_allclose(footprint(asset.mesh.vertices), [0.073, 0.089], atol=2e-3)
    np.testing.assert_allclose(asset.sdf_mesh.center_mass, 0.0, atol=1e-6)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        same = load_object("ycb:009_gelatin_box", ycb_dir=ycb_dir, cache_dir=tmp_path)
    np.testing.assert_allclose(same.mesh.vertices, asset.mesh.vertices)
    # the scan simulates: it rests still on the table in its eval pose
    _, _, model = table_model(asset)
    data = mujoco.MjData(model)
    data.qpos[:7] = np.concatenate([asset.rest_position(asset.eval_quat), asset.eval_quat])
    start = data.qpos[:3].copy()
    mujoco.mj_step(model, data, nstep=1000)
    assert np.linalg.norm(data.qpos[:3] - start) < 1e-3


def test_ycb_official_layout_and_errors(ycb_dir, tmp_path):
    official = tmp_path / "ycb" / "009_gelatin_box" / "google_16k"
    official.mkdir(parents=True)
    source = trimesh.load(ycb_dir / "009_gelatin_box_textured.gltf", force="mesh")
    trimesh.Trimesh(source.vertices, source.faces).export(official / "textured.obj")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        asset = load_object("ycb:gelatin_box", ycb_dir=tmp_path / "ycb", cache_dir=tmp_path)
    assert asset.mass == pytest.approx(0.097) and asset.kind == "ycb"
    with pytest.raises(UnknownNameError, match="'teapot'.*gelatin_box"):
        load_object("ycb:teapot", ycb_dir=tmp_path / "ycb")
    with pytest.raises(AssetError, match="no_such_folder"):
        load_object("ycb:gelatin_box", ycb_dir=tmp_path / "no_such_folder")


def test_large_visual_mesh_is_decimated():
    from dexgrasp_env.objects.mjcf import VISUAL_MAX_FACES, visual_mesh

    fine = trimesh.creation.icosphere(subdivisions=6, radius=0.05)  # 81,920 faces
    coarse = visual_mesh(fine)
    assert 0 < len(coarse.faces) <= VISUAL_MAX_FACES
    assert np.abs(np.linalg.norm(coarse.vertices, axis=1) - 0.05).max() < 2e-3
