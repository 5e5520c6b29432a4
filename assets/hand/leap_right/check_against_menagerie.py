"""Compare leap_right.xml with MuJoCo Menagerie's LEAP hand (leap_hand/right_hand.xml).

Usage::

    python assets/hand/leap_right/check_against_menagerie.py MENAGERIE [--rev REV] [--random N] [--record]

``MENAGERIE`` is a bare git mirror of google-deepmind/mujoco_menagerie (files read with
``git --git-dir=MENAGERIE show REV:leap_hand/...``) or a directory holding
``leap_hand/right_hand.xml`` and ``leap_hand/assets/{tip,thumb_tip}.obj``. Only the reference's
kinematics and its two fingertip meshes are used (every other mesh is dropped before compiling).

Both models are compared in the project's palm frame (+z along the fingers, +x out of the
grasping side, +y towards the thumb, origin on the middle finger's MCP flexion axis where it meets
the middle finger's ab/adduction axis). The reference's palm frame maps to it by the fixed rotation
``R_MAP`` (palm +z = reference +x, palm +x = reference -z) and that origin. At each pose of
``hand.json``'s ``check_poses`` (and at ``--random`` uniform poses) the script prints:

- joint axes: angle between each of the 16 axes and the reference's (deg), and the distance of
  each joint's anchor from the reference's axis line (mm; a frame may slide along its own axis);
- pads (kinematic): each pad site against the same point carried by the reference's distal link
  (fixed to it at q = 0), i.e. whether the two chains move the fingertip alike (mm);
- pads (surface): signed distance of each pad site to the reference fingertip's collision hull
  (the convex hull of its tip mesh, as MuJoCo collides it; negative inside), mm;
- tip end: the pad capsule's end point against the point where the capsule's axis leaves the
  reference fingertip's hull (mm, + where the model's fingertip is longer).

Link lengths (distances between consecutive joint axes, and from the last axis to the fingertip
end) and joint ranges are printed once. ``--record`` writes the reference pad positions of the
named poses into hand.json (``check_poses.<pose>.reference_pads_palm_m``) for the offline test.
"""

from __future__ import annotations

import argparse
import json
import subprocess
from pathlib import Path

import mujoco
import numpy as np
from scipy.spatial import ConvexHull

HERE = Path(__file__).resolve().parent
MODEL = HERE / "leap_right.xml"
HAND_JSON = HERE / "hand.json"
FINGERS = ("ff", "mf", "rf", "th")
REF_FINGER = {"ff": "if", "mf": "mf", "rf": "rf", "th": "th"}
REF_JOINTS = {"ff": ("mcp", "rot", "pip", "dip"), "mf": ("mcp", "rot", "pip", "dip"),
              "rf": ("mcp", "rot", "pip", "dip"), "th": ("cmc", "axl", "mcp", "ipl")}
JOINT_MAP = {f"{f}j{i}": f"{REF_FINGER[f]}_{REF_JOINTS[f][i]}" for f in FINGERS for i in range(4)}
REF_DISTAL = {f: f"{REF_FINGER[f]}_ds" for f in FINGERS}
REF_TIP_MESH = {"ff": "tip", "mf": "tip", "rf": "tip", "th": "thumb_tip"}
R_MAP = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
"""Columns: the project's palm axes x, y, z in the reference palm frame."""


def read_reference(source: Path, rev: str) -> tuple[str, dict[str, str], str]:
    """Reference XML text, tip OBJ texts and a label (the commit, for a git mirror)."""
    names = {"xml": "leap_hand/right_hand.xml", "tip": "leap_hand/assets/tip.obj",
             "thumb_tip": "leap_hand/assets/thumb_tip.obj"}
    if (source / "leap_hand" / "right_hand.xml").is_file():
        text = {k: (source / v).read_text() for k, v in names.items()}
        label = f"directory {source}"
    else:
        git = ["git", f"--git-dir={source}"]
        text = {k: subprocess.run([*git, "show", f"{rev}:{v}"], check=True, capture_output=True,
                                  text=True).stdout for k, v in names.items()}
        commit = subprocess.run([*git, "rev-parse", rev], check=True, capture_output=True, text=True)
        label = f"git {source} at {commit.stdout.strip()}"
    return text.pop("xml"), text, label


