"""A hand folder (``hand.json`` + its MJCF, as ``assets/hand/leap_right/``) as a :class:`HandSpec`.

``hand.json`` keys read here (SI units, each key with a unit ends in it; other keys are
documentation): ``mjcf``, ``root_body``, ``palm_body``, ``palm_center_site``, ``wrist_joints``,
``fingers``, ``joint_names``, ``grasp_fingers``, ``pad_sites``, ``tip_geoms``, ``tip_bodies``,
``flexion_joint_index``, ``open_fingers_rad``, ``park_fingers_rad``, ``idle_fingers_rad`` (or
``ring_clear_rad`` when one finger is idle), ``pad_band_m``, ``pad_depth_m``,
``squeeze_force_N``, ``servo`` (``kp_Nm_per_rad``, ``torque_limit_Nm``, ``stall_torque_Nm``),
``reach`` (``max_pad_distance_m``: pairs ``th-ff``, ``th-mf``, ``ff-mf`` named by finger),
optionally ``park_wrist_m`` and ``ik_tol_m`` (default 1 mm).

The MJCF is compiled once to check the data against it: the joint order, the sites, geoms and
bodies named, and that the servo numbers agree with the actuators. A finger's contact geoms are
the geoms of its tip body and of that body's parent (the distal link).

A ``variants`` entry names documented alternatives of the same hand (e.g. ``"stall"``: the
servos' stall torque instead of their current-limited torque): each lists the keys it replaces
(``servo`` entries merge into the base's). ``load_hand_folder(folder, name, variant=...)`` gives
that spec; its simulator model is the MJCF with the finger actuators' force range set to the
variant's ``servo.torque_limit_Nm`` (the kinematics are the file's).
"""

from __future__ import annotations

import json
from functools import partial
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from dexgrasp_env.errors import AssetError
from dexgrasp_env.hand.spec import N_WRIST, HandSpec, ServoSpec

HAND_FILE = "hand.json"


def load_hand_folder(folder: str | Path, name: str | None = None, variant: str | None = None) -> HandSpec:
    """The :class:`HandSpec` of a hand folder (see the module docstring).

    Args:
        folder: the folder holding ``hand.json`` and the MJCF it names.
        name: the registry name (default: ``hand.json``'s ``name``).
        variant: one of ``hand.json``'s ``variants`` (None: the hand as its MJCF is).

    Raises:
        AssetError: a missing file or key, an unknown variant, or data that disagrees with the MJCF.
    """
    folder = Path(folder)
    path = folder / HAND_FILE
    if not path.is_file():
        raise AssetError(f"hand folder {folder} has no {HAND_FILE}")
    data = json.loads(path.read_text())
    try:
        spec = _spec(folder, data, name or str(data["name"]))
        if variant is None:
            return spec
        return _variant(spec, data, variant)
    except KeyError as err:
        raise AssetError(f"{path}: missing key {err.args[0]!r} (see dexgrasp_env.hand.folder)") from err


def _variant(spec: HandSpec, data: dict[str, Any], variant: str) -> HandSpec:
    from dataclasses import replace

    variants = data.get("variants", {})
    if variant not in variants:
        raise AssetError(f"hand {spec.name!r} has no variant {variant!r}; variants: {sorted(variants)}")
    v = variants[variant]
    torque = float(v.get("servo", {}).get("torque_limit_Nm", spec.servo.torque_limit))
    fields: dict[str, Any] = {"servo": replace(spec.servo, torque_limit=torque),
                              "source": f"{spec.source} (variant {variant})",
                              "builder": partial(_with_torque, spec.mjcf, spec.joint_names[N_WRIST:], torque)}
    if "pad_band_m" in v:
        fields["pad_band"] = tuple(float(x) for x in v["pad_band_m"])
    if "pad_depth_m" in v:
        fields["pad_depth"] = float(v["pad_depth_m"])
    if "squeeze_force_N" in v:
        fields["squeeze_force"] = tuple(float(x) for x in v["squeeze_force_N"])
    if "ik_tol_m" in v:
        fields["ik_tol"] = float(v["ik_tol_m"])
    return replace(spec, **fields)


def _with_torque(mjcf: Path, finger_joints: tuple[str, ...], torque: float) -> mujoco.MjSpec:
    """The MJCF's ``MjSpec`` with the finger actuators' force range +-``torque`` N m."""
    spec = mujoco.MjSpec.from_file(str(mjcf))
    for act in spec.actuators:
        if act.target in finger_joints:
            act.forcerange = [-torque, torque]
    return spec


