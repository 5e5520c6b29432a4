"""Convex procedural shapes: box, rounded box, right triangular prism, regular tetrahedron.

Every builder returns a :class:`Shape` in its build frame (metres, z up, resting on z = 0 where
that is natural); the loader later moves the origin to the centre of mass.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import trimesh


class Shape(NamedTuple):
    """A watertight surface mesh and the convex pieces (each (k, 3) vertices) that tile it."""

    mesh: trimesh.Trimesh
    parts: tuple[np.ndarray, ...]


def convex_shape(points: np.ndarray) -> Shape:
    """The convex hull of ``points`` (n, 3) as a one-part shape."""
    hull = trimesh.convex.convex_hull(np.asarray(points, dtype=float))
    return Shape(hull, (np.asarray(hull.vertices, dtype=float),))


def box(size: tuple[float, float, float]) -> Shape:
    """Box with edge lengths ``size`` = (x, y, z) m, bottom face on z = 0."""
    mesh = trimesh.creation.box(extents=size)
    mesh.apply_translation((0.0, 0.0, size[2] / 2))
    return Shape(mesh, (np.asarray(mesh.vertices, dtype=float),))


def rounded_box(
    size: tuple[float, float, float], radius: float, vertical_only: bool = True, sections: int = 12
) -> Shape:
    """Box ``size`` (x, y, z) m whose edges are rounded with ``radius`` m, bottom on z = 0.

    ``vertical_only``: round only the four vertical edges (a can with a rounded-rectangle
    footprint); otherwise every edge and corner (a hull of eight spheres).
    """
    half = np.asarray(size, dtype=float) / 2 - radius
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half
    if vertical_only:
        ang = np.linspace(0, 2 * np.pi, 4 * sections, endpoint=False)
        ring = radius * np.stack([np.cos(ang), np.sin(ang), np.zeros_like(ang)], axis=1)
        ring_z = np.array([0.0, 0.0, size[2] / 2])
        pts = [c * [1, 1, 0] + ring + s * ring_z for c in corners[::2] for s in (-1, 1)]
    else:
        sphere = trimesh.creation.icosphere(subdivisions=2, radius=radius).vertices
        pts = [c + sphere for c in corners]
    shape = convex_shape(np.concatenate(pts))
    return _lift_to_table(shape)


def right_prism(leg: float, depth: float) -> Shape:
    """Right isosceles triangular prism: legs ``leg`` m in the x-z plane, ``depth`` m along y.

    The right angle is on the edge x = z = 0; one leg face lies on z = 0, the other on x = 0, and
    the hypotenuse face has outward normal (1, 0, 1)/sqrt(2).
    """
    tri = np.array([[0.0, 0.0], [leg, 0.0], [0.0, leg]])
    pts = [[x, y, z] for x, z in tri for y in (-depth / 2, depth / 2)]
    return convex_shape(np.array(pts))


def tetrahedron(edge: float) -> Shape:
    """Regular tetrahedron with edge ``edge`` m, one face on z = 0 and the apex up."""
    r = edge / np.sqrt(3.0)
    ang = np.array([0.0, 2 * np.pi / 3, 4 * np.pi / 3])
    base = np.stack([r * np.cos(ang), r * np.sin(ang), np.zeros(3)], axis=1)
    apex = np.array([[0.0, 0.0, edge * np.sqrt(2.0 / 3.0)]])
    return convex_shape(np.concatenate([base, apex]))


def _lift_to_table(shape: Shape) -> Shape:
    dz = -shape.mesh.bounds[0, 2]
    mesh = shape.mesh.copy()
    mesh.apply_translation((0.0, 0.0, dz))
    return Shape(mesh, tuple(p + [0.0, 0.0, dz] for p in shape.parts))