def reference_model(xml: str) -> mujoco.MjModel:
    """The reference hand with its meshes dropped and its palm at the world origin."""
    spec = mujoco.MjSpec.from_string(xml)
    for geom in list(spec.geoms):
        if geom.type == mujoco.mjtGeom.mjGEOM_MESH:
            if geom.name.endswith("_tip"):  # the tip mesh must sit in its body frame as given
                assert np.allclose(geom.pos, 0) and np.allclose(geom.quat, [1, 0, 0, 0]), geom.name
            spec.delete(geom)
    for mesh in list(spec.meshes):
        spec.delete(mesh)
    spec.body("palm").pos, spec.body("palm").quat = [0, 0, 0], [1, 0, 0, 0]
    return spec.compile()


def obj_vertices(text: str) -> np.ndarray:
    return np.array([[float(v) for v in line.split()[1:4]] for line in text.splitlines()
                     if line.startswith("v ")])


def line_distance(p1, u1, p2, u2) -> float:
    """Distance between the lines p1 + s u1 and p2 + t u2 (unit directions)."""
    n = np.cross(u1, u2)
    d = p2 - p1
    if np.linalg.norm(n) < 1e-9:
        return float(np.linalg.norm(d - (d @ u1) * u1))
    return float(abs(d @ n) / np.linalg.norm(n))


