"""Turn geometry into an :class:`ObjectAsset`: scale, mass, centre of mass, inertia, eval pose."""

from __future__ import annotations

from typing import Any

import numpy as np
import trimesh

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.validation import check_optional_positive
from dexgrasp_env.objects.asset import ObjectAsset
from dexgrasp_env.rotations import quat_pointing_down


def resolve_mass(
    mass: float | None, density: float | None, volume: float, default: float | None
) -> float:
    """Mass (kg) from ``mass`` or ``density`` (kg/m^3) x ``volume`` (m^3), else ``default``."""
    check_optional_positive("mass", mass)
    check_optional_positive("density", density)
    if mass is not None and density is not None:
        raise InvalidArgumentError(
            f"mass={mass!r} and density={density!r}: give one of them, not both"
        )
    if mass is not None:
        return float(mass)
    if density is not None:
        return float(density) * volume
    if default is None:
        raise InvalidArgumentError(
            "mass=None and density=None: a mesh file needs mass= or density="
        )
    return float(default)


def assemble(
    geometry: dict[str, Any], *, mass: float, scale: float, down: Any, meta: dict[str, Any]
) -> ObjectAsset:
    """Build the asset; ``geometry`` holds 'mesh', 'parts', 'sdf_mesh', 'sdf_source' (build frame).

    The origin moves to the centre of mass of ``sdf_mesh`` (uniform density); the inertia is that
    of ``sdf_mesh`` scaled to ``mass`` kg. ``down``: object-frame direction that faces the table in
    the evaluation pose, or 'stable' (most stable convex-hull face). ``meta``: name, sets, kind.
    """
    sdf = _scaled(geometry["sdf_mesh"], scale)
    com = np.asarray(sdf.center_mass, dtype=float)
    sdf.apply_translation(-com)
    mesh = sdf if geometry["mesh"] is geometry["sdf_mesh"] else _scaled(geometry["mesh"], scale)
    if mesh is not sdf:
        mesh.apply_translation(-com)
    parts = tuple(np.asarray(p, dtype=float) * scale - com for p in geometry["parts"])
    inertia = np.asarray(sdf.moment_inertia, dtype=float) * (mass / sdf.volume)
    return ObjectAsset(
        name=meta["name"], mesh=mesh, mass=float(mass), inertia=inertia, collision_parts=parts,
        eval_quat=eval_quat(parts, down), sets=frozenset(meta["sets"]), kind=meta["kind"],
        watertight=bool(mesh.is_watertight), sdf_mesh=sdf, sdf_source=geometry["sdf_source"],
    )


def eval_quat(parts: tuple[np.ndarray, ...], down: Any) -> np.ndarray:
    """Quaternion (4,) of the evaluation pose: ``down`` (3,) turned to -z, or the most stable face.

    The most stable face of the convex hull is the one nearest the centre of mass (the origin): the
    COM projects inside it, and tipping off it needs the most energy.
    """
    if isinstance(down, str):
        hull = trimesh.convex.convex_hull(np.concatenate(parts))
        dist = np.einsum("ij,ij->i", hull.triangles_center, hull.face_normals)  # (F,) m
        return quat_pointing_down(hull.face_normals[int(np.argmin(dist))])
    return quat_pointing_down(np.asarray(down, dtype=float))


def _scaled(mesh: trimesh.Trimesh, scale: float) -> trimesh.Trimesh:
    out = mesh.copy()
    if scale != 1.0:
        out.apply_scale(scale)
    return out
