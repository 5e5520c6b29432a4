"""DexGraspBench export: file names, object folders, and the meaning of the three hand poses.

The hand poses are checked through an independent forward kinematics of a DexGraspBench-style
chain: the exported root pose, then the palm mounted with ``quat="0 1 0 1"`` (written here, not
taken from the exporter), then the palm-to-pad transforms of our MJCF evaluated by MuJoCo.
"""

from __future__ import annotations

import json
from pathlib import Path

import mujoco
import numpy as np
import pyarrow.parquet as pq
import pytest
import torch
import trimesh

from conftest import TINY
from dgb_chain import MenagerieChain, SceneCheck, object_frame
from dexgrasp_dataset.caches import cached_asset, cached_model
from dexgrasp_dataset.io.export import export_dexgraspbench
from dexgrasp_dataset.io.shards import list_shards
from dexgrasp_env.execution.bench import planned_squeeze
from dexgrasp_env.execution.config import ExecutionConfig
from dexgrasp_env.grasp import signed_distance
from dexgrasp_env.hand.layout import GRASP_FINGERS
from dexgrasp_env.hand.pose import palm_rotation_from_q
from dexgrasp_env.kinematics import HandKinematics
from dexgrasp_env.rotations import mat_to_quat, quat_to_mat
from dexgrasp_env.sim.physics import Physics

KEYS = {"obj_path", "obj_scale", "obj_pose", "pregrasp_qpos", "grasp_qpos", "squeeze_qpos"}
SURFACE_TOL = 1.0e-3  # m: |signed distance| of each grasping pad capsule at grasp_qpos
FORCE = 3.0  # N: the squeeze's mean normal force in these tests


def _export(data: Path, root: Path, **kw):
    summary = export_dexgraspbench(data, root / "grasps", squeeze_force=FORCE, **kw)
    grasps = {str(p.relative_to(root / "grasps")): np.load(p, allow_pickle=True).item()
              for p in sorted((root / "grasps").glob("**/*.npy"))}
    return summary, grasps


@pytest.fixture(scope="module")
def exported(tiny_dataset, tmp_path_factory):
    """(dataset dir, grasp dir, objects dir, summary, {relative path: grasp dict}, records)."""
    data, _ = tiny_dataset
    root = tmp_path_factory.mktemp("dgb")
    summary, grasps = _export(data, root, use_record_pregrasp=True)
    records = {}
    for shard in list_shards(data):
        t = pq.read_table(shard).to_pylist()
        for row, r in enumerate(t):
            records[f"sugar_box/sugar_box-{r['rest_pose_index']:02d}-{row:05d}.npy"] = r
    return data, root / "grasps", root / "grasps_objects", summary, grasps, records


@pytest.fixture(scope="module")
def computed_pregrasps(tiny_dataset, tmp_path_factory):
    """{relative path: grasp dict} of an export that ignores the records' own ``pregrasp_q``."""
    return _export(tiny_dataset[0], tmp_path_factory.mktemp("dgb_pre"), use_record_pregrasp=False)[1]


def test_file_names_and_keys(exported) -> None:
    _, grasp_dir, objects_dir, summary, grasps, records = exported
    assert set(grasps) == set(records) and summary.files == len(records) >= 4
    for g in grasps.values():
        assert set(g) == KEYS and g["obj_scale"] == 1.0
        assert Path(g["obj_path"]).is_absolute() and Path(g["obj_path"]).parent == objects_dir
        for key in ("pregrasp_qpos", "grasp_qpos", "squeeze_qpos"):
            assert g[key].shape == (23,) and g[key].dtype == np.float64
            np.testing.assert_allclose(np.linalg.norm(g[key][3:7]), 1.0, atol=1e-9)
    assert not list(objects_dir.glob("**/*.npy"))
    assert grasp_dir not in objects_dir.parents


