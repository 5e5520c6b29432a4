"""The :class:`ObjectAsset`: one rigid object ready for simulation, signed distance and planning."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh

from dexgrasp_env.rotations import quat_to_mat


@dataclass(frozen=True, eq=False)
class ObjectAsset:
    """A rigid object in its OBJECT frame (metres; origin at the centre of mass, uniform density).

    Attributes:
        name: catalog name, ``'ycb:<name>'``, or the mesh file's stem.
        mesh: surface mesh (object frame, m); watertight for procedural shapes.
        mass: kg.
        inertia: (3, 3) inertia tensor about the COM in the object frame (kg m^2).
        collision_parts: convex pieces for MuJoCo, each (k, 3) vertices in the object frame (m).
        eval_quat: (4,) w, x, y, z: object -> world rotation of the catalog evaluation pose, in
            which the object stands on the table (identity where the build frame already stands).
        sets: subset of {'training', 'seen', 'familiar', 'novel'} (empty for user meshes).
        kind: 'procedural' | 'mesh' | 'ycb'.
        watertight: whether ``mesh`` is watertight.
        sdf_mesh: watertight mesh for signed distance (``mesh`` itself when watertight).
        sdf_source: 'mesh' | 'repaired' | 'convex_hull' | 'decomposition': which proxy is used.
    """

    name: str
    mesh: trimesh.Trimesh
    mass: float
    inertia: np.ndarray
    collision_parts: tuple[np.ndarray, ...]
    eval_quat: np.ndarray
    sets: frozenset[str]
    kind: str
    watertight: bool
    sdf_mesh: trimesh.Trimesh
    sdf_source: str

    def resting_height(self, quat: np.ndarray) -> float:
        """Height (m) of the object origin above the table when the object, rotated by ``quat``
        (4,) (w, x, y, z; object -> world), touches z = 0 with its lowest point.

        The lowest point is taken over the collision parts, which is what MuJoCo collides.
        """
        rot = quat_to_mat(quat)
        lowest = min(float((part @ rot[2]).min()) for part in self.collision_parts)
        return -lowest

    def rest_position(self, quat: np.ndarray, xy: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
        """World position (3,) in m of the origin: at ``xy`` and resting on z = 0 when rotated by
        ``quat`` (4,) (w, x, y, z)."""
        return np.array([float(xy[0]), float(xy[1]), self.resting_height(quat)])

    @property
    def extents(self) -> np.ndarray:
        """Axis-aligned bounding-box size (3,) in m of the surface mesh in the object frame."""
        return np.asarray(self.mesh.extents, dtype=float)
