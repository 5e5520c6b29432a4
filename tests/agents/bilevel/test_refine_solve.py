"""refine / refine_batch: from seeds 3-5 mm off a feasible tripod on a box the refinement
certifies its constraints (checked independently: pad distances from the mesh, J from the
project's lower level, hand clearance from MuJoCo's own collision detection); far or impossible
seeds fail with a message; results are deterministic."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from dexgrasp_env.certificate.probe import SceneProbe
from dexgrasp_env.errors import SolverError
from dexgrasp_env.grasp import wrench_residual_envelope
from dexgrasp_env.kinematics import HandKinematics
from dexgrasp_env.objects.asset import ObjectAsset
from dexgrasp_agents.planners.bilevel import (MeshSurface, RefineConfig, hand_spheres, refine,
                                              refine_batch)

from bilevel_scenes import BOX_EXTENTS, box_mesh, seeds_near, tripod_q

CONFIG = RefineConfig()


@pytest.fixture(scope="module")
def kin() -> HandKinematics:
    return HandKinematics()


@pytest.fixture(scope="module")
def scene(kin):
    return MeshSurface(box_mesh()), tripod_q(kin), hand_spheres(kin)


@pytest.fixture(scope="module")
def probe() -> SceneProbe:
    """MuJoCo's view of the same box (its own collision box) on the same table."""
    import trimesh

    mesh = trimesh.creation.box(extents=BOX_EXTENTS)
    asset = ObjectAsset(name="test_box", mesh=mesh, mass=0.1, inertia=np.eye(3) * 1e-4,
                        collision_parts=(np.asarray(mesh.vertices),), eval_quat=np.r_[1.0, 0, 0, 0],
                        sets=frozenset(), kind="procedural", watertight=True, sdf_mesh=mesh,
                        sdf_source="mesh")
    p = SceneProbe(asset)
    p.set_object_pose(np.r_[0.0, 0.0, BOX_EXTENTS[2] / 2, 1.0, 0.0, 0.0, 0.0])
    return p


def _check_certified(res, surface, kin, probe) -> None:
    assert res.success, res.message
    lo, hi = CONFIG.band
    ftol = CONFIG.feasibility_tol
    pads = kin.fingertips(res.q).numpy()[0, [3, 0, 1]]  # th, ff, mf
    d = surface.signed_distance(pads)
    np.testing.assert_allclose(d, res.signed_distances, atol=1e-12)
    assert np.all(d >= lo - ftol) and np.all(d <= hi + ftol), d
    points, normals = res.points, res.normals  # pad_geom: MuJoCo's points, half the depth in
    depth = -surface.signed_distance(points)
    assert np.all(depth >= 0.0) and np.all(depth <= -lo / 2 + 1e-9), depth
    np.testing.assert_allclose(surface.closest(points)[1], normals, atol=1e-9)
    j = wrench_residual_envelope(torch.as_tensor(points[None]), normals[None], CONFIG.pyramid_mu,
                                 CONFIG.f_min).numpy()[0]
    assert j <= CONFIG.tol * (1 + ftol) and abs(j - res.residual) < 1e-12
    low, up = kin.lower.numpy(), kin.upper.numpy()
    assert np.all(res.q >= low) and np.all(res.q <= up)
    seen = probe.probe(res.q)
    assert seen.object_clearance >= 0.0 and seen.table_clearance >= 0.0, seen
    for pad in seen.pads:  # MuJoCo's capsules touch the box, no deeper than the band
        assert 0.0 < pad.depth <= -lo + 1e-3, seen.pads


def test_seeds_near_a_tripod_converge(kin, scene, probe):
    surface, q_star, spheres = scene
    seeds = seeds_near(q_star, np.random.default_rng(0), 6)
    moved = np.linalg.norm(kin.fingertips(seeds).numpy() - kin.fingertips(q_star).numpy(), axis=-1)
    assert moved.max(axis=1).min() >= 0.003  # every seed has a pad at least 3 mm off
    for seed in seeds:
        res = refine(seed, surface, kin, CONFIG, spheres=spheres)
        _check_certified(res, surface, kin, probe)


def test_the_seeds_are_infeasible(kin, scene):
    """The refinement has work to do: most seeds break a constraint before it runs."""
    surface, q_star, spheres = scene
    from dexgrasp_agents.planners.bilevel.refine import judge, row_models

    _, judge_model = row_models(surface, kin, CONFIG, 0.0, spheres)
    seeds = seeds_near(q_star, np.random.default_rng(0), 6)
    bad = [not judge(judge_model(s[None]), judge_model, CONFIG)[0] for s in seeds]
    assert sum(bad) >= 4