def test_object_folder_mass_density_scale_rule(exported) -> None:
    """m / (rho s^3) is the volume of the pieces, so DexGraspBench's density rescale gives a
    MuJoCo body of exactly its 0.1 kg; the pieces are the asset's convex parts."""
    _, _, objects_dir, _, grasps, _ = exported
    folder = Path(next(iter(grasps.values()))["obj_path"])
    info = json.loads((folder / "info" / "simplified.json").read_text())
    asset = cached_asset("sugar_box", TINY.mesh_density)
    assert info["mass"] == pytest.approx(asset.mass, rel=1e-12)
    files = sorted((folder / "urdf" / "meshes").iterdir())
    assert len(files) == len(asset.collision_parts) and all(f.suffix == ".obj" for f in files)
    pieces = [trimesh.load(f, force="mesh") for f in files]
    volume = sum(p.volume for p in pieces)
    assert info["mass"] / (info["density"] * info["scale"] ** 3) == pytest.approx(volume, rel=1e-6)
    assert volume == pytest.approx(asset.mesh.volume, rel=0.02)
    for p in pieces:
        assert p.volume == pytest.approx(p.convex_hull.volume, rel=1e-6)
    spec = mujoco.MjSpec()  # what DexGraspBench builds: density = 0.1 / (m / (rho s^3))
    body = spec.worldbody.add_body(name="object")
    body.add_freejoint()
    for f in files:
        spec.add_mesh(name=f.stem, file=str(f))
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname=f.stem,
                      density=0.1 * info["density"] * info["scale"] ** 3 / info["mass"])
    assert spec.compile().body("object").mass[0] == pytest.approx(0.1, rel=1e-4)


def test_root_pose_reproduces_our_pads(exported) -> None:
    """Root pose + the palm mount + MuJoCo FK put the palm and the ring pad (which the export
    leaves alone) exactly where our FK of the record's wrist puts them: with the palm pose
    written as the root pose they land about 20 cm off."""
    _, _, _, _, grasps, records = exported
    kin, chain = HandKinematics(), MenagerieChain()
    for rel, g in grasps.items():
        q = np.asarray(records[rel]["q"], float)
        for key in ("grasp_qpos", "squeeze_qpos", "pregrasp_qpos"):
            if key != "pregrasp_qpos":  # the wrist stays at the record's
                ours = kin.fingertips(torch.as_tensor(np.r_[q[:6], g[key][7:]])[None])[0].numpy()
                np.testing.assert_allclose(chain.pads(g[key]), ours, atol=1e-6)
                np.testing.assert_allclose(chain.palm_rotation(g[key]), palm_rotation_from_q(q),
                                           atol=1e-9)
        np.testing.assert_allclose(g["grasp_qpos"][7:][8:12], q[6:][8:12], atol=1e-9)  # ring


def test_pads_touch_the_surface_at_grasp(exported) -> None:
    """Each grasping pad CAPSULE (not its site) at grasp_qpos lies within SURFACE_TOL of the
    object surface (exact mesh signed distance along the capsule axis minus its radius), where
    the record's q buries it; and it touches near the record's planned contact."""
    _, _, _, _, grasps, records = exported
    asset, chain = cached_asset("sugar_box", TINY.mesh_density), MenagerieChain()
    record_depths = []
    for rel, g in grasps.items():
        rec = records[rel]
        q_rec = np.r_[g["grasp_qpos"][:7], np.asarray(rec["q"], float)[6:]]
        contacts = np.asarray(rec["contacts"], float).reshape(3, 3)
        for i, f in enumerate(GRASP_FINGERS):
            for qpos, out in ((g["grasp_qpos"], None), (q_rec, record_depths)):
                pts, radius = chain.capsule_points(qpos, f)
                sd = signed_distance(object_frame(pts, g["obj_pose"]), asset.sdf_mesh)
                d = float(sd.min()) - radius
                if out is None:
                    assert abs(d) <= SURFACE_TOL, (rel, f, d)
                    tip = pts[np.argmin(sd)]
                    assert np.linalg.norm(tip - contacts[i]) < 0.02, (rel, f)
                else:
                    out.append(d)
    assert np.median(record_depths) < -2 * SURFACE_TOL  # the move to the surface was needed