class Pair:
    """The project model and the reference, posed together, read in the project's palm frame."""

    def __init__(self, ref_xml: str, tips: dict[str, str]) -> None:
        self.m = mujoco.MjModel.from_xml_path(str(MODEL))
        self.r = reference_model(ref_xml)
        self.d, self.rd = mujoco.MjData(self.m), mujoco.MjData(self.r)
        self.ref_qadr = [self.r.jnt_qposadr[self.r.joint(JOINT_MAP[j]).id] for j in JOINT_MAP]
        self.my_qadr = [self.m.jnt_qposadr[self.m.joint(j).id] for j in JOINT_MAP]
        self.hulls = {f: ConvexHull(obj_vertices(tips[REF_TIP_MESH[f]])) for f in FINGERS}
        self.tipverts = {f: obj_vertices(tips[REF_TIP_MESH[f]]) for f in FINGERS}
        self.set(np.zeros(16))
        jm, jr = self.r.joint("mf_mcp").id, self.r.joint("mf_rot").id
        a, u = self.rd.xanchor[jm], self.rd.xaxis[jm]  # closest point of mcp axis to rot axis
        b, v = self.rd.xanchor[jr], self.rd.xaxis[jr]
        w = a - b
        s = ((u @ v) * (v @ w) - (w @ u)) / (1 - (u @ v) ** 2)
        self.origin = a + s * u
        self.pad_local = {}
        for f in FINGERS:  # each pad site as a point of the reference's distal link, at q = 0
            x, rot = self.ref_frame(REF_DISTAL[f])
            self.pad_local[f] = rot.T @ (self.pad(f) - x)

    def set(self, fingers: np.ndarray) -> None:
        """Both hands at finger joints ``fingers`` (16, our order), wrist at zero."""
        self.d.qpos[:] = 0
        self.rd.qpos[:] = 0
        self.d.qpos[self.my_qadr] = fingers
        self.rd.qpos[self.ref_qadr] = fingers
        mujoco.mj_kinematics(self.m, self.d)
        mujoco.mj_kinematics(self.r, self.rd)
        self.palm_x = self.d.body("palm").xpos.copy()
        self.palm_r = self.d.body("palm").xmat.reshape(3, 3).copy()

    def mine(self, p: np.ndarray, vector: bool = False) -> np.ndarray:
        return self.palm_r.T @ (p if vector else p - self.palm_x)

    def ref(self, p: np.ndarray, vector: bool = False) -> np.ndarray:
        return R_MAP.T @ (p if vector else p - self.origin)

    def ref_frame(self, body: str) -> tuple[np.ndarray, np.ndarray]:
        """Pose of a reference body in the project's palm frame."""
        b = self.r.body(body).id
        return self.ref(self.rd.xpos[b]), R_MAP.T @ self.rd.xmat[b].reshape(3, 3)

    def pad(self, f: str) -> np.ndarray:
        return self.mine(self.d.site(f"{f}_pad").xpos)

    def axes(self) -> tuple[np.ndarray, np.ndarray]:
        """Per finger joint: axis angle error (deg) and anchor distance from the ref axis line (m)."""
        ang, off = [], []
        for mine, ref in JOINT_MAP.items():
            i, k = self.m.joint(mine).id, self.r.joint(ref).id
            u, v = self.mine(self.d.xaxis[i], True), self.ref(self.rd.xaxis[k], True)
            ang.append(np.degrees(np.arccos(np.clip(u @ v, -1, 1))))
            w = self.mine(self.d.xanchor[i]) - self.ref(self.rd.xanchor[k])
            off.append(np.linalg.norm(w - (w @ v) * v))
        return np.array(ang), np.array(off)

    def tip_end(self, f: str) -> tuple[np.ndarray, np.ndarray]:
        """The pad capsule's end point (palm frame) and the point where its axis, from the capsule's
        distal sphere centre outwards, leaves the reference fingertip's hull."""
        g = self.m.geom(f"{f}_tip").id
        c, axis = self.mine(self.d.geom_xpos[g]), self.mine(self.d.geom_xmat[g].reshape(3, 3)[:, 2], True)
        axis = axis if (self.pad(f) - c) @ axis > 0 else -axis
        r, h = self.m.geom_size[g][:2]
        x, rot = self.ref_frame(REF_DISTAL[f])
        start, u = rot.T @ (c + h * axis - x), rot.T @ axis  # in the reference distal frame
        eq = self.hulls[f].equations
        if np.max(eq[:, :3] @ start + eq[:, 3]) > 0:  # the sphere centre is outside the reference tip
            return c + (h + r) * axis, np.full(3, np.nan)
        ahead = eq[:, :3] @ u > 1e-12
        t = np.min(-(eq[ahead, 3] + eq[ahead, :3] @ start) / (eq[ahead, :3] @ u))
        return c + (h + r) * axis, x + rot @ (start + t * u)

    def pads(self) -> dict[str, np.ndarray]:
        """Per finger: (kinematic error m, signed distance to the reference hull m, tip-end error m)."""
        out = {}
        for f in FINGERS:
            x, rot = self.ref_frame(REF_DISTAL[f])
            carried = x + rot @ self.pad_local[f]
            local = rot.T @ (self.pad(f) - x)
            eq = self.hulls[f].equations
            surface = float(np.max(eq[:, :3] @ local + eq[:, 3]))
            a, b = self.tip_end(f)
            c = self.mine(self.d.geom_xpos[self.m.geom(f"{f}_tip").id])
            out[f] = np.array([np.linalg.norm(self.pad(f) - carried), surface,
                               np.linalg.norm(a - c) - np.linalg.norm(b - c)])
        return out

    def reference_pads(self) -> dict[str, list[float]]:
        out = {}
        for f in FINGERS:
            x, rot = self.ref_frame(REF_DISTAL[f])
            out[f] = [round(float(v), 6) + 0.0 for v in x + rot @ self.pad_local[f]]
        return out


def link_lengths(pair: Pair) -> list[tuple[str, float, float]]:
    pair.set(np.zeros(16))
    rows = []
    for f in FINGERS:
        mine = [(pair.mine(pair.d.xanchor[pair.m.joint(f"{f}j{i}").id]),
                 pair.mine(pair.d.xaxis[pair.m.joint(f"{f}j{i}").id], True)) for i in range(4)]
        ref = [(pair.ref(pair.rd.xanchor[pair.r.joint(JOINT_MAP[f"{f}j{i}"]).id]),
                pair.ref(pair.rd.xaxis[pair.r.joint(JOINT_MAP[f"{f}j{i}"]).id], True)) for i in range(4)]
        for i in range(3):
            rows.append((f"{f}j{i}-{f}j{i + 1}", line_distance(*mine[i], *mine[i + 1]),
                         line_distance(*ref[i], *ref[i + 1])))
        a, b = pair.tip_end(f)
        rows.append((f"{f}j3-tip end", line_distance(*mine[3], a, mine[3][1]),
                     line_distance(*ref[3], b, ref[3][1])))
    return rows


