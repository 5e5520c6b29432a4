"""Adding an :class:`ObjectAsset` to a ``mujoco.MjSpec`` as a free body.

MjSpec (MuJoCo's own editing API) is used rather than dm_control's PyMJCF because the meshes come
from memory (vertex arrays), which MjSpec takes directly without writing files.
Contact parameters are left at their defaults: the scene applies its physics preset to all geoms.
"""

from __future__ import annotations

import mujoco
import numpy as np
import trimesh

from dexgrasp_env.objects.asset import ObjectAsset

VISUAL_MAX_FACES = 20_000
COLLISION_GROUP, VISUAL_GROUP = 3, 2


def add_object(spec: mujoco.MjSpec, asset: ObjectAsset, name: str = "object") -> mujoco.MjsBody:
    """Add ``asset`` to ``spec.worldbody`` as body ``name`` with a free joint ``f"{name}_free"``.

    The body has an explicit inertial (``asset.mass`` kg, COM at the origin, ``asset.inertia``),
    one convex mesh geom per collision part (``f"{name}_col{i}"``, group 3, mass 0) and a visual
    mesh geom ``f"{name}_visual"`` (group 2, no contacts, the surface mesh, decimated above 20k
    faces). Place it by setting the free joint's qpos (world position (3,), quaternion (4,)).
    """
    meshes = add_meshes(spec, asset, prefix=name)
    return add_body(spec, asset, name, meshes)


def add_meshes(
    spec: mujoco.MjSpec, asset: ObjectAsset, prefix: str, visual: bool = True
) -> list[str]:
    """Add the mesh assets of ``asset`` (collision parts, then the visual mesh), ``prefix_*``.

    Returns their names; several bodies may share them (see :func:`add_body`).
    """
    names = []
    for i, part in enumerate(asset.collision_parts):
        mesh = spec.add_mesh(name=f"{prefix}_part{i}", uservert=np.ravel(part).tolist())
        names.append(mesh.name)
    if visual:
        surface = visual_mesh(asset.mesh)
        mesh = spec.add_mesh(
            name=f"{prefix}_surface",
            uservert=np.ravel(surface.vertices).tolist(),
            userface=np.ravel(surface.faces).astype(int).tolist(),
        )
        mesh.inertia = mujoco.mjtMeshInertia.mjMESH_INERTIA_SHELL  # valid for open scans too
        names.append(f"{prefix}_surface")
    return names


def add_body(
    spec: mujoco.MjSpec, asset: ObjectAsset, name: str, meshes: list[str]
) -> mujoco.MjsBody:
    """Add the free body ``name`` using mesh assets ``meshes`` from :func:`add_meshes`."""
    body = spec.worldbody.add_body(name=name)
    body.add_freejoint(name=f"{name}_free")
    body.explicitinertial = True
    body.mass = float(asset.mass)
    body.ipos = [0.0, 0.0, 0.0]
    body.fullinertia = _full_inertia(asset.inertia)
    n_parts = len(asset.collision_parts)
    for i in range(n_parts):
        body.add_geom(
            name=f"{name}_col{i}", type=mujoco.mjtGeom.mjGEOM_MESH, meshname=meshes[i],
            mass=0.0, density=0.0, group=COLLISION_GROUP,
        )
    if len(meshes) > n_parts:
        body.add_geom(
            name=f"{name}_visual", type=mujoco.mjtGeom.mjGEOM_MESH, meshname=meshes[n_parts],
            contype=0, conaffinity=0, group=VISUAL_GROUP, mass=0.0, density=0.0,
            rgba=[0.8, 0.6, 0.4, 1.0],
        )
    return body


def visual_mesh(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    """``mesh``, or a decimation of it to at most 20k faces (display only): quadric decimation
    when trimesh's optional ``fast_simplification`` is installed, else vertex clustering."""
    if len(mesh.faces) <= VISUAL_MAX_FACES:
        return mesh
    try:
        return mesh.simplify_quadric_decimation(face_count=VISUAL_MAX_FACES)
    except Exception:  # ImportError (optional dependency) or a failed decimation
        return _cluster_decimate(mesh, VISUAL_MAX_FACES)


def _cluster_decimate(mesh: trimesh.Trimesh, max_faces: int) -> trimesh.Trimesh:
    """Merge vertices on ever coarser grids until at most ``max_faces`` faces remain."""
    cell = float(mesh.extents.max()) / 400.0
    while True:
        keys = np.floor(mesh.vertices / cell).astype(np.int64)
        _, index, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
        faces = inverse.reshape(-1)[mesh.faces]
        keep = (faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2])
        keep &= faces[:, 0] != faces[:, 2]
        if keep.sum() <= max_faces:
            return trimesh.Trimesh(mesh.vertices[index], faces[keep], process=True)
        cell *= 1.3


def _full_inertia(inertia: np.ndarray) -> list[float]:
    """MuJoCo's fullinertia order (Ixx, Iyy, Izz, Ixy, Ixz, Iyz) of a (3, 3) tensor."""
    i = np.asarray(inertia, dtype=float)
    return [i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2]]
