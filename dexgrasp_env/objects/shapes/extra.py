"""More procedural shapes for the development set: ellipsoid, regular prism, pyramid, box unions.

Each returns a :class:`~dexgrasp_env.objects.shapes.basic.Shape` in its build frame (metres, z up,
resting on z = 0); convex shapes have one part, unions one part per box.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import trimesh

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.objects.shapes.basic import Shape, _lift_to_table, box, convex_shape
from dexgrasp_env.objects.shapes.composite import union


def ellipsoid(radii: tuple[float, float, float], subdivisions: int = 3) -> Shape:
    """Ellipsoid with semi-axes ``radii`` = (a, b, c) m along x, y, z, bottom on z = 0."""
    r = np.asarray(radii, dtype=float)
    if r.shape != (3,) or np.any(r <= 0):
        raise InvalidArgumentError(f"radii must be three lengths > 0 m, got {radii!r}")
    sphere = trimesh.creation.icosphere(subdivisions=subdivisions, radius=1.0)
    return _lift_to_table(convex_shape(np.asarray(sphere.vertices) * r))


def regular_prism(sides: int, radius: float, height: float) -> Shape:
    """Prism on a regular ``sides``-gon (circumradius ``radius`` m), ``height`` m tall along z."""
    if int(sides) < 3:
        raise InvalidArgumentError(f"sides must be an integer >= 3, got {sides!r}")
    ang = np.arange(int(sides)) * 2.0 * np.pi / int(sides)
    ring = np.stack([radius * np.cos(ang), radius * np.sin(ang)], axis=1)
    pts = [[x, y, z] for x, y in ring for z in (0.0, float(height))]
    return convex_shape(np.array(pts))


def pyramid(base: tuple[float, float], height: float, top: float = 0.0) -> Shape:
    """Rectangular pyramid (a frustum when ``top`` > 0): base ``base`` = (x, y) m on z = 0, apex
    (or a top face scaled by ``top`` in (0, 1)) at ``height`` m."""
    if not 0.0 <= top < 1.0:
        raise InvalidArgumentError(f"top must be in [0, 1), got {top!r}")
    hx, hy = base[0] / 2.0, base[1] / 2.0
    corners = np.array([[sx * hx, sy * hy] for sx in (-1, 1) for sy in (-1, 1)])
    pts = [[x, y, 0.0] for x, y in corners]
    if top > 0.0:
        pts += [[top * x, top * y, height] for x, y in corners]
    else:
        pts.append([0.0, 0.0, height])
    return convex_shape(np.array(pts))


def box_union(boxes: Sequence[tuple[tuple[float, float, float], tuple[float, float, float]]]) -> Shape:
    """Union of axis-aligned boxes, each ``(size (x, y, z), centre of its bottom face (x, y, z))``
    in m (an L, T or U bracket); the result is lifted onto z = 0."""
    if not boxes:
        raise InvalidArgumentError("box_union needs at least one (size, bottom centre) pair")
    pieces = []
    for size, at in boxes:
        piece = box(tuple(float(s) for s in size))
        offset = np.asarray(at, dtype=float)
        piece.mesh.apply_translation(offset)
        pieces.append(Shape(piece.mesh, tuple(p + offset for p in piece.parts)))
    return _lift_to_table(union(pieces))


__all__ = ["box_union", "ellipsoid", "pyramid", "regular_prism"]
