"""Convex decomposition of user and YCB meshes for MuJoCo collision (CoACD, cached on disk).

MuJoCo collides a mesh geom as its convex hull, so a non-convex mesh needs several convex parts.
A mesh that is already convex (watertight and at least 99% of its hull's volume) is its own hull.
Otherwise CoACD runs (seconds to tens of seconds on a 16k-face scan) and its parts are cached,
keyed by the mesh content and the parameters.
"""

from __future__ import annotations

import os

import numpy as np
import trimesh

from dexgrasp_env.objects.cache import cache_root, content_key, load_arrays, save_arrays

COACD_THRESHOLD = 0.08  # CoACD concavity threshold (0.05 fine, 0.1 coarse)
MAX_HULL_VERTICES = 64  # vertices per convex part
MIN_PART_VOLUME = 1e-9  # m^3: drop slivers MuJoCo cannot hull (1 mm^3)


def convex_parts(
    mesh: trimesh.Trimesh,
    *,
    threshold: float = COACD_THRESHOLD,
    seed: int = 0,
    cache_dir: str | os.PathLike[str] | None = None,
) -> tuple[np.ndarray, ...]:
    """Convex parts of ``mesh`` (m), each (k, 3) hull vertices in the mesh frame."""
    if is_convex(mesh):
        return (np.asarray(mesh.convex_hull.vertices, dtype=float),)
    verts, faces = np.asarray(mesh.vertices, float), np.asarray(mesh.faces, np.int64)
    key = content_key("coacd-v1", verts, faces, threshold, MAX_HULL_VERTICES, seed)
    path = cache_root(cache_dir) / "coacd" / f"{key}.npz"
    cached = load_arrays(path)
    if cached is not None:
        return tuple(cached[f"part{i}"] for i in range(len(cached)))
    parts = run_coacd(verts, faces, threshold=threshold, seed=seed)
    save_arrays(path, {f"part{i}": p for i, p in enumerate(parts)})
    return parts


def run_coacd(
    verts: np.ndarray, faces: np.ndarray, *, threshold: float, seed: int
) -> tuple[np.ndarray, ...]:
    """Run CoACD on (n, 3) vertices and (f, 3) faces; returns the hull vertices of each part."""
    import coacd  # imported here: loading the native library is only needed for decomposition

    coacd.set_log_level("error")
    result = coacd.run_coacd(
        coacd.Mesh(verts, faces), threshold=threshold, max_ch_vertex=MAX_HULL_VERTICES, seed=seed
    )
    parts = []
    for part_verts, part_faces in result:
        hull = trimesh.Trimesh(part_verts, part_faces).convex_hull
        if hull.volume > MIN_PART_VOLUME:
            parts.append(np.asarray(hull.vertices, dtype=float))
    if not parts:  # a degenerate result: fall back to the whole hull
        parts.append(np.asarray(trimesh.convex.convex_hull(verts).vertices, dtype=float))
    return tuple(parts)


def is_convex(mesh: trimesh.Trimesh, tolerance: float = 0.01) -> bool:
    """Whether a watertight ``mesh`` fills its hull to within ``tolerance`` (volume ratio)."""
    if not mesh.is_watertight or mesh.volume <= 0:
        return False
    return bool(mesh.volume >= (1.0 - tolerance) * mesh.convex_hull.volume)


def parts_union(parts: tuple[np.ndarray, ...]) -> trimesh.Trimesh:
    """Watertight union (manifold3d) of the convex hulls of ``parts``."""
    hulls = [trimesh.convex.convex_hull(p) for p in parts]
    if len(hulls) == 1:
        return hulls[0]
    return trimesh.boolean.union(hulls, engine="manifold")