def test_squeeze_is_grasp_plus_jt_f_over_kp(exported) -> None:
    """squeeze - grasp = J^T f / kp (5) on every joint not clipped at a limit, with J a finite-
    difference pad Jacobian and f the record's forces scaled to FORCE N mean normal force; and
    the squeeze targets lie deeper inside the object along the normals than the grasp pads."""
    _, _, _, _, grasps, records = exported
    kin, chain = HandKinematics(), MenagerieChain()
    lo, hi = kin.lower.numpy()[6:], kin.upper.numpy()[6:]
    depth = []
    for rel, g in grasps.items():
        rec = records[rel]
        q = np.r_[np.asarray(rec["q"], float)[:6], g["grasp_qpos"][7:]]
        n = np.asarray(rec["normals"], float).reshape(3, 3)
        f = np.asarray(rec["forces"], float).reshape(3, 3)
        f = f * FORCE / np.mean(-np.sum(f * n, axis=1))
        jac = np.zeros((3, 3, 16))
        for j in range(16):
            dq = np.zeros(22)
            dq[6 + j] = 1e-6
            hi_p, lo_p = (kin.fingertips(torch.as_tensor(q + s * dq)[None])[0, [3, 0, 1]].numpy()
                          for s in (1.0, -1.0))
            jac[:, :, j] = (hi_p - lo_p) / 2e-6
        expect = g["grasp_qpos"][7:] + np.einsum("kij,ki->j", jac, f) / 5.0
        free = (expect > lo) & (expect < hi)
        np.testing.assert_allclose(g["squeeze_qpos"][7:][free], expect[free], atol=1e-6)
        np.testing.assert_allclose(g["squeeze_qpos"][7:][~free], np.clip(expect, lo, hi)[~free])
        push = chain.pads(g["squeeze_qpos"])[[3, 0, 1]] - chain.pads(g["grasp_qpos"])[[3, 0, 1]]
        depth.append(-np.sum(push * n, axis=1))
    depth = np.array(depth)
    assert (depth.sum(axis=1) > 1e-3).all() and np.mean(depth > 0) > 0.9, depth


def test_pregrasp_is_the_records_own_where_its_path_is_clear(exported, computed_pregrasps) -> None:
    """A record's own ``pregrasp_q`` is exported as it is where the straight path from it to the
    grasp stays within 1 mm of object and table; elsewhere the computed pre-grasp is."""
    _, _, _, summary, grasps, records = exported
    chain, kin, scene = MenagerieChain(), HandKinematics(), SceneCheck()
    own = 0
    for rel, g in grasps.items():
        pre = records[rel].get("pregrasp_q")
        clear = pre is not None and bool(np.all(np.isfinite(pre)))
        if clear:
            pre = np.asarray(pre, float)
            qpos = np.r_[pre[:3], mat_to_quat(palm_rotation_from_q(pre) @ chain.r_delta.T), pre[6:]]
            qpos[2] += g["grasp_qpos"][2] - np.asarray(records[rel]["q"])[2]  # the floor shift
            path = [qpos + s * (g["grasp_qpos"] - qpos) for s in np.linspace(0.0, 0.95, 20)]
            clear = all(max(scene.depths(p, g["obj_pose"])) <= 1e-3 for p in path)
        if clear:
            own += 1
            np.testing.assert_allclose(chain.palm_rotation(g["pregrasp_qpos"]),
                                       palm_rotation_from_q(pre), atol=1e-6)
            np.testing.assert_allclose(chain.pads(g["pregrasp_qpos"]),
                                       kin.fingertips(torch.as_tensor(pre)[None])[0].numpy(), atol=1e-5)
        else:
            np.testing.assert_array_equal(g["pregrasp_qpos"], computed_pregrasps[rel]["pregrasp_qpos"])
    assert summary.pregrasp_from_record == own