def _spec(folder: Path, d: dict[str, Any], name: str) -> HandSpec:
    mjcf = folder / d["mjcf"]
    if not mjcf.is_file():
        raise AssetError(f"hand {name!r}: MJCF {mjcf} not found")
    model = mujoco.MjModel.from_xml_path(str(mjcf))
    fingers = tuple(d["fingers"])
    wrist = tuple(d["wrist_joints"])
    joints = tuple(d["joint_names"])
    if len(wrist) != N_WRIST or joints[:N_WRIST] != wrist:
        raise AssetError(f"hand {name!r}: joint_names must start with the {N_WRIST} wrist joints {wrist}")
    per_finger = tuple(tuple(j for j in joints[N_WRIST:] if _finger_of(j, fingers) == f) for f in fingers)
    if sum(per_finger, ()) != joints[N_WRIST:]:
        raise AssetError(f"hand {name!r}: finger joints must be grouped by finger in {fingers} order")
    model_joints = tuple(model.joint(i).name for i in range(model.njnt))
    if model_joints != joints:
        raise AssetError(f"hand {name!r}: the MJCF's joints {model_joints} differ from joint_names {joints}")
    for kind, key in ((mujoco.mjtObj.mjOBJ_SITE, "pad_sites"), (mujoco.mjtObj.mjOBJ_GEOM, "tip_geoms"),
                      (mujoco.mjtObj.mjOBJ_BODY, "tip_bodies")):
        for f in fingers:
            if mujoco.mj_name2id(model, kind, d[key][f]) < 0:
                raise AssetError(f"hand {name!r}: {key}[{f!r}] = {d[key][f]!r} is not in the MJCF")
    servo = _servo(name, d["servo"], model, joints[N_WRIST:])
    reach = d["reach"]["max_pad_distance_m"]
    g = tuple(d["grasp_fingers"])
    idle = _idle(d, fingers, g)
    return HandSpec(
        name=name, mjcf=mjcf, wrist_joints=wrist, fingers=fingers, finger_joints=per_finger,
        grasp_fingers=g,  # type: ignore[arg-type]
        pad_sites=tuple(d["pad_sites"][f] for f in fingers),
        tip_geoms=tuple(d["tip_geoms"][f] for f in fingers),
        contact_geoms=tuple(_contact_geoms(model, d["tip_bodies"][f]) for f in fingers),
        flexion=tuple(tuple(int(i) for i in d["flexion_joint_index"][f]) for f in fingers),
        open_fingers=_floats(d["open_fingers_rad"]), park_fingers=_floats(d["park_fingers_rad"]),
        idle_fingers=tuple((f, _floats(p)) for f, p in idle.items()),
        pad_band=tuple(float(x) for x in d["pad_band_m"]),  # type: ignore[arg-type]
        pad_depth=float(d["pad_depth_m"]), ik_tol=float(d.get("ik_tol_m", 1e-3)),
        squeeze_force=tuple(float(x) for x in d["squeeze_force_N"]),  # type: ignore[arg-type]
        max_finger_gap=float(reach[f"{g[1]}-{g[2]}"]),
        max_thumb_reach=max(float(reach[f"{g[0]}-{g[1]}"]), float(reach[f"{g[0]}-{g[2]}"])),
        servo=servo,
        park_wrist=tuple(float(x) for x in d.get("park_wrist_m", (0.0, 0.0, 0.6))),  # type: ignore[arg-type]
        root_body=str(d["root_body"]), palm_body=str(d["palm_body"]),
        palm_center_site=str(d["palm_center_site"]), source=str(folder),
    )


def _finger_of(joint: str, fingers: tuple[str, ...]) -> str | None:
    hits = [f for f in fingers if joint.startswith(f)]
    return max(hits, key=len) if hits else None


def _floats(values: Any) -> tuple[float, ...]:
    return tuple(float(x) for x in values)


def _idle(d: dict[str, Any], fingers: tuple[str, ...], grasp: tuple[str, ...]) -> dict[str, Any]:
    if "idle_fingers_rad" in d:
        return {f: d["idle_fingers_rad"][f] for f in fingers if f not in grasp}
    idle = [f for f in fingers if f not in grasp]
    if len(idle) != 1:
        raise KeyError("idle_fingers_rad")
    return {idle[0]: d["ring_clear_rad"]}


def _contact_geoms(model: mujoco.MjModel, tip_body: str) -> tuple[str, ...]:
    tip = model.body(tip_body).id
    parent = int(model.body_parentid[tip])
    ids = np.flatnonzero((model.geom_bodyid == tip) | (model.geom_bodyid == parent))
    return tuple(model.geom(int(i)).name for i in ids if model.geom(int(i)).name)


def _servo(name: str, s: dict[str, Any], model: mujoco.MjModel, finger_joints: tuple[str, ...]) -> ServoSpec:
    kp, limit = float(s["kp_Nm_per_rad"]), float(s["torque_limit_Nm"])
    for j in finger_joints:
        act = model.actuator(j)
        if not (np.isclose(act.gainprm[0], kp) and np.allclose(np.abs(act.forcerange), limit)):
            raise AssetError(f"hand {name!r}: actuator {j!r} has kp {act.gainprm[0]}, force range "
                             f"{act.forcerange.tolist()}; hand.json says kp {kp}, +-{limit} N m")
    return ServoSpec(kp=kp, torque_limit=limit, stall_torque=float(s.get("stall_torque_Nm", float("nan"))))


__all__ = ["HAND_FILE", "load_hand_folder"]
