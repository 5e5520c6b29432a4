"""Milliseconds per point-cloud observation: 4 fused depth cameras at two sizes vs surface sampling.

Run: ``python benchmarks/bench_perception.py [--object sugar_box] [--repeats 20] [--points 1024]``.
Each camera costs two renders (depth, then geom segmentation) plus the back-projection.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

import dexgrasp_env  # noqa: F401 - first: its platform-aware MUJOCO_GL default precedes mujoco
from dexgrasp_env.objects import load_object
from dexgrasp_env.sim.perception import DepthCameraRig, resample, surface_points
from dexgrasp_env.sim.physics import Physics
from dexgrasp_env.sim.scene import SceneConfig, build_scene


def _time(fn, repeats: int) -> float:
    fn()  # warm-up (GL context, caches)
    start = time.perf_counter()
    for _ in range(repeats):
        fn()
    return (time.perf_counter() - start) / repeats * 1e3


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--object", default="sugar_box")
    p.add_argument("--repeats", type=int, default=20)
    p.add_argument("--points", type=int, default=1024)
    args = p.parse_args()
    asset = load_object(args.object)
    model = build_scene(asset, SceneConfig(camera_size=(640, 480)))
    physics = Physics(model)
    physics.set_object_pose(asset.rest_position(asset.eval_quat), asset.eval_quat)
    rng = np.random.default_rng(0)
    pos, quat = physics.object_pose()
    rows = [
        (
            "surface (mesh sampling)",
            "-",
            _time(
                lambda: resample(
                    surface_points(asset.mesh, pos, quat, args.points, rng),
                    args.points,
                    rng,
                    0.0,
                ),
                args.repeats,
            ),
            None,
        )
    ]
    for w, h in ((320, 240), (640, 480)):
        with DepthCameraRig(model, width=w, height=h) as rig:
            n_obj = sum(len(c) for c in rig.camera_points(physics.data))
            ms = _time(
                lambda: rig.point_cloud(physics.data, args.points, rng), args.repeats
            )
        rows.append((f"4 depth cameras {w}x{h}", f"{w}x{h}", ms, n_obj))
    base = rows[0][2]
    print(
        f"object {args.object}, {args.points} points, {args.repeats} repeats, "
        f"MUJOCO_GL={os.environ.get('MUJOCO_GL', '<unset>')}"
    )
    print(f"| {'mode':26} | {'ms / obs':>9} | {'x surface':>9} | {'object px':>9} |")
    print(f"|{'-' * 28}|{'-' * 11}|{'-' * 11}|{'-' * 11}|")
    for name, _, ms, n in rows:
        print(f"| {name:26} | {ms:9.2f} | {ms / base:9.1f} | {n if n else '-':>9} |")


if __name__ == "__main__":
    main()
