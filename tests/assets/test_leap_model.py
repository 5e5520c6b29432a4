"""The LEAP right hand model (assets/hand/leap_right): names, order, limits, stability, kinematics
against the reference's recorded fingertip positions, and pad compliance. Offline: the reference
values were recorded by check_against_menagerie.py from MuJoCo Menagerie's leap_hand."""

from __future__ import annotations

import json
from pathlib import Path

import mujoco
import numpy as np
import pytest

from dexgrasp_env.sim.presets import apply_physics_preset

FOLDER = Path(__file__).resolve().parents[2] / "assets" / "hand" / "leap_right"
MJCF = FOLDER / "leap_right.xml"
FINGERS = ("ff", "mf", "rf", "th")
JOINTS = ("wrist_x", "wrist_y", "wrist_z", "wrist_yaw", "wrist_pitch", "wrist_roll",
          *(f"{f}j{i}" for f in FINGERS for i in range(4)))
# Menagerie leap_hand/right_hand.xml joint classes (rad), in our j0..j3 order per finger.
FINGER_RANGES = ((-0.314, 2.23), (-1.047, 1.047), (-0.506, 1.885), (-0.366, 2.042))
THUMB_RANGES = ((-0.349, 2.094), (-0.349, 2.094), (-0.47, 2.443), (-1.34, 1.88))
REFERENCE_RANGES = {f"{f}j{i}": (THUMB_RANGES if f == "th" else FINGER_RANGES)[i]
                    for f in FINGERS for i in range(4)}


@pytest.fixture(scope="module")
def hand() -> dict:
    return json.loads((FOLDER / "hand.json").read_text())


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(MJCF))


def palm_frame(model: mujoco.MjModel, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
    return data.body("palm").xpos.copy(), data.body("palm").xmat.reshape(3, 3).copy()


def test_names_and_order(model: mujoco.MjModel, hand: dict) -> None:
    assert model.nq == model.nv == model.nu == 22
    assert tuple(model.joint(i).name for i in range(model.njnt)) == JOINTS == tuple(hand["joint_names"])
    for i in range(model.nu):  # position servos named after, and acting on, their joints
        assert model.actuator(i).name == JOINTS[i]
        assert model.actuator_trnid[i, 0] == model.joint(JOINTS[i]).id
        assert model.actuator_biastype[i] == mujoco.mjtBias.mjBIAS_AFFINE
    assert model.body("wrist_mount").parentid == 0 and model.body("wrist_mount").jntnum == 0
    assert model.body("palm").id > 0 and model.site("palm_center").id >= 0
    assert np.all(model.body_jntnum <= 1) and np.allclose(model.jnt_pos, 0.0)  # pytorch-kinematics
    for f in FINGERS:
        site, geom, tip = model.site(f"{f}_pad"), model.geom(f"{f}_tip"), model.body(f"{f}_tip")
        assert hand["pad_sites"][f] == site.name and hand["tip_geoms"][f] == geom.name
        assert site.bodyid == geom.bodyid == tip.id
        assert geom.type == mujoco.mjtGeom.mjGEOM_CAPSULE and geom.priority == 1
        assert np.allclose(geom.solref, [-300, -400])  # the compliant pad class


def test_geoms_are_primitives(model: mujoco.MjModel) -> None:
    allowed = {mujoco.mjtGeom.mjGEOM_BOX, mujoco.mjtGeom.mjGEOM_CAPSULE}
    assert model.nmesh == 0 and set(model.geom_type.tolist()) <= allowed


def test_joint_ranges_within_reference(model: mujoco.MjModel, hand: dict) -> None:
    for name, (lo, hi) in REFERENCE_RANGES.items():
        rng = model.jnt_range[model.joint(name).id]
        assert lo - 1e-9 <= rng[0] < rng[1] <= hi + 1e-9, name
        assert np.allclose(model.actuator_ctrlrange[model.actuator(name).id], rng), name
        assert np.allclose(hand["joint_ranges_rad"][name], rng), name
    for key in ("open_fingers_rad", "park_fingers_rad"):
        q = np.array(hand[key])
        assert q.shape == (16,) and np.all(q >= model.jnt_range[6:, 0]) and np.all(q <= model.jnt_range[6:, 1])
    assert np.allclose(hand["open_fingers_rad"][8:12], hand["ring_clear_rad"])


def test_servo_data_match_the_model(model: mujoco.MjModel, hand: dict) -> None:
    servo = hand["servo"]
    for name in JOINTS[6:]:
        a, j = model.actuator(name).id, model.joint(name).id
        assert model.actuator_gainprm[a, 0] == pytest.approx(servo["kp_Nm_per_rad"])
        assert np.allclose(model.actuator_forcerange[a], [-servo["torque_limit_Nm"], servo["torque_limit_Nm"]])
        assert model.dof_damping[model.jnt_dofadr[j]] == pytest.approx(servo["joint_damping_Nms_per_rad"])
    lo, hi = hand["pad_band_m"]
    assert lo < -hand["pad_depth_m"] < hi <= 0.0


def test_palm_faces_down_with_thumb_on_plus_y(model: mujoco.MjModel) -> None:
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    _, rot = palm_frame(model, data)
    np.testing.assert_allclose(rot[:, 0], [0, 0, -1], atol=1e-8)  # grasping side faces world -z
    np.testing.assert_allclose(rot[:, 2], [1, 0, 0], atol=1e-8)  # fingers along world +x
    assert data.site("th_pad").xpos[1] > data.site("ff_pad").xpos[1] > data.site("rf_pad").xpos[1]
    assert data.site("mf_pad").xpos[0] > 0.13  # fingertips reach along +x


@pytest.mark.parametrize("pose", ["zero", "open", "power", "pinch", "spread"])
def test_pads_match_the_reference_kinematics(model: mujoco.MjModel, hand: dict, pose: str) -> None:
    entry = hand["check_poses"][pose]
    data = mujoco.MjData(model)
    data.qpos[6:] = entry["fingers_rad"]
    mujoco.mj_kinematics(model, data)
    pos, rot = palm_frame(model, data)
    for f in FINGERS:
        pad = rot.T @ (data.site(f"{f}_pad").xpos - pos)
        np.testing.assert_allclose(pad, entry["reference_pads_palm_m"][f], atol=1e-4, err_msg=f"{pose} {f}")


def _scene(box: tuple[np.ndarray, np.ndarray] | None = None) -> mujoco.MjModel:
    spec = mujoco.MjSpec.from_file(str(MJCF))
    if box is not None:
        spec.worldbody.add_geom(name="block", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.012, 0.012, 0.01],
                                pos=box[0], quat=box[1])
    apply_physics_preset(spec, "default")
    return spec.compile()