def test_cvxpylayers_lower_level_converges_too(kin, scene, probe):
    surface, q_star, spheres = scene
    seed = seeds_near(q_star, np.random.default_rng(1), 1)[0]
    res = refine(seed, surface, kin, RefineConfig(lower_level="cvxpylayers"), spheres=spheres)
    _check_certified(res, surface, kin, probe)


def test_batch_cascade_converges(kin, scene, probe):
    surface, q_star, spheres = scene
    seeds = seeds_near(q_star, np.random.default_rng(2), 6)
    results = refine_batch(seeds, surface, kin, CONFIG, spheres=spheres)
    assert len(results) == 6
    for res in results:
        _check_certified(res, surface, kin, probe)


def test_far_seed_fails_with_a_message(kin, scene):
    surface, q_star, spheres = scene
    far = q_star.copy()
    far[2] += 0.25  # the hand 25 cm above its grasp, 2 iterations per phase to get there
    res = refine(far, surface, kin, RefineConfig(max_iter=2), spheres=spheres)
    assert not res.success
    assert "Iteration limit" in res.message and "outside the band" in res.message


def test_impossible_target_fails_with_a_message(kin, scene):
    """A 30 cm box cannot be spanned by the hand: no tripod exists on it."""
    _, q_star, spheres = scene
    huge = MeshSurface(box_mesh((0.3, 0.3, 0.08)))
    res = refine(q_star, huge, kin, RefineConfig(max_iter=30), spheres=spheres)
    assert not res.success and "infeasible" in res.message


def test_deterministic(kin, scene):
    surface, q_star, spheres = scene
    seed = seeds_near(q_star, np.random.default_rng(3), 1)[0]
    a = refine(seed, surface, kin, CONFIG, spheres=spheres)
    b = refine(seed, surface, kin, CONFIG)
    np.testing.assert_array_equal(a.q, b.q)
    assert a.message == b.message and a.iterations == b.iterations


def test_snopt_without_pydrake_names_the_extra(kin, scene):
    try:
        import pydrake  # noqa: F401
    except ImportError:
        pass
    else:
        pytest.skip("pydrake is installed: the missing-extra message cannot be tested")
    surface, q_star, spheres = scene
    with pytest.raises(SolverError, match=r"snopt.*pip install drake"):
        refine(q_star, surface, kin, RefineConfig(solver="snopt"), spheres=spheres)


def test_snopt_converges_when_pydrake_is_installed(kin, scene, probe):
    pytest.importorskip("pydrake.solvers", reason="the optional extra 'snopt' (pip install drake)")
    surface, q_star, spheres = scene
    seed = seeds_near(q_star, np.random.default_rng(4), 1)[0]
    res = refine(seed, surface, kin, RefineConfig(solver="snopt"), spheres=spheres)
    _check_certified(res, surface, kin, probe)
    assert res.message.startswith("SNOPT")


def test_self_collision_rows_agree_with_mujoco(kin, scene, probe):
    """Thumb and index pads sent to the same point overlap: the self rows and MuJoCo both see
    it; the tripod itself is clear of self-contact for both."""
    from dexgrasp_agents.planners.bilevel.refine import judge, row_models

    surface, q_star, spheres = scene
    pinch = kin.solve_ik(torch.tensor([[[0.0, 0.0, 0.2], [0.0, 0.0, 0.2]]], dtype=torch.float64),
                         fingers=("th", "ff"), max_iters=200).q[0].numpy()
    _, model = row_models(surface, kin, CONFIG, 0.0, spheres)
    for q, overlapping in ((pinch, True), (q_star, False)):
        rows = model(q[None], jacobian=False)
        own = rows.g[0, model.slices()["self"]].min() < 0.0
        ok, why = judge(rows, model, CONFIG)
        assert own == overlapping and ("overlap" in why) == overlapping
        assert (probe.probe(q).self_penetration > 0.0) == overlapping


def _offsets(res, probe) -> np.ndarray:
    """(3,) distance (m) between each refined contact and MuJoCo's pad contact point."""
    seen = np.stack([p.point for p in probe.probe(res.q).pads])
    return np.linalg.norm(seen - res.points, axis=1)


