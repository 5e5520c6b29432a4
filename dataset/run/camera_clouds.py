"""Camera clouds per (object, rest pose): K fused 4-camera clouds rendered as DexGrasp-v0 observes.

The dataset's own cloud of a rest pose is a Poisson-disk sample of the whole visible surface; a
policy sees the env's fused, partial depth-camera cloud instead (``observation["point_cloud"]``:
4 cameras, 1,024 points, the object segmented by geom id). For every (object, rest pose) with a
published shard this module renders K such clouds in the env itself (``DexGraspEnv`` with the
scene's cameras, its ``n_points`` and segmentation, ``settle_time=0`` so the object stays exactly
where it is put), each with the object at the rest pose turned by a seeded yaw about the vertical
through its position (uniform in +-``yaw_range``) and shifted by a seeded table offset (uniform in
+-``xy_range`` in x and y). Each cloud is stored with that object pose, so a record's contacts
(stored at the rest pose) move into the cloud's scene by
:func:`dexgrasp_dataset.io.augment.move_to_pose`.

Each rendered cloud also goes through the planners' one perception pipeline,
:func:`dexgrasp_env.perception.perceive` with ``settings.perception`` (the planners' default,
``SceneOptions().perception``: the convex hull, the table fitted), and is stored beside the raw
cloud as what it made of it: the segmented, denoised object points the planner's CVAE receives
(``model_cloud``) and the model's digest (``model_digest``), so a CVAE can be trained on what it
will see and a plan's logged digest traced to a stored cloud.

Randomness: cloud k of a task draws (yaw, shift x, shift y, reset seed) in that order from the
task's own stream ``stream_rng(seed, object, pose, "camera_clouds")``, k = 0, 1, ...; its
perception (the table fit) draws from ``stream_rng(seed, object, pose, "camera_clouds",
"perceive", k)``; so the clouds depend only on (run seed, object, pose, k) (the first K of a
larger K are the same), never on the worker or the order of the tasks. The env's ``reset(seed=reset_seed)`` seeds its
resampling of the fused pixels to 1,024 points.

Files: ``clouds-<object>-<pose>.parquet`` next to ``shard-<object>-<pose>.parquet``, published
atomically (:func:`~dexgrasp_dataset.io.shards.publish_shard`); a task whose file exists is
skipped, so a resumed run neither redoes nor loses clouds. ``meta/camera_clouds.json`` holds the
settings; a run with other settings on the same folder is refused.
"""

from __future__ import annotations

import time
import traceback
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from dexgrasp_dataset.caches import cached_asset, is_mesh_path
from dexgrasp_dataset.io import meta
from dexgrasp_dataset.io.camera_clouds import write_settings
from dexgrasp_dataset.io.schema import clouds_table
from dexgrasp_dataset.io.shards import (clouds_path, publish_shard, remove_stale_temporaries,
                                        safe_name, shard_path)
from dexgrasp_dataset.run.cloud_perception import perceived, perception_json
from dexgrasp_dataset.seeding import stream_rng
from dexgrasp_env.hand import DEFAULT_HAND
from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.perception import PerceptionConfig
from dexgrasp_env.sim.arena import CAMERA_SIZE
from dexgrasp_env.objects.loader import MESH_DENSITY

YAW_RANGE = float(np.pi)
"""Half-width (rad) of the uniform yaw of a camera cloud's object pose: the whole circle, so the
fixed cameras see every side of the object (the env's own placement uses +-30 deg)."""
XY_RANGE = 0.02
"""Half-width (m) of the uniform x and y table offset: the env's placement offset."""
STREAM = "camera_clouds"


