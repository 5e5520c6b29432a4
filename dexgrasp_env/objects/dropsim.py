"""Drop simulation: many copies of one object fall onto a plane in one MuJoCo model.

The copies share the mesh assets and do not collide with each other (contype/conaffinity bits),
so one ``mj_step`` advances every drop. Contact is stiff (MuJoCo defaults softened far less):
timestep 2 ms, implicitfast, elliptic cones, condim 4 (torsional friction stops spinning),
solref 0.005 1, as in the default physics preset (docs/physics.md).
"""

from __future__ import annotations

import mujoco
import numpy as np

from dexgrasp_env.errors import SimulationError
from dexgrasp_env.objects.asset import ObjectAsset
from dexgrasp_env.objects.mjcf import add_body, add_meshes

TIMESTEP = 0.002  # s
FRICTION = (1.0, 0.01, 1e-4)
SOLREF = (0.005, 1.0)
SETTLE_SPEED = (0.005, 0.05)  # m/s linear, rad/s angular: a drop is at rest below both
CHECK_EVERY = 25  # steps between settle checks


def drop_model(asset: ObjectAsset, n: int) -> mujoco.MjModel:
    """A model with a ground plane (z = 0) and ``n`` free copies ``drop{i}`` of ``asset``."""
    spec = mujoco.MjSpec()
    spec.option.timestep = TIMESTEP
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = 10.0
    spec.worldbody.add_geom(
        name="ground", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 1], contype=1, conaffinity=2,
        condim=4, friction=list(FRICTION), solref=list(SOLREF),
    )
    meshes = add_meshes(spec, asset, prefix="drop", visual=False)
    for i in range(n):
        add_body(spec, asset, f"drop{i}", meshes)
    for geom in spec.geoms:
        if geom.name != "ground":
            geom.contype, geom.conaffinity, geom.condim = 2, 1, 4
            geom.friction, geom.solref = list(FRICTION), list(SOLREF)
    return spec.compile()


def simulate_drops(
    asset: ObjectAsset, quats: np.ndarray, height: float, max_time: float
) -> tuple[np.ndarray, np.ndarray]:
    """Drop copies of ``asset`` released at rest in orientations ``quats`` (n, 4), lowest point
    ``height`` m above the plane; run until all rest or ``max_time`` s.

    Returns the final orientations (n, 4) (w, x, y, z) and a settled flag per drop (n,).
    """
    n = len(quats)
    model = drop_model(asset, n)
    data = mujoco.MjData(model)
    qpos = data.qpos.reshape(n, 7)
    for i, quat in enumerate(quats):
        qpos[i, :3] = asset.rest_position(quat) + [0.0, 0.0, height]
        qpos[i, 3:] = quat / np.linalg.norm(quat)
    mujoco.mj_forward(model, data)
    settled = np.zeros(n, dtype=bool)
    for _ in range(int(round(max_time / TIMESTEP / CHECK_EVERY))):
        mujoco.mj_step(model, data, nstep=CHECK_EVERY)
        vel = data.qvel.reshape(n, 6)
        settled = (np.linalg.norm(vel[:, :3], axis=1) < SETTLE_SPEED[0]) & (
            np.linalg.norm(vel[:, 3:], axis=1) < SETTLE_SPEED[1]
        )
        if settled.all() and data.time > 0.2:
            break
    if not np.all(np.isfinite(data.qpos)):
        raise SimulationError(f"drop simulation of {asset.name!r} diverged (NaN state)")
    final = data.qpos.reshape(n, 7)[:, 3:].copy()
    return final / np.linalg.norm(final, axis=1, keepdims=True), settled
