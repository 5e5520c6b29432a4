"""How deep the LEAP model's compliant pads sink when a servo presses them on a fixed box.

Usage::

    python assets/hand/leap_right/measure_pad_band.py

The pad band ``[d_min, d_max]`` is the signed distance of a pad site to the object surface when
the pad is in contact. The pad site lies on the pad capsule's surface, so in a contact it is the
capsule's penetration with the sign flipped. This script measures that penetration under the
project's ``default`` physics preset: the hand (wrist held at q = 0 by its servos) has a fixed box
placed so that its face touches the pad site, perpendicular to the pad normal; the finger's servo
targets are then moved by ``f / kp * J^T n`` so that, unsaturated, the servos would press the pad
with a normal force ``f`` (n the pad normal, J the pad Jacobian of the finger's joints). After
0.6 s it prints the normal force that arrived, the pad site's depth below the box face and the
deepest contact of the pad capsule, for each grasping finger at each of ``hand.json``'s
``check_poses``. A servo that saturates (0.28 N m) can let the pad slide along the face, so the
deepest presses are not always at the largest asked force.
"""

from __future__ import annotations

import json
from pathlib import Path

import mujoco
import numpy as np

from dexgrasp_env.sim.presets import apply_physics_preset

HERE = Path(__file__).resolve().parent
FORCES = (0.5, 1.0, 3.0, 10.0)  # N: the normal force the servo targets ask for
FINGER_INDEX = {"ff": 0, "mf": 1, "rf": 2, "th": 3}


def quat_z_to(v: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) rotating +z onto the unit vector ``v``."""
    z = np.array([0.0, 0.0, 1.0])
    axis, c = np.cross(z, v), float(z @ v)
    if np.linalg.norm(axis) < 1e-9:
        return np.array([1.0, 0, 0, 0]) if c > 0 else np.array([0.0, 1, 0, 0])
    q = np.concatenate([[1.0 + c], axis])
    return q / np.linalg.norm(q)


def pad_normal(model: mujoco.MjModel, data: mujoco.MjData, finger: str) -> np.ndarray:
    """World unit normal at the pad site: from the capsule's nearer end sphere through the site."""
    g, s = model.geom(f"{finger}_tip").id, data.site(f"{finger}_pad").xpos
    c, axis, h = data.geom_xpos[g], data.geom_xmat[g].reshape(3, 3)[:, 2], model.geom_size[g][1]
    end = c + h * axis if (s - c) @ axis > 0 else c - h * axis
    return (s - end) / np.linalg.norm(s - end)


def press(finger: str, fingers_q: np.ndarray, force: float, seconds: float = 0.6) -> dict[str, float]:
    """Press ``finger``'s pad on a fixed box at pose ``fingers_q`` (16,) asking for ``force`` N."""
    base = mujoco.MjSpec.from_file(str(HERE / "leap_right.xml"))
    probe_m = base.compile()
    probe = mujoco.MjData(probe_m)
    probe.qpos[6:] = fingers_q
    mujoco.mj_forward(probe_m, probe)
    p, n = probe.site(f"{finger}_pad").xpos.copy(), pad_normal(probe_m, probe, finger)
    half = np.array([0.012, 0.012, 0.01])
    base.worldbody.add_geom(name="block", type=mujoco.mjtGeom.mjGEOM_BOX, size=half,
                            pos=p + half[2] * n, quat=quat_z_to(-n))
    apply_physics_preset(base, "default")
    model = base.compile()
    data = mujoco.MjData(model)
    data.qpos[6:] = fingers_q
    mujoco.mj_forward(model, data)
    cols = slice(6 + 4 * FINGER_INDEX[finger], 10 + 4 * FINGER_INDEX[finger])
    jac = np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, data, jac, None, model.site(f"{finger}_pad").id)
    kp = model.actuator_gainprm[cols.start, 0]
    ctrl = data.qpos.copy()
    ctrl[cols] += force / kp * (jac[:, cols].T @ n)
    lo, hi = model.actuator_ctrlrange.T
    data.ctrl[:] = np.clip(ctrl, lo, hi)
    pad_geom, block = model.geom(f"{finger}_tip").id, model.geom("block").id
    out = {"force_N": 0.0, "site_distance_m": 0.0, "pad_depth_m": 0.0, "other_contacts": 0}
    steps = int(seconds / model.opt.timestep)
    for _ in range(steps):
        mujoco.mj_step(model, data)
    wrench = np.zeros(6)
    for i, con in enumerate(data.contact[:data.ncon]):
        pair = {con.geom1, con.geom2}
        if pair == {pad_geom, block}:
            mujoco.mj_contactForce(model, data, i, wrench)
            out["force_N"] += wrench[0]
            out["pad_depth_m"] = max(out["pad_depth_m"], -con.dist)
        elif block in pair:
            out["other_contacts"] += 1
    out["site_distance_m"] = float((data.site(f"{finger}_pad").xpos - p) @ -n)
    out["finite"] = bool(np.all(np.isfinite(data.qpos)))
    return out


def main() -> None:
    spec = json.loads((HERE / "hand.json").read_text())
    poses = {k: np.array(v["fingers_rad"]) for k, v in spec["check_poses"].items()
             if isinstance(v, dict) and "fingers_rad" in v}
    print("normal force that arrived (N) / pad site depth below the box face (mm) / deepest capsule"
          " contact (mm),\nfor the normal forces the servo targets ask for:")
    print(f"{'finger':6s} {'pose':7s} " + " ".join(f"{f'{f:g} N asked':>19s}" for f in FORCES))
    deepest = 0.0
    for finger in spec["grasp_fingers"]:
        for name, q in poses.items():
            cells = []
            for force in FORCES:
                r = press(finger, q, force)
                flag = "" if r["other_contacts"] == 0 and r["finite"] else "*"
                deepest = max(deepest, -r["site_distance_m"])
                cells.append(f"{r['force_N']:5.2f}/{-1000 * r['site_distance_m']:5.2f}/{1000 * r['pad_depth_m']:5.2f}{flag:1s}")
            print(f"{finger:6s} {name:7s} " + " ".join(f"{c:>19s}" for c in cells))
    print(f"deepest pad site: {1000 * deepest:.2f} mm; band in hand.json: "
          f"{[1000 * v for v in spec['pad_band_m']]} mm (* another contact of the box)")


if __name__ == "__main__":
    main()