@dataclass(frozen=True)
class CloudSettings:
    """How the camera clouds of a folder are rendered (stored in ``meta/camera_clouds.json``).

    Attributes:
        k: clouds per (object, rest pose) (>= 1).
        seed: the run seed the task streams derive from (the dataset's ``parameters.seed``).
        yaw_range: rad; xy_range: m (see :data:`YAW_RANGE`, :data:`XY_RANGE`).
        n_points, camera_size, point_noise: the env's observation settings (DexGrasp-v0's
            defaults: 1,024 points, 320 x 240 px depth images, no noise).
        hand, physics, mesh_density: the dataset's scene (from ``meta/info.json``).
        perception: how each cloud becomes the planners' model (default: the planners' own,
            ``PerceptionConfig()`` = ``SceneOptions().perception``).
    """

    k: int
    seed: int
    yaw_range: float = YAW_RANGE
    xy_range: float = XY_RANGE
    n_points: int = 1024
    camera_size: tuple[int, int] = CAMERA_SIZE
    point_noise: float = 0.0
    hand: str = DEFAULT_HAND
    physics: str = "default"
    mesh_density: float = MESH_DENSITY
    perception: PerceptionConfig = field(default_factory=PerceptionConfig)

    def __post_init__(self) -> None:
        if int(self.k) < 1:
            raise InvalidArgumentError(f"camera clouds per pose must be >= 1, got k={self.k}")
        if not (0 <= self.yaw_range <= np.pi and self.xy_range >= 0):
            raise InvalidArgumentError(f"need 0 <= yaw_range <= pi rad and xy_range >= 0 m, got "
                                       f"{self.yaw_range}, {self.xy_range}")

    def to_json(self) -> dict[str, Any]:
        """JSON-ready dict (what ``meta/camera_clouds.json`` stores), with the cameras' names."""
        from dexgrasp_env.sim.perception import DEFAULT_CAMERAS

        return {"k": int(self.k), "seed": int(self.seed), "yaw_range": float(self.yaw_range),
                "xy_range": float(self.xy_range), "n_points": int(self.n_points),
                "camera_size": [int(v) for v in self.camera_size],
                "point_noise": float(self.point_noise), "hand": self.hand,
                "physics": self.physics, "mesh_density": float(self.mesh_density),
                "cameras": list(DEFAULT_CAMERAS), "stream": STREAM,
                "perception": perception_json(self.perception)}

    @classmethod
    def of_dataset(cls, out_dir: Path, k: int) -> CloudSettings:
        """Settings for a dataset folder: its seed and scene from ``meta/info.json``."""
        p = meta.read_info(out_dir)["parameters"]
        return cls(k=int(k), seed=int(p["seed"]), hand=p["hand"],
                   physics=p.get("physics", "default"), mesh_density=float(p["mesh_density"]))


@dataclass
class CloudsResult:
    """One task's clouds (``table``) or its error, and the seconds it took."""

    spec: str
    name: str
    pose_index: int
    table: Any = None
    seconds: float = 0.0
    error: str | None = None


@dataclass
class CloudsSummary:
    """What :func:`add_camera_clouds` (or the camera phase of ``generate``) did."""

    written: list[Path] = field(default_factory=list)
    skipped: list[Path] = field(default_factory=list)
    failures: list[dict[str, Any]] = field(default_factory=list)
    seconds: float = 0.0


def object_poses(rest_pose: np.ndarray, settings: CloudSettings, name: str,
                 pose_index: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The K object poses of one task: ``(poses (K, 7), yaws (K,) rad, shifts (K, 2) m,
    reset_seeds (K,))`` from its own stream (module docstring); ``rest_pose`` (7,) position m +
    quaternion (w, x, y, z)."""
    from dexgrasp_env.rotations import yaw_quat

    rng = stream_rng(settings.seed, name, pose_index, STREAM)
    rest = np.asarray(rest_pose, float)
    quat_r = rest[3:7] / np.linalg.norm(rest[3:7])
    poses, yaws, shifts, seeds = [], [], [], []
    for _ in range(settings.k):
        yaw = float(rng.uniform(-settings.yaw_range, settings.yaw_range))
        shift = rng.uniform(-settings.xy_range, settings.xy_range, 2)
        seeds.append(int(rng.integers(0, 2**31 - 1)))
        quat = _quat_mul(yaw_quat(yaw), quat_r)
        poses.append(np.r_[rest[:3] + np.r_[shift, 0.0], quat / np.linalg.norm(quat)])
        yaws.append(yaw)
        shifts.append(shift)
    return np.array(poses), np.array(yaws), np.array(shifts), np.array(seeds, np.int64)


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


@lru_cache(maxsize=1)
def _env(spec: str, settings: CloudSettings):
    """A DexGrasp-v0 env of the object with the settings' observation (one per worker; holds a
    GL context)."""
    from dexgrasp_env.env.environment import DexGraspEnv

    kw: dict[str, Any] = {}
    if is_mesh_path(spec):
        asset = cached_asset(spec, settings.mesh_density)
        kw = {"object_path": spec, "object_mass": float(asset.mass)}
    return DexGraspEnv(object_name=spec if not kw else Path(spec).stem, hand=settings.hand,
                       physics=settings.physics, n_points=settings.n_points,
                       point_noise=settings.point_noise, camera_size=settings.camera_size,
                       settle_time=0.0, **kw)


def render_pose_clouds(spec: str, pose_index: int, rest_pose: np.ndarray,
                       settings: CloudSettings) -> CloudsResult:
    """The K camera clouds of one (object spec, rest pose index) as a table (never raises: an
    error comes back as text, like the grasp tasks)."""
    t0 = time.perf_counter()
    res = CloudsResult(spec=spec, name="", pose_index=int(pose_index))
    try:
        name = cached_asset(spec, settings.mesh_density).name
        res.name = name
        poses, yaws, shifts, seeds = object_poses(rest_pose, settings, name, pose_index)
        env = _env(spec, settings)
        clouds, rendered, models, digests = [], [], [], []
        for k, (pose, seed) in enumerate(zip(poses, seeds)):
            obs, info = env.reset(seed=int(seed), options={"object_pose": pose})
            clouds.append(np.asarray(obs["point_cloud"], np.float32))
            rendered.append(np.asarray(info["object_pose"], float))
            rng = stream_rng(settings.seed, name, pose_index, STREAM, "perceive", k)
            points, digest = perceived(clouds[-1], settings.perception, rng)
            models.append(points)
            digests.append(digest)
        res.table = clouds_table(name, pose_index, rest_pose, np.array(rendered), yaws, shifts,
                                 seeds, clouds, models, digests)
    except Exception:  # noqa: BLE001 - reported per task, the run continues
        res.error = traceback.format_exc()
    res.seconds = time.perf_counter() - t0
    return res


def _clouds_task(args: tuple[str, int, np.ndarray, CloudSettings]) -> CloudsResult:
    return render_pose_clouds(*args)


def cloud_jobs(out: Path, settings: CloudSettings, summary: CloudsSummary
               ) -> list[tuple[str, int, np.ndarray, CloudSettings]]:
    """One job per (object, rest pose) that has a published shard (empty ones included) and no
    clouds file; the rest pose (position, quaternion) from ``meta/object-<name>.json``, the pose
    the shard's records are stored at."""
    jobs = []
    for plan in (meta.read_json(p) for p in sorted((Path(out) / "meta").glob("object-*.json"))):
        for k, pose in enumerate(plan["poses"]):
            i = int(pose.get("index", k))
            if not shard_path(out, plan["name"], i).exists():
                continue
            target = clouds_path(out, plan["name"], i)
            if target.exists():
                summary.skipped.append(target)
                continue
            rest = np.r_[np.asarray(pose["position"], float), np.asarray(pose["quat"], float)]
            jobs.append((plan["spec"], i, rest, settings))
    return jobs