def test_contacts_are_where_mujoco_touches(kin, scene, probe):
    """The lower level's contacts (``contact="pad_geom"``) are MuJoCo's pad contacts, the ones
    the certificate's wrench and load checks use, within 0.5 mm; the pad sites' closest points
    (``"site"``) are 2.5 mm or more off."""
    surface, q_star, spheres = scene
    q0 = seeds_near(q_star, np.random.default_rng(3), 1)[0]
    geom = refine(q0, surface, kin, CONFIG, spheres=spheres)
    site = refine(q0, surface, kin, RefineConfig(contact="site"), spheres=spheres)
    assert geom.success and site.success, (geom.message, site.message)
    assert _offsets(geom, probe).max() < 5e-4
    assert _offsets(site, probe).max() > 2.5e-3


# A refined grasp of the pill bottle that the certificate rejected: the index finger's medial
# link and the middle finger's distal link meet edge to edge (MuJoCo: 6 mm deep) while their
# spheres are 0.1 mm clear.
EDGE_OVERLAP_Q = np.array([0.04808, -0.09803, 0.05683, 0.82322, 0.02416, 1.0615, 0.02726, 0.92005,
                           0.00577, 1.5998, 0.39453, 0.36202, 1.70793, -0.22117, -0.00379, -0.19498,
                           -0.00218, -0.00038, 1.26034, 0.09372, 0.5481, 0.67816])


def test_self_clearance_covers_the_spheres_edge_miss(kin, scene, probe):
    """Without a margin the self rows pass a configuration MuJoCo finds self-penetrating; the
    bilevel planner's ``self_clearance`` flags it (rows < 0, ``judge`` names the overlap)."""
    from dexgrasp_agents.planners.bilevel.planner import BilevelPlanner
    from dexgrasp_agents.planners.bilevel.refine import judge, row_models

    surface, _, spheres = scene
    assert probe.probe(EDGE_OVERLAP_Q).self_penetration > 0.003
    planner_config = BilevelPlanner().refine_config
    for config, flagged in ((CONFIG, False), (planner_config, True)):
        _, model = row_models(surface, kin, config, -1.0, spheres)  # table out of reach
        rows = model(EDGE_OVERLAP_Q[None], jacobian=False)
        assert (rows.g[0, model.slices()["self"]].min() < 0.0) == flagged
        assert ("overlap" in judge(rows, model, config)[1]) == flagged


def test_the_lm_pass_alone_solves_near_seeds(kin, scene):
    """5 iterations of the batched Levenberg-Marquardt pass, no SQP solve, carry seeds 6-10 mm
    off the tripod (angles 0.02 rad off) into the band and J <= tol, checked independently (pad
    distances from the mesh, J from the project's lower level): its damping is relative to each
    seed's J^T J (the fixed damping it replaced, 0.01 and x 4 on a discarded step, made 5 of 24
    such seeds feasible in 5 iterations, the relative one 24 of 24). MuJoCo's clearance is the
    certificate's check: the spheres miss box edges by up to 4 mm."""
    surface, q_star, spheres = scene
    seeds = seeds_near(q_star, np.random.default_rng(4), 6, offset=(0.006, 0.010), joint_noise=0.02)
    config = RefineConfig(lm_iters=5, clearance=0.003)  # the planner's clearance
    lo, hi = config.band
    for res in refine_batch(seeds, surface, kin, config, spheres=spheres, sqp=False):
        assert res.success and res.message.startswith("LM: feasible"), res.message
        pads = kin.fingertips(res.q).numpy()[0, [3, 0, 1]]  # th, ff, mf
        d = surface.signed_distance(pads)
        assert np.all(d >= lo - config.feasibility_tol) and np.all(d <= hi + config.feasibility_tol), d
        j = wrench_residual_envelope(torch.as_tensor(res.points[None]), res.normals[None], config.pyramid_mu,
                                     config.f_min).numpy()[0]
        assert j <= config.tol * (1 + config.feasibility_tol), j
        assert np.all(res.q >= kin.lower.numpy()) and np.all(res.q <= kin.upper.numpy())


def test_without_sqp_an_unsolved_seed_fails_at_the_lm_end_point(kin, scene):
    surface, q_star, spheres = scene
    far = q_star.copy()
    far[2] += 0.25
    res = refine_batch(far[None], surface, kin, RefineConfig(lm_iters=2), spheres=spheres,
                       sqp=False)[0]
    assert not res.success and res.violation > 0.0
    assert res.message.startswith("LM: infeasible after 2 iterations") and "outside the band" in res.message
    assert res.iterations == 2
