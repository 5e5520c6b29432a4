"""A folder of mesh files is an object set: names, masses (masses.json or density), trials."""

from __future__ import annotations

import json

import pytest
import trimesh
from dexgrasp_agents.benchmark import resolve_object_specs, run_benchmark

from dexgrasp_env.errors import AssetError


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    root = tmp_path_factory.mktemp("meshes") / "heldout"
    root.mkdir()
    trimesh.creation.box((0.05, 0.07, 0.12)).export(root / "tall_box.stl")
    trimesh.creation.cylinder(radius=0.033, height=0.10, sections=32).export(root / "can.obj")
    (root / "notes.txt").write_text("not a mesh")
    (root / "masses.json").write_text(json.dumps({"can": 0.25}))
    return root


def test_folder_objects_with_masses_and_density(folder):
    specs = resolve_object_specs(f"{folder},sugar_box", default_density=400.0)
    assert [s.name for s in specs] == ["can", "tall_box", "sugar_box"]
    can, box, sugar = specs
    assert can.category == box.category == "heldout" and sugar.category == "seen"
    assert (can.mass, can.mass_source) == (0.25, "masses.json")
    assert box.mass == pytest.approx(400.0 * 0.05 * 0.07 * 0.12, rel=1e-6)
    assert box.mass_source == "density 400 kg/m^3"
    assert box.load_asset().mass == pytest.approx(box.mass)


def test_bad_folders_are_named(folder, tmp_path):
    with pytest.raises(AssetError, match="holds no mesh file"):
        resolve_object_specs(str(tmp_path))
    bad = tmp_path / "bad"
    bad.mkdir()
    trimesh.creation.box((0.05, 0.05, 0.05)).export(bad / "cube.stl")
    (bad / "masses.json").write_text(json.dumps({"cube": -1}))
    with pytest.raises(AssetError, match="mass of 'cube' must be a finite number > 0 kg, got -1"):
        resolve_object_specs(str(bad))
    (bad / "masses.json").write_text(json.dumps({"sphere": 0.1}))
    with pytest.raises(AssetError, match="names 'sphere', which is no mesh file there; valid names: cube"):
        resolve_object_specs(str(bad))


def test_folder_objects_run_as_a_set(folder):
    result = run_benchmark("hardcoded", str(folder), 1, point_cloud="surface", n_points=256,
                           render=False, progress=False)
    assert result.objects() == ["can", "tall_box"] and result.categories() == ["heldout"]
    assert all(t.info.get("sim_steps", 0) > 0 and t.error is None for t in result.trials)
