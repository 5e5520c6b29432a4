"""The load capacity C and the refinement's ``load`` row: C agrees with the certificate's load QP
(C >= 1 exactly when a squeeze carrying the loads exists), and its gradients in the contact
points, normals and pad Jacobians, and the row's Jacobian in q (second-order FK included),
match central finite differences."""

from __future__ import annotations

import numpy as np
import pytest

from dexgrasp_env.certificate.load import load_wrench, solve_load
from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.hand import FINGER_SLICES, GRASP_FINGERS
from dexgrasp_env.kinematics import HandKinematics
from dexgrasp_agents.planners.bilevel import MeshSurface, RefineConfig, hand_spheres
from dexgrasp_agents.planners.bilevel.collision import point_jacobians
from dexgrasp_agents.planners.bilevel.load_level import LoadCases, load_capacity
from dexgrasp_agents.planners.bilevel.refine import pruned, row_models

from bilevel_scenes import box_mesh, tripod_q

H = 1e-6
COLS = tuple(np.arange(22)[FINGER_SLICES[f]] for f in GRASP_FINGERS)
TAU = 0.56  # N m: 0.8 of the Allegro actuators' 0.7


def cases(mass: float, tau: float = TAU) -> LoadCases:
    """The certificate's default load cases (lift at ``mass`` in the default physics,
    DexGraspBench's six pushes and tabletop load at 0.1 kg) for an object centred at z = 4 cm."""
    dirs = np.vstack([np.eye(3), -np.eye(3)])
    forces = np.array([[0.0, 0.0, -mass * 10.81], *dirs, [0.0, 0.0, -1.1]]) * 1.2
    return LoadCases(forces, np.array([0.636] + [0.382] * 7), np.array([0.0, 0.0, 0.04]), 0.064,
                     0.382, 3.0, 15.0, COLS, tuple(np.full(4, tau) for _ in COLS))


@pytest.fixture(scope="module")
def kin() -> HandKinematics:
    return HandKinematics()


@pytest.fixture(scope="module")
def tripod(kin):
    """(q, contact points, normals, pad Jacobians) of the box tripod (the refinement's contacts)."""
    q = tripod_q(kin)
    model, _ = row_models(MeshSurface(box_mesh()), kin, RefineConfig(), 0.0, hand_spheres(kin))
    rows = model(q[None], jacobian=False)
    world = kin.tree.forward(__import__("torch").as_tensor(q[None])).numpy()
    jac = point_jacobians(kin.tree, world, model._tip_frames, rows.points)[0]
    return q, rows.points[0], rows.normals[0], jac


def _certificate_feasible(points, normals, jac, c: LoadCases) -> bool:
    w = np.array([load_wrench(f, c.com, points.mean(0), c.length) for f in c.forces])
    return solve_load(points, normals, w, pyramid_mu=c.pyramid_mu, case_mu=c.case_mu, squeeze_min=c.squeeze_min,
                      squeeze_max=c.squeeze_max,
                      length=c.length, jacobians=jac, finger_cols=list(c.finger_cols),
                      torque_limits=list(c.torque_limits)).feasible


@pytest.mark.parametrize("mass", [0.05, 0.3, 0.45, 0.7, 1.5])
@pytest.mark.parametrize("tau", [TAU, 0.3])
def test_capacity_agrees_with_the_certificates_load_qp(tripod, mass, tau):
    _, p, n, jac = tripod
    c = cases(mass, tau)
    cap = load_capacity(p[None], n[None], jac[None], c).c[0]
    if abs(cap - 1.0) < 1e-2:
        pytest.skip(f"C = {cap:.4f} too close to 1 to compare")
    assert (cap >= 1.0) == _certificate_feasible(p, n, jac, c), cap


def test_capacity_falls_with_the_mass(tripod):
    _, p, n, jac = tripod
    caps = [load_capacity(p[None], n[None], jac[None], cases(m)).c[0] for m in (0.4, 0.8, 1.6)]
    assert caps[0] > caps[1] > caps[2] > 0


