"""Scene composition, physics presets and the Physics accessors."""

from __future__ import annotations

import copy

import mujoco
import numpy as np
import pytest

from dexgrasp_env.sim.arena import DEPTH_CAMERAS
from dexgrasp_env.errors import UnknownNameError
from dexgrasp_env.hand import hand_mjspec
from dexgrasp_env.hand.layout import JOINT_NAMES, PAD_SITES
from dexgrasp_env.sim.presets import PHYSICS_PRESETS, apply_physics_preset


def test_scene_keeps_hand_names_and_has_cameras(make_physics):
    _, phys = make_physics("sugar_box")
    m = phys.model
    hand = hand_mjspec().compile()
    for name in JOINT_NAMES:
        assert m.joint(name).name == name and m.actuator(name).name == name
    assert [m.body(i).name for i in range(hand.nbody)] == [hand.body(i).name
                                                          for i in range(hand.nbody)]
    for cam in (*DEPTH_CAMERAS, "overview"):
        assert m.camera(cam).id >= 0
    assert m.vis.global_.offwidth >= 640 and m.vis.global_.offheight >= 480
    # the table top is z = 0
    table = m.geom("table")
    assert table.pos[2] + table.size[2] == pytest.approx(0.0)


def test_presets_set_documented_options(make_physics):
    _, default = make_physics("sugar_box")
    _, bench = make_physics("sugar_box", physics="dexgraspbench")
    assert default.model.opt.timestep == 0.002 and bench.model.opt.timestep == 0.004
    for phys in (default, bench):
        assert phys.model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
        assert phys.model.opt.impratio == 10
    assert bench.model.geom("ff_tip").friction[:2] == pytest.approx([0.6, 0.02])
    assert default.model.geom("ff_tip").solref == pytest.approx([-300, -400])
    assert PHYSICS_PRESETS == ("default", "dexgraspbench")
    with pytest.raises(UnknownNameError, match="valid choices: default, dexgraspbench"):
        apply_physics_preset(hand_mjspec(), "soft")


def _in_hand(m: mujoco.MjModel, geom: int) -> bool:
    """Whether a compiled geom's body lies below the hand root (walking the compiled tree)."""
    root = m.body("wrist_mount").id
    body = int(m.geom_bodyid[geom])
    while body > 0 and body != root:
        body = int(m.body_parentid[body])
    return body == root


@pytest.mark.parametrize("physics, hand, other", [
    ("default", ((0.005, 1.0), (0.95, 0.99, 0.001, 0.5, 2.0)),
     ((0.005, 1.0), (0.95, 0.99, 0.001, 0.5, 2.0))),
    ("dexgraspbench", ((0.005, 1.0), (0.5, 0.99, 1e-4, 0.5, 2.0)),
     ((0.02, 1.0), (0.9, 0.95, 0.001, 0.5, 2.0))),
])
@pytest.mark.parametrize("name", ["tomato_soup_can", "sugar_box"])
def test_every_hand_geom_gets_the_presets_hand_contact(make_physics, physics, hand, other, name):
    """Before, hand geoms were recognised by id() of temporary spec wrappers, which Python reuses:
    under dexgraspbench the floor and the table got the hand's stiff contact (solref 0.005) and
    the thumb's distal link and pad (th_distal, th_tip) MuJoCo's soft default."""
    _, phys = make_physics(name, physics)
    m = phys.model
    pads = {m.geom(f"{f}_tip").id for f in ("th", "ff", "mf", "rf")}
    for g in range(m.ngeom):
        if physics == "default" and g in pads:
            want = ((-300.0, -400.0), (0.9, 0.95, 0.001, 0.5, 2.0))  # the compliant pads
        else:
            want = hand if _in_hand(m, g) else other
        got = (*m.geom_solref[g], *m.geom_solimp[g])
        assert got == pytest.approx((*want[0], *want[1])), (m.geom(g).name, got)
    assert sum(_in_hand(m, g) for g in range(m.ngeom)) >= 21


