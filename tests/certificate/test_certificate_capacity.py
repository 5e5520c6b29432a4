"""The simulated payload capacity and the support check: they answer what the simulator says.

The capacity of a certified record must grow when the fingers get stronger and vanish when the
pads no longer touch the object; a pad that rests where the observed cloud shows nothing must not
be certified.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import trimesh
import pyarrow.parquet as pq
from certified_records import CONFIG, certified_plan

from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.io.shards import list_shards
from dexgrasp_dataset.run.generation import generate
from dexgrasp_env import GraspPlan
from dexgrasp_env.certificate import CertificateConfig, Certifier
from dexgrasp_env.certificate.capacity import CapacityProbe, bisect_capacity
from dexgrasp_env.objects import load_object

LADDER = (0.05, 0.1, 0.2, 0.35, 0.5, 0.7, 1.0, 1.4, 2.0, 2.8)


@pytest.mark.parametrize("limit, expected", [(0.37, 0.35), (0.01, 0.0), (5.0, 2.8), (0.05, 0.05)])
@pytest.mark.parametrize("first", [None, 0.05, 1.0, 2.8])
def test_bisection_finds_the_largest_level_that_holds(limit, expected, first):
    tested = []

    def holds(m):
        tested.append(m)
        return m <= limit

    found = bisect_capacity(LADDER, holds, first)
    assert found.kg == expected
    assert len(tested) == len(set(tested)) <= 5  # log2(10) + the first guess
    assert all(found.tested[m] == (m <= limit) for m in found.tested)


def _probe(rows: dict, dz: float = 0.0) -> tuple[CapacityProbe, np.ndarray]:
    pose = np.asarray(rows["rest_pose"][0], float).copy()
    return CapacityProbe(load_object("gelatin_box"), pose + np.r_[0.0, 0.0, dz, 0, 0, 0, 0]), pose


@pytest.fixture(scope="module")
def sugar_plans(tmp_path_factory):
    """Kinematic records of the sugar box (uncertified, no simulation), completed by the
    certificate's squeeze and pre-grasp; those that pass every check before the capacity."""
    out = tmp_path_factory.mktemp("sugar")
    generate("sugar_box", out, GenerateConfig(rest_poses=1, points=96, max_grasps_per_pose=10,
                                              seed=0, certify=False, certificates=False),
             workers=1, progress=False)
    rows = pq.read_table(list_shards(out)[0]).to_pydict()
    asset, pose = load_object("sugar_box"), np.asarray(rows["rest_pose"][0], float)
    cert = Certifier(asset, pose)
    plans = [cert.prepare(GraspPlan(q=np.asarray(rows["q"][k], float),
                                    contacts=np.asarray(rows["contacts"][k]).reshape(3, 3),
                                    normals=np.asarray(rows["normals"][k]).reshape(3, 3)),
                          simulate=False) for k in range(len(rows["q"]))]
    plans = [p for p in plans if p.certificate.failed == ("capacity",)]
    assert len(plans) >= 4, "too few sugar-box records pass the checks before the capacity"
    return asset, pose, plans[:5]


def test_capacity_rises_with_the_finger_torque_limit(sugar_plans):
    """The executor squeezes up to the finger servos' force range: a stronger hand (the range
    doubled) holds more, a weaker one (halved) no more, grasp by grasp in the main. (Measured on
    these five records: sums 1.1, 1.1 and 2.25 kg at 0.5, 1 and 2x; one capacity in 1.0 -> 0.5
    moves either way, the formation's noise, so halving is asserted as "not more".)"""
    asset, pose, plans = sugar_plans
    capacity = {}
    for scale in (0.5, 1.0, 2.0):
        probe = CapacityProbe(asset, pose)
        probe.model.actuator_forcerange[probe.physics.index.hand_act[6:]] *= scale
        capacity[scale] = np.array([probe.lift(p.q, p.forces, p.pregrasp, LADDER).kg for p in plans])
    assert capacity[0.5].sum() <= capacity[1.0].sum() < capacity[2.0].sum(), capacity
    rising = capacity[0.5] < capacity[2.0]
    assert rising.mean() >= 0.6, capacity


