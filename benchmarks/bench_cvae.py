"""CVAE benchmark: the issue's goals, measured on a checkpoint, printed as one table.

    python benchmarks/bench_cvae.py --data DIR                 # shipped checkpoint, DIR its dataset
    python benchmarks/bench_cvae.py --data DIR --checkpoint RUN/best.pt --json out.json

Rows:
- reconstruction: mean contact-point error (cm), z = posterior mean, on the held-out rest poses
  of the checkpoint's split (or, with ``--test-data DIR``, on every pose of DIR: the records a
  random split held out), from the dataset's stored clouds and from the env's 4-camera
  clouds of the same rest poses (dataset contacts moved into the env's object pose);
- surface distance: median distance (cm) of prior-sample points to the true object surface,
  held-out poses (dataset and camera clouds) and the 20 evaluation objects (camera clouds);
- diversity: distinct placements among 64 prior samples on the upright sugar box (greedy
  clustering: a placement joins a cluster when all three fingers are within 2 cm);
- feasible fraction: samples snapped to the nearest cloud points (normals from the true mesh)
  and the exact wrench test at mu = 0.5, versus random triplets of the same cloud, per set;
- inference: median time of ``sample(cloud of 1024 points, 64)``, 2 threads (and CUDA if present).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import dexgrasp_env  # noqa: F401 - registers DexGrasp-v0; first: its MUJOCO_GL default precedes mujoco
import gymnasium as gym  # noqa: E402
import numpy as np  # noqa: E402
import torch  # noqa: E402
import trimesh  # noqa: E402
from scipy.spatial import cKDTree  # noqa: E402
from scipy.spatial.transform import Rotation  # noqa: E402

from dexgrasp_agents import load_cvae  # noqa: E402
from dexgrasp_dataset import load  # noqa: E402
from dexgrasp_env.grasp import MeshDistance, is_wrench_feasible  # noqa: E402
from dexgrasp_env.objects import list_objects, load_object  # noqa: E402

MU = 0.5
N_SAMPLES = 64


def _rot(pose: np.ndarray) -> np.ndarray:
    return Rotation.from_quat(np.asarray(pose[3:7], float), scalar_first=True).as_matrix()


def _to_object(points: np.ndarray, pose: np.ndarray) -> np.ndarray:
    return (points - pose[:3]) @ _rot(pose)


def _to_world(points: np.ndarray, pose: np.ndarray) -> np.ndarray:
    return points @ _rot(pose).T + pose[:3]


class Scene:
    """One observed object: world cloud (N, 3), object pose (7,), mesh (object frame)."""

    def __init__(self, name: str, cloud: np.ndarray, pose: np.ndarray, mesh: trimesh.Trimesh):
        self.name, self.cloud, self.pose, self.mesh = name, np.asarray(cloud, float), pose, mesh

    def surface_distance(self, pts: np.ndarray) -> np.ndarray:
        return MeshDistance.of(self.mesh).distance_and_sign(_to_object(pts.reshape(-1, 3),
                                                                       self.pose))[0]

    def normals_at(self, pts: np.ndarray) -> np.ndarray:
        local = _to_object(pts.reshape(-1, 3), self.pose)
        _, _, tri = trimesh.proximity.closest_point(self.mesh, local)
        return (self.mesh.face_normals[tri] @ _rot(self.pose).T).reshape(pts.shape)


def camera_scene(name: str, seed: int, rest_pose: int | None = None) -> Scene:
    env = gym.make("DexGrasp-v0", object_name=name)
    try:
        opts = {} if rest_pose is None else {"rest_pose": rest_pose}
        obs, info = env.reset(seed=seed, options=opts)
        return Scene(name, obs["point_cloud"], np.asarray(info["object_pose"], float),
                     load_object(name).mesh)
    finally:
        env.close()


def feasible_fraction(scene: Scene, placements: np.ndarray, rng: np.random.Generator,
                      n_random: int = 2000) -> tuple[float, float]:
    """(fraction of placements feasible after snapping, fraction of random cloud triplets)."""
    tree = cKDTree(scene.cloud)
    snapped = scene.cloud[tree.query(placements.reshape(-1, 3))[1]].reshape(-1, 3, 3)
    ok = _feasible(scene, snapped)
    tri = np.array([rng.choice(len(scene.cloud), 3, replace=False) for _ in range(n_random)])
    return float(ok.mean()), float(_feasible(scene, scene.cloud[tri]).mean())


def _feasible(scene: Scene, triplets: np.ndarray) -> np.ndarray:
    distinct = np.ones(len(triplets), bool)
    for a, b in ((0, 1), (0, 2), (1, 2)):
        distinct &= np.linalg.norm(triplets[:, a] - triplets[:, b], axis=1) > 1e-6
    out = np.zeros(len(triplets), bool)
    if distinct.any():
        t = triplets[distinct]
        out[distinct] = is_wrench_feasible(t, scene.normals_at(t), MU)
    return out


def distinct_placements(points: np.ndarray, radius: float = 0.02) -> int:
    """Greedy leader clustering of (n, 3, 3) placements: all 3 fingers within ``radius``."""
    leaders: list[np.ndarray] = []
    for p in points:
        if not any(np.linalg.norm(p - q, axis=1).max() < radius for q in leaders):
            leaders.append(p)
    return len(leaders)


def _samples(model, cloud: np.ndarray, seed: int) -> np.ndarray:
    gen = torch.Generator().manual_seed(seed)
    return model.sample(cloud, N_SAMPLES, generator=gen).points.double().numpy()


def reconstruction(model, reader, test_keys, max_rows: int, seed: int) -> dict:
    """Held-out poses: errors from dataset clouds and from camera clouds of the same poses."""
    out: dict = {"dataset_cm": [], "camera_cm": [], "pose_check_deg": []}
    scenes = {"dataset": [], "camera": []}
    for obj, pose_idx in test_keys:
        shard = [s for s in reader.shards if s.name == f"shard-{obj}-{pose_idx:02d}.parquet"]
        b = next(reader.batches(max_rows, shards=shard, dtype=torch.float64))
        n = len(b["contacts"])
        cloud = b["point_cloud"][0, : int(b["point_count"][0])].numpy()
        ds_pose = b["rest_pose"][0].numpy()
        rec = model.reconstruct(b["point_cloud"][:n], b["contacts"]).double().numpy()
        out["dataset_cm"].append(100 * np.linalg.norm(rec - b["contacts"].numpy(), axis=-1).mean())
        mesh = load_object(obj).mesh
        scenes["dataset"].append(Scene(obj, cloud, ds_pose, mesh))
        cam = camera_scene(obj, seed, rest_pose=pose_idx)
        scenes["camera"].append(cam)
        # same rest pose? the env's rotation must be the dataset's up to a yaw about world z
        rel = _rot(cam.pose) @ _rot(ds_pose).T
        out["pose_check_deg"].append(float(np.degrees(np.arccos(np.clip(rel[2, 2], -1, 1)))))
        contacts = _to_world(_to_object(b["contacts"].numpy().reshape(-1, 3), ds_pose), cam.pose)
        contacts = contacts.reshape(-1, 3, 3)
        clouds = np.repeat(cam.cloud[None], n, 0)
        rec_c = model.reconstruct(clouds, contacts).double().numpy()
        out["camera_cm"].append(100 * np.linalg.norm(rec_c - contacts, axis=-1).mean())
    return out | {"scenes": scenes}


def inference_ms(model, cloud: np.ndarray, device: str = "cpu", repeats: int = 20) -> float:
    m = model.to(device)
    x = torch.as_tensor(cloud, dtype=torch.float32, device=device)
    times = []
    for i in range(repeats + 3):
        if device == "cuda":
            torch.cuda.synchronize()
        t0 = time.perf_counter()
        m.sample(x, N_SAMPLES, generator=torch.Generator(device=device).manual_seed(i))
        if device == "cuda":
            torch.cuda.synchronize()
        times.append(time.perf_counter() - t0)
    model.to("cpu")
    return 1000 * float(np.median(times[3:]))


def run(args: argparse.Namespace) -> dict:
    torch.set_num_threads(args.threads)
    model = load_cvae(args.checkpoint)
    info = model.checkpoint_info
    reader = load(args.data)
    test_keys = [tuple(k) for k in info["split"]["test"]]
    if args.test_data:  # records never trained on, from the training poses (a random split)
        reader = load(args.test_data)
        test_keys = sorted({(o, int(p)) for o, p in zip(
            *(reader.table(["object", "rest_pose_index"]).column(c).to_pylist()
              for c in ("object", "rest_pose_index")))})
    rng = np.random.default_rng(args.seed)
    res: dict = {"checkpoint": str(args.checkpoint or "shipped"), "epoch": info["epoch"],
                 "test_poses": test_keys, "test_data": args.test_data,
                 "train_records": info.get("train", {}).get("train_records")}
    sets: dict = {}
    if test_keys:  # a checkpoint trained on every pose (--test-per-object 0) has none held out
        rec = reconstruction(model, reader, test_keys, args.max_rows, args.seed)
        res["reconstruction_cm"] = {"dataset": float(np.mean(rec["dataset_cm"])),
                                    "camera": float(np.mean(rec["camera_cm"])),
                                    "per_pose_dataset": rec["dataset_cm"],
                                    "per_pose_camera": rec["camera_cm"],
                                    "pose_tilt_vs_dataset_deg": rec["pose_check_deg"]}
        sets = {"held-out (dataset clouds)": rec["scenes"]["dataset"],
                "held-out (camera clouds)": rec["scenes"]["camera"]}
    for s in ("seen", "familiar", "novel"):
        sets[f"{s} (camera clouds)"] = [camera_scene(o, args.seed) for o in list_objects(s)]
    res["sets"] = {}
    for label, scenes in sets.items():
        dists, fc, fr = [], [], []
        for sc in scenes:
            pts = _samples(model, sc.cloud, args.seed)
            dists.append(sc.surface_distance(pts))
            a, b = feasible_fraction(sc, pts, rng)
            fc.append(a)
            fr.append(b)
        res["sets"][label] = {"objects": len(scenes),
                              "median_surface_cm": 100 * float(np.median(np.concatenate(dists))),
                              "feasible_cvae": float(np.mean(fc)),
                              "feasible_random": float(np.mean(fr)),
                              "ratio": float(np.mean(fc) / max(np.mean(fr), 1e-9))}
    sugar = camera_scene("sugar_box", args.seed)
    res["diversity_sugar_box_upright"] = distinct_placements(_samples(model, sugar.cloud,
                                                                      args.seed))
    res["inference_ms_cpu"] = inference_ms(model, sugar.cloud)
    if torch.cuda.is_available():
        res["inference_ms_cuda"] = inference_ms(model, sugar.cloud, "cuda")
    return res


def table(res: dict) -> str:
    r = res.get("reconstruction_cm")
    held = (f"every pose of {res['test_data']}" if res.get("test_data") else
            res["test_poses"] or "none (trained on every pose: no held-out rows)")
    lines = [f"CVAE benchmark: {res['checkpoint']} (epoch {res['epoch']}, trained on "
             f"{res.get('train_records') or 'unrecorded'} records), held-out: {held}",
             f"{'metric':<58}{'value':>10}{'goal':>10}"]
    if r is not None:
        lines += [f"{'test reconstruction error, dataset clouds (cm/contact)':<58}"
                  f"{r['dataset']:>10.2f}{'<= 0.5':>10}",
                  f"{'test reconstruction error, camera clouds (cm/contact)':<58}"
                  f"{r['camera']:>10.2f}{'<= 0.5':>10}"]
    for label, s in res["sets"].items():
        lines.append(f"{'median surface distance, ' + label + ' (cm)':<58}"
                     f"{s['median_surface_cm']:>10.2f}{'<= 1':>10}")
    for label, s in res["sets"].items():
        lines.append(f"{'feasible snapped / random, ' + label:<58}"
                     f"{s['feasible_cvae']:>5.3f}/{s['feasible_random']:<5.3f}"
                     f"{'x' + format(s['ratio'], '.1f'):>9}")
    lines.append(f"{'distinct placements of 64, upright sugar box (2 cm)':<58}"
                 f"{res['diversity_sugar_box_upright']:>10d}{'>= 10':>10}")
    lines.append(f"{'inference, 64 samples, 1024-point cloud, CPU (ms)':<58}"
                 f"{res['inference_ms_cpu']:>10.1f}{'<= 20':>10}")
    if "inference_ms_cuda" in res:
        lines.append(f"{'inference, 64 samples, CUDA (ms)':<58}{res['inference_ms_cuda']:>10.1f}")
    return "\n".join(lines)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--data", required=True, help="the dataset the checkpoint was trained on")
    p.add_argument("--checkpoint", default=None, help="default: the shipped checkpoint")
    p.add_argument("--test-data", default=None,
                   help="score reconstruction on every pose of this dataset instead of the "
                        "checkpoint's held-out poses (the test side of `dexgrasp-dataset subset "
                        "--rest`: a random split of records)")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--max-rows", type=int, default=1000, help="grasps per held-out pose")
    p.add_argument("--json", default=None, help="also write the numbers here")
    args = p.parse_args()
    res = run(args)
    print(table(res))
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=1, default=float))


if __name__ == "__main__":
    main()
