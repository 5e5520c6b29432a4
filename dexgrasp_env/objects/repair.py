"""Watertightness repair and the watertight proxy used for signed distance and mass properties.

Scanned meshes (all six YCB scans here) have holes and duplicate seams. The loader first merges
vertices, fills holes and fixes normals; when the mesh is still open, signed distance uses a
watertight proxy: the union of the convex decomposition when it has several parts (tighter on
non-convex shapes), else the convex hull. A warning names the proxy.
"""

from __future__ import annotations

import warnings

import numpy as np
import trimesh

from dexgrasp_env.objects.decompose import parts_union


def repaired(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    """A copy of ``mesh`` with merged vertices, degenerate faces dropped, holes filled, normals
    made consistent (outward); it may still be open."""
    out = mesh.copy()
    out.merge_vertices()
    out.update_faces(out.nondegenerate_faces())
    out.update_faces(out.unique_faces())
    out.remove_unreferenced_vertices()
    trimesh.repair.fill_holes(out)
    trimesh.repair.fix_normals(out)
    return out


def sdf_proxy(
    mesh: trimesh.Trimesh,
    fixed: trimesh.Trimesh,
    parts: tuple[np.ndarray, ...],
    label: str,
) -> tuple[trimesh.Trimesh, str]:
    """The watertight mesh for signed distance and its source tag.

    ``fixed`` is ``repaired(mesh)`` (or ``mesh`` itself when watertight). Returns (mesh, 'mesh')
    when ``mesh`` is watertight, (fixed, 'repaired') when repair closed it, else the
    decomposition union ('decomposition') or the convex hull ('convex_hull'), with a
    warning naming ``label`` and the proxy.
    """
    if mesh.is_watertight and mesh.volume > 0:
        return mesh, "mesh"
    if fixed.is_watertight and fixed.volume > 0:
        return fixed, "repaired"
    proxy, source = None, "convex_hull"
    if len(parts) > 1:
        union = parts_union(parts)
        if union.is_watertight and union.volume > 0:
            proxy, source = union, "decomposition"
    if proxy is None:
        proxy = trimesh.convex.convex_hull(np.concatenate([np.asarray(mesh.vertices), *parts]))
    warnings.warn(
        f"mesh {label!r} is not watertight even after repair; signed distance and mass properties "
        f"use its {source.replace('_', ' ')} ({len(proxy.faces)} faces)",
        stacklevel=4,
    )
    return proxy, source