def test_capacity_is_zero_when_the_pads_leave_the_surface(certified):
    rows, _ = certified
    on, _ = _probe(rows)
    assert on.lift(*_args(rows, 0), LADDER).kg >= 0.1
    moved = CapacityProbe(load_object("gelatin_box"),
                          np.asarray(rows["rest_pose"][0], float) + np.r_[0.06, 0.0, 0.0, 0, 0, 0, 0])
    off = moved.lift(*_args(rows, 0), LADDER)
    assert off.kg == 0.0 and off.tested and not any(off.tested.values()), off


def _args(rows: dict, k: int):
    plan = certified_plan(rows, k)
    return plan.q, plan.forces, plan.pregrasp


def test_a_pad_where_the_cloud_shows_nothing_is_not_supported(certified):
    rows, _ = certified
    asset = load_object("gelatin_box")
    pose = np.asarray(rows["rest_pose"][0], float)
    plan = certified_plan(rows, 0)
    surface = _world_surface(asset, pose, 4000)
    full = Certifier(asset, pose, CONFIG.certificate, mass=asset.mass, cloud=surface)
    cert = full.certify(plan, simulate=False)
    assert "support" not in cert.failed and max(cert.support_gaps) <= 0.0  # surface at the pads
    contact = _pad_contacts(full, plan)[0]
    holed = surface[np.linalg.norm(surface - contact, axis=1) > 0.03]  # a 3 cm hole at the thumb
    cert = Certifier(asset, pose, CONFIG.certificate, mass=asset.mass, cloud=holed).certify(plan)
    assert "support" in cert.failed and not cert.certified
    assert cert.support_gaps[0] > CONFIG.certificate.support_gap


def _pad_contacts(certifier: Certifier, plan) -> np.ndarray:
    probe = certifier.probe.probe(plan.q)
    return np.stack([p.point for p in probe.pads])


def _world_surface(asset, pose: np.ndarray, n: int) -> np.ndarray:
    from dexgrasp_env.rotations import quat_to_mat

    points = trimesh.sample.sample_surface_even(asset.mesh, n, seed=0)[0]
    return points @ quat_to_mat(pose[3:]).T + pose[:3]


def test_the_hull_over_a_concavity_is_not_supported():
    """An L bracket's observed surface: the hull face that bridges the inner corner has the real
    surface 1-3 cm below it along its normal (a large support gap), while the hull's faces on
    the real faces have observed points on them (no gap), however sparse the cloud."""
    from dexgrasp_env.certificate.support import support_gaps
    from dexgrasp_env.objects.shapes.extra import box_union
    from scipy.spatial import cKDTree

    shape = box_union([((0.10, 0.04, 0.02), (0.0, 0.0, 0.0)), ((0.02, 0.04, 0.08), (0.04, 0.0, 0.02))])
    cloud = trimesh.sample.sample_surface_even(shape.mesh, 800, seed=1)[0]
    hull = trimesh.convex.convex_hull(cloud)
    tree = cKDTree(cloud)
    bridge = np.array([[-0.01, 0.0, 0.06]])  # the middle of the hull face over the inner corner
    normal = hull.face_normals[hull.nearest.on_surface(bridge)[2]]
    assert abs(hull.nearest.signed_distance(bridge)[0]) < 0.002 and not shape.mesh.contains(bridge)[0]
    cfg = CONFIG.certificate
    lateral, near, gap = cfg.support_lateral, cfg.support_near, cfg.support_gap
    assert support_gaps(tree, cloud, bridge, normal, lateral, near)[0] > 0.01
    # real faces: the hull's own faces there, sampled anywhere (contacts 2 mm inside, as MuJoCo's)
    pts, faces = trimesh.sample.sample_surface(hull, 400, seed=2)
    real = np.abs(shape.mesh.nearest.signed_distance(pts)) < 1e-4
    normals = hull.face_normals[faces[real]]
    gaps = support_gaps(tree, cloud, pts[real] - 0.002 * normals, normals, lateral, near)
    assert np.mean(gaps <= gap) > 0.97, np.quantile(gaps, [0.5, 0.9, 0.99])