def render_missing(pool: Any, out: Path, settings: CloudSettings,
                   progress: bool = False) -> CloudsSummary:
    """Render and publish the clouds of every task without them (see :func:`cloud_jobs`), on
    ``pool``; failures go to ``meta/failed-clouds-<object>-<pose>.json``."""
    from tqdm import tqdm

    t0 = time.perf_counter()
    summary = CloudsSummary()
    write_settings(out, settings.to_json())
    jobs = cloud_jobs(out, settings, summary)
    bar = tqdm(total=len(jobs), desc="camera clouds", unit="pose", disable=not progress)
    for res in pool.imap_unordered(_clouds_task, jobs):
        tag = safe_name(res.name or Path(res.spec).stem)
        fail = meta.meta_dir(out) / f"failed-clouds-{tag}-{res.pose_index:02d}.json"
        if res.error is not None:
            record = {"object": res.spec, "pose_index": res.pose_index, "error": res.error}
            meta.write_json(fail, record)
            summary.failures.append(record)
        else:
            path = clouds_path(out, res.name, res.pose_index)
            publish_shard(res.table, path)
            fail.unlink(missing_ok=True)
            summary.written.append(path)
        bar.update(1)
    bar.close()
    summary.seconds = time.perf_counter() - t0
    return summary


def add_camera_clouds(out_dir: str | Path, k: int, *, workers: int = 1, backend: str = "process",
                      progress: bool = True) -> CloudsSummary:
    """Add K camera clouds per (object, rest pose) to an existing dataset folder, without
    touching its shards (module docstring); resumable like ``generate``.

    Args:
        out_dir: a folder written by ``dexgrasp-dataset generate``.
        k: clouds per rest pose (>= 1; must equal the folder's stored K if it has clouds).
        workers, backend: the worker pool (see :func:`~dexgrasp_dataset.run.pool.make_pool`).
    """
    from dexgrasp_dataset.run.pool import make_pool

    out = Path(out_dir)
    settings = CloudSettings.of_dataset(out, k)
    remove_stale_temporaries(out)
    pool = make_pool(backend, workers)
    try:
        return render_missing(pool, out, settings, progress)
    finally:
        pool.close()
        pool.join()


__all__ = ["XY_RANGE", "YAW_RANGE", "CloudSettings", "CloudsResult", "CloudsSummary",
           "add_camera_clouds", "cloud_jobs", "object_poses", "render_missing", "render_pose_clouds"]