def _fd(f, x: np.ndarray) -> np.ndarray:
    out = np.zeros_like(x)
    for idx in np.ndindex(x.shape):
        e = np.zeros_like(x)
        e[idx] = H
        out[idx] = (f(x + e) - f(x - e)) / (2 * H)
    return out


def test_capacity_gradients_match_central_differences(tripod):
    _, p, n, jac = tripod
    c = cases(0.6)
    val = load_capacity(p[None], n[None], jac[None], c)
    assert 0.3 < val.c[0] < 1.0  # the lift case binds: the gradient is not zero

    def cap(points=p, normals=n, j=jac):
        return load_capacity(points[None], normals[None], j[None], c).c[0]

    for name, x, grad, f in (("points", p, val.d_points, lambda x: cap(points=x)),
                             ("normals", n, val.d_normals, lambda x: cap(normals=x)),
                             ("jacobians", jac, val.d_jacobians, lambda x: cap(j=x))):
        fd = _fd(f, x)
        assert np.abs(fd).max() > 1e-2, name
        np.testing.assert_allclose(grad[0], fd, atol=1e-4 * np.abs(fd).max(), err_msg=name)


def test_load_row_jacobian_matches_central_differences(kin, tripod):
    q0 = tripod[0]
    model, _ = row_models(MeshSurface(box_mesh()), kin, RefineConfig(load=cases(0.5)), 0.0,
                          hand_spheres(kin))
    rng = np.random.default_rng(1)
    q = q0 + np.concatenate([rng.normal(scale=0.001, size=3), rng.normal(scale=0.03, size=19)])
    small = pruned(model, q[None], 0.03)
    sl = small.slices()["load"]
    rows = small(q[None])
    assert 0.2 < rows.load[0] < 1.0
    fd = np.stack([(small((q + H * e)[None], jacobian=False).g[0, sl]
                    - small((q - H * e)[None], jacobian=False).g[0, sl]) / (2 * H)
                   for e in np.eye(22)], axis=1)[0]
    an = rows.jac[0, sl][0]
    np.testing.assert_allclose(an, fd, atol=1e-5 * np.abs(fd).max())


def test_refinement_with_the_load_row_judges_the_load(kin, tripod):
    """At 3 kg the tripod carries a fraction of the lift; the refinement reports it, and fails."""
    from dexgrasp_agents.planners.bilevel.refine import refine

    res = refine(tripod[0], MeshSurface(box_mesh()), kin,
                 RefineConfig(load=cases(3.0), max_iter=3, lm_iters=2))
    assert res.load < 1.0 and not res.success and "load capacity" in res.message


def test_load_cases_validate_their_shapes():
    good = cases(0.3)
    with pytest.raises(InvalidArgumentError, match="case_mu"):
        LoadCases(good.forces, good.case_mu[:2], good.com, good.length, good.pyramid_mu, good.squeeze_min,
                  good.squeeze_max, good.finger_cols, good.torque_limits)
    with pytest.raises(InvalidArgumentError, match="load must be LoadCases"):
        RefineConfig(load="lift")


def test_planner_names_its_load_row_modes():
    from dexgrasp_agents.planners.bilevel.planner import LOAD_ROW, BilevelPlanner, BilevelStudy
    from dexgrasp_env.errors import UnknownNameError

    with pytest.raises(UnknownNameError, match="always"):
        BilevelStudy(load_row="sometimes")
    planner = BilevelPlanner()
    assert planner.study.load_row == LOAD_ROW[0] == "off"
    assert planner.refine_config.load is None and planner.refine_config.load_margin > 0


def test_tip_frames_are_the_pad_capsules_bodies(kin):
    from dexgrasp_agents.planners.bilevel.constraints import tip_frames

    frames = tip_frames(hand_spheres(kin))
    assert frames.shape == (3,) and np.all(frames >= 0) and len(set(frames.tolist())) == 3