def test_a_near_radius_beyond_the_wide_one_is_refused():
    from dexgrasp_env.errors import InvalidArgumentError

    with pytest.raises(InvalidArgumentError, match="support_near 0.02 m must not exceed support_lateral"):
        CertificateConfig(support_near=0.02)
    with pytest.raises(InvalidArgumentError, match="support_near"):
        CertificateConfig(support_near=-0.001)


def test_a_pad_on_unseen_surface_is_not_judged_by_the_far_wall_below_it():
    """A can whose cloud has a 9 mm hole around a pad's contact (a grazing camera view): the
    nearest points under the pad are on the far wall, 40 mm down, and do not count (deeper than
    ``NEAR_DEPTH``); the seen surface around the hole, at the contact's level, supports it."""
    from dexgrasp_env.certificate.support import support_gaps
    from scipy.spatial import cKDTree

    can = trimesh.creation.cylinder(radius=0.02, height=0.12, sections=64)
    surface = trimesh.sample.sample_surface_even(can, 3000, seed=0)[0]
    normal = np.array([[1.0, 0.0, 0.0]])
    contact = np.array([[0.02, 0.0, 0.0]]) - 0.002 * normal
    cloud = surface[np.linalg.norm(surface - contact, axis=1) > 0.009]
    cfg = CONFIG.certificate
    gap = support_gaps(cKDTree(cloud), cloud, contact, normal, cfg.support_lateral, cfg.support_near)[0]
    assert gap <= cfg.support_gap, gap
    far = (np.abs(cloud[:, 1]) < cfg.support_near) & (np.abs(cloud[:, 2]) < cfg.support_near)
    assert far.any() and cloud[far, 0].max() < -0.015  # the far wall under the pad: 38-42 mm down


@pytest.mark.parametrize("seed", [1, 2])
def test_the_hull_over_a_bottle_shoulder_is_not_supported_near_its_rim(seed):
    """A bottle's hull bridges the concave corner below its neck with a cone whose rims lie on
    the real surface. A pad on that cone within ``support_lateral`` of a rim has rim points at
    its own level in the wide radius, which alone passes most of the cone (the dev false
    positives of docs/certificate.md, "Support under the pad"); the points under the pad show
    the real surface below it. Real faces stay supported."""
    from dexgrasp_env.certificate.support import support_gaps
    from dexgrasp_env.objects.shapes.revolved import revolve
    from scipy.spatial import cKDTree

    shape = revolve([(0, 0), (0.04, 0), (0.04, 0.12), (0.012, 0.14), (0.012, 0.18), (0, 0.18)])
    cloud = trimesh.sample.sample_surface_even(shape.mesh, 1024, seed=seed)[0]
    hull, tree = trimesh.convex.convex_hull(cloud), cKDTree(cloud)
    pts, faces = trimesh.sample.sample_surface(hull, 3000, seed=seed)
    normals = hull.face_normals[faces]
    inside = shape.mesh.nearest.signed_distance(pts)  # m, positive inside the real bottle
    contacts = pts - 0.002 * normals  # MuJoCo's contact: half the pad's penetration inside
    cfg = CONFIG.certificate
    wide = support_gaps(tree, cloud, contacts, normals, cfg.support_lateral) <= cfg.support_gap
    gaps = support_gaps(tree, cloud, contacts, normals, cfg.support_lateral, cfg.support_near)
    air, real = inside < -0.006, np.abs(inside) < 1e-4  # >= 6 mm above the real surface; on it
    assert air.sum() > 200 and real.sum() > 1500
    assert np.mean(wide[air]) > 0.4  # the wide radius alone is fooled
    assert np.mean(gaps[air] <= cfg.support_gap) < 0.2  # 8-9.5% (seeds 1-3); the wide radius 52-59%
    assert np.mean(gaps[real] <= cfg.support_gap) > 0.97