def compact_json(obj, indent: int = 0) -> str:
    """JSON with lists of numbers or strings kept on one line."""
    pad = "  " * (indent + 1)
    if isinstance(obj, dict):
        items = [f'{pad}{json.dumps(k)}: {compact_json(v, indent + 1)}' for k, v in obj.items()]
        return "{\n" + ",\n".join(items) + "\n" + "  " * indent + "}"
    return json.dumps(obj)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("menagerie", type=Path, help="bare git mirror or checkout of mujoco_menagerie")
    parser.add_argument("--rev", default="HEAD", help="revision of a git mirror (default HEAD)")
    parser.add_argument("--random", type=int, default=1000, help="random poses to add (default 1000)")
    parser.add_argument("--record", action="store_true", help="write reference pads into hand.json")
    parser.add_argument("--label", help="how to name the reference in the output (default: its path/commit)")
    args = parser.parse_args()
    xml, tips, label = read_reference(args.menagerie, args.rev)
    label = args.label or label
    pair = Pair(xml, tips)
    spec = json.loads(HAND_JSON.read_text())
    print(f"reference: {label}\nmodel: {MODEL.name}, palm origin in the reference palm frame (mm): "
          f"{np.round(1000 * pair.origin, 2).tolist()}\n")
    print("joint ranges (rad): model vs reference")
    bad = [j for j, k in JOINT_MAP.items()
           if not np.allclose(pair.m.jnt_range[pair.m.joint(j).id], pair.r.jnt_range[pair.r.joint(k).id])]
    print(f"  16 joints, {16 - len(bad)} equal" + (f"; differ: {bad}" if bad else "") + "\n")
    print("link lengths at q = 0 (mm): distance between consecutive joint axes; last: DIP/IP axis to tip end")
    print(f"  {'link':16s} {'model':>8s} {'reference':>10s} {'error':>7s}")
    for name, a, b in link_lengths(pair):
        print(f"  {name:16s} {1000 * a:8.2f} {1000 * b:10.2f} {1000 * (a - b):+7.2f}")
    poses = {k: np.array(v["fingers_rad"]) for k, v in spec["check_poses"].items()
             if isinstance(v, dict) and "fingers_rad" in v}
    lo = np.array([pair.r.jnt_range[pair.r.joint(k).id] for k in JOINT_MAP.values()])
    rng = np.random.default_rng(0)
    randoms = rng.uniform(lo[:, 0], lo[:, 1], size=(args.random, 16))
    print("\nper pose (palm frame): axis error max (deg), anchor off the reference axis max (mm), and per "
          "finger ff/mf/rf/th:\n  pad kinematic error (mm) | pad signed distance to the reference tip hull (mm)"
          " | tip end error (mm)")
    header = f"  {'pose':14s} {'axis':>6s} {'anchor':>6s} | {'pad kinematic':^23s} | {'pad to surface':^27s} | {'tip end':^23s}"
    print(header)
    rows = [(k, v[None]) for k, v in poses.items()] + ([(f"random x{args.random}", randoms)] if args.random else [])
    for name, qs in rows:
        ang, off, res = [], [], []
        for q in qs:
            pair.set(q)
            a, o = pair.axes()
            ang.append(a.max())
            off.append(o.max())
            pads = pair.pads()
            res.append(np.stack([pads[f] for f in FINGERS]))
        res = np.stack(res)  # (n, 4 fingers, 3 metrics)
        worst = np.take_along_axis(res, np.nan_to_num(np.abs(res), nan=np.inf).argmax(0)[None], 0)[0]
        kin = " ".join(f"{1000 * v:5.3f}" for v in worst[:, 0])
        surf = " ".join(f"{1000 * v:+6.2f}" for v in worst[:, 1])
        end = " ".join(f"{1000 * v:+5.2f}" for v in worst[:, 2])
        print(f"  {name:14s} {max(ang):6.3f} {1000 * max(off):6.3f} | {kin} | {surf} | {end}")
    if args.record:
        for name, q in poses.items():
            pair.set(q)
            spec["check_poses"][name]["reference_pads_palm_m"] = pair.reference_pads()
        spec["check_poses"]["reference_source"] = label
        HAND_JSON.write_text(compact_json(spec) + "\n")
        print(f"\nrecorded reference pads of {len(poses)} poses in {HAND_JSON.name}")


if __name__ == "__main__":
    main()