@pytest.mark.parametrize("source", ["record", "computed"])
def test_pregrasp_clear_of_object_and_table(exported, computed_pregrasps, source) -> None:
    """At pregrasp_qpos no hand geom penetrates the object deeper than 1 cm (DexGraspBench's
    reject) or the table at all, every pad capsule is outside the object, the wrist stands backed
    off from the grasp, and the straight path to the grasp (how DexGraspBench moves: root pose and
    finger targets together) stays within 1 mm of object and table: for the export as written
    (records' own pre-grasps where usable) and for the computed pre-grasps alone."""
    _, _, _, _, grasps, _ = exported
    grasps = grasps if source == "record" else computed_pregrasps
    chain, scene = MenagerieChain(), SceneCheck()
    asset = cached_asset("sugar_box", TINY.mesh_density)
    for rel, g in grasps.items():
        pre, grasp = g["pregrasp_qpos"], g["grasp_qpos"]
        assert np.linalg.norm(pre[:3] - grasp[:3]) > 0.03
        for f in GRASP_FINGERS:
            pts, radius = chain.capsule_points(pre, f)
            assert signed_distance(object_frame(pts, g["obj_pose"]), asset.sdf_mesh).min() > radius
        obj, table = scene.depths(pre, g["obj_pose"])
        assert obj < 0.01 and table == 0.0, (rel, obj, table)
        np.testing.assert_allclose(pre[3:7], grasp[3:7], atol=1e-6)  # a pure translation
        for s in np.linspace(0.0, 0.95, 20):
            depth = scene.depths(pre + s * (grasp - pre), g["obj_pose"])
            assert max(depth) <= 1e-3, (rel, s, depth)
        low = min((p @ quat_to_mat(g["obj_pose"][3:])[2]).min() for p in asset.collision_parts)
        assert g["obj_pose"][2] + low == pytest.approx(0.0, abs=1e-9)  # on the floor z = 0


def test_cli_writes_the_same_files(tiny_dataset, computed_pregrasps, tmp_path: Path) -> None:
    """``dexgrasp-dataset export-dexgraspbench DIR OUT --squeeze-force N --pregrasp computed
    --objects-dir D`` writes what the Python call does, with the object folders in D."""
    from dexgrasp_dataset.run.cli import main

    out, objects = tmp_path / "grasps", tmp_path / "objects"
    assert main(["export-dexgraspbench", str(tiny_dataset[0]), str(out), "--squeeze-force",
                 str(FORCE), "--pregrasp", "computed", "--objects-dir", str(objects)]) == 0
    files = {str(p.relative_to(out)): p for p in out.glob("**/*.npy")}
    assert set(files) == set(computed_pregrasps)
    for rel, path in files.items():
        g, ref = np.load(path, allow_pickle=True).item(), computed_pregrasps[rel]
        assert Path(g["obj_path"]).parent == objects.resolve()
        for key in ("obj_pose", "pregrasp_qpos", "grasp_qpos", "squeeze_qpos"):
            np.testing.assert_array_equal(g[key], ref[key])


def test_validate_under_dexgraspbench_replays_the_exported_grasp(tiny_dataset, computed_pregrasps):
    """``validate --physics dexgraspbench`` replays each record as the export writes it, so its
    verdicts compare with DexGraspBench's own on those files (before, it replayed the record's
    own q with the pads sunk in, its own pre-grasp and forces: another grasp than the evaluator
    judged; on 126 records of three objects its six_direction verdicts agreed with the
    evaluator's fc on 107, replaying the exported grasps on 116)."""
    from dexgrasp_dataset.io.dexgraspbench_hand import root_qpos
    from dexgrasp_dataset.run.replay_action import ExportedActions

    data, _ = tiny_dataset
    actions = ExportedActions("sugar_box", "builtin", "default", 500.0, squeeze_force=FORCE)
    phys = Physics(cached_model("sugar_box", 500.0, "builtin", "dexgraspbench"))
    for shard in list_shards(data)[:2]:
        cols = pq.read_table(shard).to_pydict()
        for row in (0, len(cols["q"]) - 1):
            name = f"sugar_box/sugar_box-{cols['rest_pose_index'][row]:02d}-{row:05d}.npy"
            grasp, action = computed_pregrasps[name], actions(cols, row)
            np.testing.assert_allclose(root_qpos(action["q"]), grasp["grasp_qpos"], atol=1e-6)
            np.testing.assert_allclose(root_qpos(action["pregrasp_q"]), grasp["pregrasp_qpos"],
                                       atol=1e-6)
            phys.data.qpos[phys.index.object_qpos] = cols["rest_pose"][row]
            phys.set_hand_q(action["q"].astype(float))
            squeeze = planned_squeeze(phys, action["q"].astype(float), action["contact_forces"],
                                      ExecutionConfig().for_preset("dexgraspbench"))[0]
            np.testing.assert_allclose(root_qpos(squeeze), grasp["squeeze_qpos"], atol=1e-4)