def test_required_search_gives_the_bisection_verdict_with_one_simulation(sugar_plans):
    """The dataset's ``capacity_search="required"`` simulates only the required payload per
    protocol, and certifies exactly the plans the full bisection certifies (the verdict is
    capacity >= required either way); its capacities are the required payload or 0."""
    from dexgrasp_dataset.config import dataset_certificate

    asset, pose, plans = sugar_plans
    required = dataset_certificate()
    assert required.capacity_search == "required"
    bisect = replace(required, capacity_search="bisect")
    mass = 0.1  # kg: four of the five hold it through both protocols, one does not (measured)
    verdicts = {}
    for name, config in (("bisect", bisect), ("required", required)):
        cert = Certifier(asset, pose, config, mass=mass)
        certs = [cert.certify(p) for p in plans]
        verdicts[name] = [c.certified for c in certs]
        tested = [results for _, results in cert.capacity_probe()._memory.values()]
        if name == "required":
            need = cert.required_payload
            assert all(list(r) == [need] for r in tested), tested
            caps = [cert.certify(p) for p in plans]
            assert all(c.capacity_kg in (0.0, need) for c in caps)
        else:
            assert max(len(r) for r in tested) > 1, tested
    assert verdicts["bisect"] == verdicts["required"], verdicts
    assert 0 < sum(verdicts["required"]) < len(plans), verdicts


def test_the_planners_certificate_simulates_one_payload_for_a_stated_mass(sugar_plans):
    """The planners' certificate (``CertificateConfig()``): with a mass stated, the first plan
    that holds it is returned, so each certification simulates only the required payload; with
    the mass unknown it bisects the ladder, because the planner prefers the stronger grasp."""
    asset, pose, plans = sugar_plans
    for mass in (0.1, None):
        cert = Certifier(asset, pose, CertificateConfig(), mass=mass)
        for p in plans:
            cert.certify(p)
        tested = [results for _, results in cert.capacity_probe()._memory.values()]
        if mass is not None:
            assert all(list(r) == [cert.required_payload] for r in tested), tested
        else:
            assert max(len(r) for r in tested) > 1, tested


def test_a_grasp_without_a_balanced_squeeze_still_squeezes_with_the_fingers_full_range(tmp_path):
    """Where the squeeze QP has no solution, the default squeeze's direction becomes the plan's
    forces (``fallback_squeeze="scaled"``), so the executor scales it to the finger actuators'
    range: after forming, the pads press harder (the summed magnitudes of their forces on the
    object, ``Physics.pad_forces``) than under the executor's fixed 8 N default (``"executor"``). Sugar-box records 8, 16, 19 and 26 of this generation have no balanced
    squeeze; measured: 19.1 / 19.9 / 15.8 / 18.3 N against 18.3 / 16.1 / 15.8 / 16.1 N (record
    19 is torque-limited either way)."""
    generate("sugar_box", tmp_path, GenerateConfig(rest_poses=1, points=96, max_grasps_per_pose=30,
                                                   seed=0, certify=False, certificates=False),
             workers=1, progress=False)
    rows = pq.read_table(list_shards(tmp_path)[0]).to_pydict()
    asset, pose = load_object("sugar_box"), np.asarray(rows["rest_pose"][0], float)
    pressed = {"executor": [], "scaled": []}
    for k in range(len(rows["q"])):
        plan = GraspPlan(q=np.asarray(rows["q"][k], float),
                         contacts=np.asarray(rows["contacts"][k]).reshape(3, 3),
                         normals=np.asarray(rows["normals"][k]).reshape(3, 3))
        prepared = {fb: Certifier(asset, pose, replace(CertificateConfig(), fallback_squeeze=fb))
                    for fb in pressed}
        plans = {fb: cert.prepare(plan, simulate=False) for fb, cert in prepared.items()}
        if np.any(plans["executor"].forces) or plans["executor"].certificate.failed != ("capacity",):
            continue  # a balanced squeeze exists (both fallbacks agree) or a gate fails
        assert np.any(plans["scaled"].forces)
        for fb, cert in prepared.items():
            probe = cert.capacity_probe()
            assert probe._form_lift(plans[fb].q, plans[fb].forces, plans[fb].pregrasp) is not None
            pressed[fb].append(float(np.linalg.norm(probe.physics.pad_forces(), axis=1).sum()))
    executor, scaled = np.array(pressed["executor"]), np.array(pressed["scaled"])
    assert len(executor) >= 3, pressed
    assert scaled.sum() > 1.05 * executor.sum(), pressed
    assert np.all(scaled > 0.97 * executor), pressed
