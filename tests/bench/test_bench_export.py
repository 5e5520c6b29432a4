"""--export-dexgraspbench: every executed plan as a DexGraspBench grasp file."""

from __future__ import annotations

import json

import numpy as np
from dexgrasp_agents.benchmark import ObjectSpec, run_benchmark
from dexgrasp_agents.benchmark.export import objects_dir, surface_normals
from dexgrasp_agents.benchmark.report.diversity import _pad_sites


def test_every_executed_plan_is_exported(tmp_path):
    export = tmp_path / "dgb"
    result = run_benchmark("hardcoded", "sugar_box,soda_can", 1, out_dir=tmp_path / "run",
                           export_dir=export, point_cloud="surface", n_points=256, render=False,
                           progress=False, report=False)
    assert all(t.export and t.export_error is None for t in result.trials)
    files = sorted(export.rglob("*.npy"))
    assert [f.relative_to(export).as_posix() for f in files] == sorted(t.export for t in result.trials)
    for t, f in zip(result.trials, [export / t.export for t in result.trials]):
        g = np.load(f, allow_pickle=True).item()
        assert set(g) == {"obj_path", "obj_scale", "obj_pose", "pregrasp_qpos", "grasp_qpos",
                          "squeeze_qpos"}
        assert all(np.asarray(g[k]).shape == (23,) and np.isfinite(g[k]).all()
                   for k in ("pregrasp_qpos", "grasp_qpos", "squeeze_qpos"))
        info = json.loads((objects_dir(export) / t.object / "info" / "simplified.json").read_text())
        assert g["obj_path"] == str(objects_dir(export) / t.object) and info["object"] == t.object
        # heights relative to the object's lowest point; our table top is z = 0 too, so the
        # settled object moves by its contact penetration only
        assert abs(g["obj_pose"][2] - t.info["initial_object_pose"][2]) < 1e-3
        # the squeeze target closes the fingers further than the contact pose (default squeeze)
        assert np.linalg.norm(g["squeeze_qpos"][7:] - g["grasp_qpos"][7:]) > 1e-3
    trial_files = list((tmp_path / "run" / "trials").rglob("*.json"))
    assert all(json.loads(p.read_text())["result"]["export"] for p in trial_files)


def test_filled_normals_point_out_of_the_object():
    spec = ObjectSpec("sugar_box", "seen")
    result = run_benchmark("hardcoded", "sugar_box", 1, point_cloud="surface", n_points=256,
                           render=False, progress=False)
    t = result.trials[0]
    pose = np.asarray(t.info["initial_object_pose"])
    q = np.asarray(t.plan["q"])
    normals = surface_normals(spec, q, pose)
    pads = _pad_sites(q)
    assert np.allclose(np.linalg.norm(normals, axis=1), 1.0)
    # the tripod pinches the box's faces: each normal points from the box centre to its pad
    assert np.all(np.sum(normals * (pads - pose[:3]), axis=1) > 0)
    assert np.all(np.abs(normals[:, 2]) < 0.2)  # side faces, not the top
