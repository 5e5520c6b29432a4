"""Non-convex procedural shapes made as unions of convex pieces (exact booleans by manifold3d).

Each piece is convex, so the pieces are exactly the collision parts MuJoCo needs, and their union
(computed by manifold3d, which returns a watertight mesh) is the surface mesh.
"""

from __future__ import annotations

import numpy as np
import trimesh

from dexgrasp_env.objects.shapes.basic import Shape, box
from dexgrasp_env.objects.shapes.revolved import revolve


def union(shapes: list[Shape]) -> Shape:
    """Boolean union of the shapes' meshes; the parts are all the shapes' parts."""
    mesh = trimesh.boolean.union([s.mesh for s in shapes], engine="manifold")
    return Shape(mesh, tuple(p for s in shapes for p in s.parts))


def fibonacci_directions(n: int) -> np.ndarray:
    """``n`` nearly evenly spread unit vectors (n, 3) (golden-angle spiral)."""
    i = np.arange(n) + 0.5
    z = 1.0 - 2.0 * i / n
    phi = np.pi * (1.0 + 5.0**0.5) * i
    r = np.sqrt(1.0 - z * z)
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)


def bumpy_sphere(radius: float, bump_radius: float, n_bumps: int) -> Shape:
    """Sphere of ``radius`` m with ``n_bumps`` spherical bumps (``bump_radius`` m) centred on it.

    Centred at the origin; overall diameter 2 * (radius + bump_radius).
    """
    core = trimesh.creation.icosphere(subdivisions=3, radius=radius)
    pieces = [Shape(core, (np.asarray(core.vertices),))]
    for d in fibonacci_directions(n_bumps):
        bump = trimesh.creation.icosphere(subdivisions=1, radius=bump_radius)
        bump.apply_translation(d * radius)
        pieces.append(Shape(bump, (np.asarray(bump.vertices),)))
    return union(pieces)


def studded_brick(
    block: tuple[float, float, float],
    studs: tuple[int, int],
    stud_radius: float,
    stud_height: float,
) -> Shape:
    """Toy brick: a box ``block`` (x, y, z) m on z = 0 with a grid of ``studs`` cylinders on top."""
    pitch = np.array([block[0] / studs[0], block[1] / studs[1]])
    pieces = [box(block)]
    profile = [(0.0, 0.0), (stud_radius, 0.0), (stud_radius, stud_height), (0.0, stud_height)]
    for i in range(studs[0]):
        for j in range(studs[1]):
            xy = (np.array([i, j]) + 0.5) * pitch - np.array(block[:2]) / 2
            stud = revolve(profile)
            offset = np.array([xy[0], xy[1], block[2]])
            stud.mesh.apply_translation(offset)
            pieces.append(Shape(stud.mesh, tuple(p + offset for p in stud.parts)))
    return union(pieces)


def flat_bottle(
    width: float, depth: float, body: list[tuple[float, float]], cap: list[tuple[float, float]]
) -> Shape:
    """Bottle with an elliptic body (``width`` x ``depth`` m) and a round cap on top.

    ``body``: revolve profile with unit maximum radius (stretched to the ellipse); ``cap``: revolve
    profile in metres (round, not stretched).
    """
    body_shape = revolve(body, scale_xy=(width / 2, depth / 2))
    return union([body_shape, revolve(cap)])