@pytest.mark.parametrize("pose", ["zero", "power"])
def test_settles_holding_a_pose(hand: dict, pose: str) -> None:
    model = _scene()
    data = mujoco.MjData(model)
    q = np.zeros(22)
    q[6:] = hand["check_poses"][pose]["fingers_rad"]
    data.qpos[:] = data.ctrl[:] = q
    for _ in range(300):
        mujoco.mj_step(model, data)
    assert np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))
    assert np.max(np.abs(data.qpos - q)) < 1e-3
    assert np.max(np.abs(data.qvel)) < 1e-2
    assert data.ncon == 0  # no self-contact at the recorded poses


def _quat_z_to(v: np.ndarray) -> np.ndarray:
    q = np.concatenate([[1.0 + v[2]], np.cross([0.0, 0.0, 1.0], v)])
    return q / np.linalg.norm(q)


@pytest.mark.parametrize("finger", ["th", "ff", "mf"])
def test_pushed_pad_sinks_within_the_band(hand: dict, finger: str) -> None:
    """A box face touches the pad site, normal to the pad; the finger's servos then push through
    it (targets 0.5 rad beyond, along J^T n: saturated). The pad must sink into the band."""
    fingers = np.array(hand["check_poses"]["power"]["fingers_rad"])
    probe_model = _scene()
    probe = mujoco.MjData(probe_model)
    probe.qpos[6:] = fingers
    mujoco.mj_kinematics(probe_model, probe)
    geom = probe_model.geom(f"{finger}_tip").id
    site = probe.site(f"{finger}_pad").xpos.copy()
    centre, axis = probe.geom_xpos[geom], probe.geom_xmat[geom].reshape(3, 3)[:, 2]
    end = centre + np.sign((site - centre) @ axis) * probe_model.geom_size[geom][1] * axis
    normal = (site - end) / np.linalg.norm(site - end)  # outward pad normal
    model = _scene((site + 0.01 * normal, _quat_z_to(-normal)))
    data = mujoco.MjData(model)
    data.qpos[6:] = fingers
    mujoco.mj_forward(model, data)
    jac = np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, data, jac, None, model.site(f"{finger}_pad").id)
    cols = slice(6 + 4 * FINGERS.index(finger), 10 + 4 * FINGERS.index(finger))
    push = jac[:, cols].T @ normal
    data.ctrl[:] = data.qpos
    data.ctrl[cols] += 0.5 * push / np.linalg.norm(push)
    for _ in range(300):
        mujoco.mj_step(model, data)
    block, pad = model.geom("block").id, model.geom(f"{finger}_tip").id
    pairs = [{c.geom1, c.geom2} for c in data.contact[:data.ncon]]
    assert {block, pad} in pairs and all(p == {block, pad} for p in pairs if block in p)
    depth = (data.site(f"{finger}_pad").xpos - site) @ -normal  # signed distance to the face
    lo, hi = hand["pad_band_m"]
    assert np.all(np.isfinite(data.qpos))
    assert lo <= depth <= hi, f"{finger}: pad site at {1000 * depth:.2f} mm, band {lo * 1000}..{hi * 1000} mm"
