"""Certified records through the real generator: worker counts, and an independent re-check.

One small certified run (gelatin box and sugar box, one rest pose each, 64 points, at most 4
records per pose) is made with 1 worker and again with 2 (spawned processes, one pose task
each). The two must write the same records, bit for bit.

The records of the 1-worker run are then checked without the generator's code (neither its
kinematics, nor its probe, nor its solvers): MuJoCo places the hand at each record's ``q`` and
the object at its rest pose, and its own collision pass and site positions give the pad
contacts; ``scipy.optimize.linprog`` then decides, for every load case the certificate claims
(the lift and DexGraspBench's six 1 N pushes), whether reactions exist that keep the stored
squeeze plus the reaction inside each contact's friction cone (a 16-sided pyramid inscribed in
the simulator's cone, which contains the certificate's own square pyramid at 0.9 of the
friction) with normal forces at most ``squeeze_max``.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pyarrow.parquet as pq
import pytest
from scipy.optimize import linprog

from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.io.shards import list_shards
from dexgrasp_dataset.run.generation import generate
from dexgrasp_env.hand.layout import GRASP_FINGERS
from dexgrasp_env.objects import load_object
from dexgrasp_env.sim.physics import Physics
from dexgrasp_env.sim.scene import SceneConfig, build_scene

CONFIG = GenerateConfig(rest_poses=1, points=64, max_grasps_per_pose=4, seed=0)
OBJECTS = "gelatin_box,sugar_box"
EDGES = 16  # sides of the pyramid inscribed in each friction cone


def _shards(out) -> dict[str, list[dict]]:
    return {p.name: pq.read_table(p).to_pylist() for p in list_shards(out)}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    out = {}
    for workers in (1, 2):
        root = tmp_path_factory.mktemp(f"workers{workers}") / "grasps"
        summary = generate(OBJECTS, root, CONFIG, workers=workers, progress=False)
        assert not summary.failures, summary.failures
        out[workers] = _shards(root)
    rows = [r for shard in out[1].values() for r in shard]
    assert len(out[1]) >= 2 and len(rows) >= 4, "too few certified records to test"
    assert all(r["certified"] for r in rows)
    return out


def test_one_and_two_workers_write_the_same_certified_records(runs):
    one, two = runs[1], runs[2]
    assert sorted(one) == sorted(two)
    for name in one:  # repr compares floats exactly (NaN as equal)
        assert repr(one[name]) == repr(two[name]), f"{name} differs between 1 and 2 workers"


def _mujoco_pads(phys: Physics, q: np.ndarray, pose: np.ndarray):
    """MuJoCo's own view of the record: the deepest contact of each grasping pad geom with the
    object (point, the object's outward normal, depth), the pad sites, and whether any other hand
    geom touches the object or the table."""
    m, d = phys.model, phys.data
    d.qpos[:] = m.qpos0
    d.qpos[phys.index.object_qpos] = pose
    d.qpos[phys.index.hand_qpos] = q
    mujoco.mj_forward(m, d)
    obj = {g for g in range(m.ngeom) if m.geom_bodyid[g] == phys.index.object_body}
    pads = [m.geom(f"{f}_tip").id for f in GRASP_FINGERS]
    hand = set(np.flatnonzero(phys.index.masks["hand"]))
    table = set(np.flatnonzero(phys.index.masks["table"]))
    deepest: dict[int, tuple[float, np.ndarray, np.ndarray]] = {}
    other = False
    for c in d.contact[:d.ncon]:
        g1, g2 = int(c.geom1), int(c.geom2)
        h = g1 if g1 in hand else g2 if g2 in hand else None
        if h is None or c.dist >= 0:
            continue
        rest = g2 if h == g1 else g1
        if h in pads and rest in obj:
            if h not in deepest or c.dist < deepest[h][0]:
                normal = np.array(c.frame[:3]) * (1.0 if g1 in obj else -1.0)
                deepest[h] = (float(c.dist), np.array(c.pos), normal)
        elif rest in obj or rest in table:
            other = True
    assert set(deepest) == set(pads), "a grasping pad does not touch the object in MuJoCo"
    points = np.array([deepest[g][1] for g in pads])
    normals = np.array([deepest[g][2] for g in pads])
    depths = np.array([-deepest[g][0] for g in pads])
    sites = np.array([d.site_xpos[m.site(f"{f}_pad").id] for f in GRASP_FINGERS])
    com = d.xipos[phys.index.object_body].copy()
    mass = float(m.body_mass[phys.index.object_body])
    return points, normals, depths, sites, com, mass, other


def _tangents(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    a = np.array([1.0, 0, 0]) if abs(n[0]) < 0.9 else np.array([0, 1.0, 0])
    t1 = np.cross(n, a)
    t1 /= np.linalg.norm(t1)
    return t1, np.cross(n, t1)


def _carries(points, normals, forces, com, load, mu, squeeze_max) -> bool:
    """linprog: reactions d (3, 3) with sum d = -F, sum (p - com) x d = -M (``load`` = (F, M) on
    the object), each ``f + d`` inside the EDGES-sided pyramid inscribed in the cone of ``mu``
    and its normal force (pushing into the object) at most ``squeeze_max``."""
    a_eq = np.zeros((6, 9))
    for i in range(3):
        a_eq[:3, 3 * i:3 * i + 3] = np.eye(3)
        r = points[i] - com
        a_eq[3:, 3 * i:3 * i + 3] = np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])
    b_eq = -np.asarray(load, float)
    rows, rhs = [], []
    half = np.cos(np.pi / EDGES)
    for i in range(3):
        inward = -normals[i]  # the hand pushes into the object: total . inward >= 0
        t1, t2 = _tangents(inward)
        for k in range(EDGES):  # t_k . total <= mu cos(pi/E) inward . total
            ang = 2 * np.pi * (k + 0.5) / EDGES
            tk = np.cos(ang) * t1 + np.sin(ang) * t2
            row = np.zeros(9)
            row[3 * i:3 * i + 3] = tk - mu * half * inward
            rows.append(row)
            rhs.append(-(tk - mu * half * inward) @ forces[i])
        row = np.zeros(9)
        row[3 * i:3 * i + 3] = inward
        rows.append(row)  # inward . total <= squeeze_max
        rhs.append(squeeze_max - inward @ forces[i])
    res = linprog(np.zeros(9), A_ub=np.array(rows), b_ub=np.array(rhs), A_eq=a_eq, b_eq=b_eq,
                  bounds=[(None, None)] * 9, method="highs")
    return res.status == 0


def test_certified_records_hold_in_mujocos_geometry_and_an_independent_lp(runs):
    cert = CONFIG.certificate
    checked = 0
    for shard in runs[1].values():
        name = shard[0]["object"]
        asset = load_object(name)
        phys = Physics(build_scene(asset, SceneConfig()))
        for r in shard:
            q = np.asarray(r["q"], float)
            pose = np.asarray(r["rest_pose"], float)
            pose[3:] /= np.linalg.norm(pose[3:])
            points, normals, depths, sites, com, mass, other = _mujoco_pads(phys, q, pose)
            tag = f"{name} row {checked}"
            assert not other, f"{tag}: a hand geom other than the pads touches object or table"
            # the stored pad frames are MuJoCo's (to float32 rounding)
            np.testing.assert_allclose(points, np.reshape(r["pad_contacts"], (3, 3)), atol=1e-5)
            np.testing.assert_allclose(normals, np.reshape(r["pad_normals"], (3, 3)), atol=1e-4)
            np.testing.assert_allclose(depths, r["pad_depths"], atol=1e-6)
            lo, hi = cert.pad_penetration
            assert np.all((depths >= lo - 1e-6) & (depths <= hi + 1e-6)), (tag, depths)
            # MuJoCo's pad sites sit at the planned contacts pushed in by pad_depth (the IK claim)
            targets = (np.reshape(r["contacts"], (3, 3))
                       - CONFIG.pad_depth * np.reshape(r["normals"], (3, 3)))
            assert np.linalg.norm(sites - targets, axis=1).max() <= CONFIG.ik_tol + 1e-5, tag
            forces = np.reshape(r["forces"], (3, 3)).astype(float)
            # the squeeze: in equilibrium and pressing with at least squeeze_min along every normal
            scale = np.abs(forces).sum()
            assert np.linalg.norm(forces.sum(0)) <= 1e-4 * scale, tag
            moment = sum(np.cross(p - com, f) for p, f in zip(points, forces))
            assert np.linalg.norm(moment) <= 1e-4 * scale, tag  # N m, at 1e-3 x 0.1 m
            assert np.all(-(forces * normals).sum(1) >= cert.squeeze_min * (1 - 1e-4)), tag
            # every load case, with reactions found by linprog inside the simulators' cones; the
            # payload is the object's mass, at most the run's max_payload_kg
            weight = cert.load_factor * CONFIG.payload_kg(mass) * (cert.gravity + cert.lift_accel)
            lift = np.r_[0.0, 0.0, -weight, 0.0, 0.0, 0.0]
            assert _carries(points, normals, forces, com, lift, cert.default_friction, cert.squeeze_max), \
                f"{tag}: the lift load ({weight:.2f} N) cannot be carried"
            push = cert.load_factor * cert.dexgraspbench_mass * cert.push_accel
            for axis in range(3):
                for sign in (1.0, -1.0):
                    load = np.zeros(6)
                    load[axis] = sign * push
                    assert _carries(points, normals, forces, com, load,
                                    cert.dexgraspbench_friction, cert.squeeze_max), \
                        f"{tag}: DexGraspBench's push {sign * push:+.1f} N along axis {axis}"
            checked += 1
    assert checked >= 4


def test_the_lp_rejects_what_it_should():
    """The independent LP is not vacuous. A thumb-against-two-fingers pinch (6 N) carries 1 N
    along its faces with friction 0.6, not without friction, not 40 N (the normal forces are
    capped at 15 N), and not a 30 N push along its axis."""
    points = np.array([[0.03, 0, 0], [-0.03, 0.01, 0], [-0.03, -0.01, 0]])
    normals = np.array([[1.0, 0, 0], [-1.0, 0, 0], [-1.0, 0, 0]])
    forces = np.array([[-6.0, 0, 0], [3.0, 0, 0], [3.0, 0, 0]])
    com = np.zeros(3)
    up = np.r_[0, 0, -1.0, 0, 0, 0]
    assert _carries(points, normals, forces, com, up, 0.6, 15.0)
    assert not _carries(points, normals, forces, com, up, 1e-6, 15.0)
    assert not _carries(points, normals, forces, com, np.r_[0, 0, -40.0, 0, 0, 0], 0.6, 15.0)
    assert not _carries(points, normals, forces, com, np.r_[30.0, 0, 0, 0, 0, 0], 0.6, 15.0)