@pytest.mark.parametrize("name", ["sugar_box", "tomato_soup_can", "mustard_bottle"])
def test_resting_object_stays_put_for_2s(make_physics, name):
    _, phys = make_physics(name)
    q = np.zeros(22)
    q[2] = 0.7  # parked far above
    phys.set_hand_q(q)
    start, _ = phys.object_pose()
    mujoco.mj_step(phys.model, phys.data, nstep=round(2.0 / phys.model.opt.timestep))
    assert np.linalg.norm(phys.object_pose()[0] - start) < 1e-3
    assert phys.object_table_contact() and not phys.hand_touches_scene()


def test_pad_jacobians_match_finite_differences(make_physics):
    _, phys = make_physics("sugar_box")
    rng = np.random.default_rng(0)
    lo, hi = phys.model.jnt_range[phys.index.hand_joints].T
    q = lo + (hi - lo) * rng.uniform(0.3, 0.7, 22)
    q[:3] = (0.1, 0.2, 0.5)
    phys.set_hand_q(q)
    jac = phys.pad_jacobians()
    eps = 1e-6
    for j in (0, 3, 5, 7, 20):
        dq = np.zeros(22)
        dq[j] = eps
        phys.set_hand_q(q + dq)
        plus = phys.fingertip_positions()
        phys.set_hand_q(q - dq)
        fd = (plus - phys.fingertip_positions()) / (2 * eps)
        assert np.allclose(jac[:, :, j], fd, atol=1e-6), JOINT_NAMES[j]
    assert jac.shape == (len(PAD_SITES), 3, 22)


def test_contacts_and_penetration_accessors(make_physics):
    asset, phys = make_physics("sugar_box")
    pos, quat = phys.object_pose()
    q = np.zeros(22)
    q[:3] = (pos[0] - 0.06, pos[1], pos[2] + asset.mesh.bounds[1][2] - 0.005)  # palm into the top
    phys.set_hand_q(q)
    assert phys.non_pad_hand_object_contact()
    assert phys.hand_object_penetration() > 0.0
    for c in phys.contacts_between("hand", "object"):
        assert c.dist <= phys.model.geom_margin[c.geom1] + 1e-9
    with pytest.raises(UnknownNameError, match="valid choices"):
        phys.contacts_between("hand", "chair")


def test_dexgraspbench_fingers_have_no_armature(make_physics):
    """As DexGraspBench's fingers: our hand's 0.001 made them slower, so they did not strike a
    floating object where its evaluator's fingers do (10 of 126 fc verdicts differed)."""
    _, bench = make_physics("sugar_box", "dexgraspbench")
    _, default = make_physics("sugar_box")
    for phys, want in ((bench, 0.0), (default, 0.001)):
        m = phys.model
        dofs = [m.jnt_dofadr[m.joint(j).id] for j in JOINT_NAMES[6:]]
        assert m.dof_armature[dofs] == pytest.approx([want] * 16)


def test_a_floating_objects_new_mass_refreshes_the_constraint_weights(make_physics):
    """MuJoCo scales every constraint's softness by the bodies' inverse weights computed when
    the model was compiled (``body_invweight0``); a mass changed alone left a 0.1 kg pushed object
    in contacts as soft as for its real 0.35 kg (the soup can's fc verdicts differed from
    DexGraspBench's, which compiles its object at 0.1 kg). Inside ``floating_object`` they are
    those of the new mass, and the old ones come back on exit, with the state untouched."""
    from dexgrasp_env.execution.bench import floating_object

    _, phys = make_physics("tomato_soup_can", "dexgraspbench")
    m, d, body = phys.model, phys.data, phys.index.object_body
    before = m.body_invweight0[body].copy()
    qpos = d.qpos.copy()
    fresh = copy.deepcopy(m)  # the same scene, its object made 0.1 kg and the constants recomputed
    scale = 0.1 / fresh.body_mass[body]
    fresh.body_mass[body] *= scale
    fresh.body_inertia[body] *= scale
    mujoco.mj_setConst(fresh, mujoco.MjData(fresh))
    with floating_object(phys, 0.1, table=False) as mass:
        assert mass == pytest.approx(0.1)
        assert m.body_invweight0[body] == pytest.approx(fresh.body_invweight0[body])
        assert not np.allclose(m.body_invweight0[body], before)
        assert np.array_equal(d.qpos, qpos)
    assert m.body_invweight0[body] == pytest.approx(before) and np.array_equal(d.qpos, qpos)
