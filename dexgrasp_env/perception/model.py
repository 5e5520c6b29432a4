"""The object model a planner plans on: a watertight mesh from the observation (or the truth).

Sources (``ObjectModel.source``; results say which one they used):

- ``"convex_hull"`` (the paper's hardware pipeline, supplement "Scene observation"): the convex hull
  of the segmented cloud. Exact for convex objects, too fat on concave ones (mustard bottle, castle,
  sandwich box): pads planned on the hull may hang in the air over a concavity.
- ``"privileged"`` (studies only): the simulator's true collision proxy (``asset.sdf_mesh``) at its
  true pose; needs the catalog name and the pose, which a real robot does not have.

``ObjectModel.asset`` is an :class:`~dexgrasp_env.objects.ObjectAsset` of the mesh (origin at its
centre of mass, identity orientation, so ``pose = (centre of mass, (1, 0, 0, 0))``) for the
certificate's MuJoCo scenes and the collision checks. An observed model knows no mass unless the
task states one (``mass``): a point cloud cannot tell a box of air from a box of sugar, so the
planner never guesses (the certificate then states the payload a grasp holds instead);
``ObjectModel.stated_mass`` is that mass or None, ``mass_source`` says which (``stated``,
``unknown``, or the privileged model's ``true``). The asset of a model without a mass carries
:data:`NOMINAL_MASS` only because a MuJoCo body needs one; no check reads it.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
import numpy as np
import trimesh

from dexgrasp_env.perception.complete import underside_completions
from dexgrasp_env.perception.rest import RestMotion, rest_motion
from dexgrasp_env.grasp.mesh_distance import MeshDistance
from dexgrasp_env.errors import InvalidArgumentError, unknown_name
from dexgrasp_env.objects import ObjectAsset, load_object
from dexgrasp_env.objects.assemble import assemble
from dexgrasp_env.rotations import quat_to_mat
from dexgrasp_env.validation import check_positive

MODEL_SOURCES = ("convex_hull", "privileged")
MASS_SOURCES = ("unknown", "stated", "true")
"""Where a model's mass comes from: ``unknown`` (nothing stated: none is assumed), a mass the
caller ``stated`` (a payload the task gives, e.g. ``observation["object_mass"]``), or the
simulator's ``true`` mass (privileged model)."""
NOMINAL_MASS = 0.1
"""kg carried by the asset of a model whose mass is unknown (a MuJoCo body needs one); the
certificate's capacity simulations set their own masses."""


@dataclass(frozen=True, eq=False)
class ObjectModel:
    """A watertight object model in the world frame.

    Attributes:
        mesh: watertight surface, world frame (m).
        source: one of :data:`MODEL_SOURCES`.
        asset: the same surface as an asset (object frame, origin at its centre of mass).
        pose: (7,) world pose of ``asset``: position (m) + quaternion (w, x, y, z).
        cloud: (M, 3) the points it was built from (world, m; empty for the privileged model).
        mass_source: one of :data:`MASS_SOURCES`.
        completion: how the unseen underside was completed: ``"none"`` or a rule of
            :data:`~dexgrasp_env.perception.complete.COMPLETIONS`.
    """

    mesh: trimesh.Trimesh
    source: str
    asset: ObjectAsset
    pose: np.ndarray
    cloud: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    mass_source: str = "unknown"
    completion: str = "none"

    @property
    def stated_mass(self) -> float | None:
        """The mass (kg) the task stated (or the privileged model's true mass); None when unknown."""
        return None if self.mass_source == "unknown" else float(self.asset.mass)

    @property
    def digest(self) -> str:
        """16 hex digits naming this model: a hash of its mesh (vertices, faces), pose, source,
        mass and completion; logs record it so a plan and its simulation gate can be shown to
        have used the same model."""
        h = hashlib.sha256()
        for array in (np.asarray(self.mesh.vertices, np.float64), np.asarray(self.mesh.faces, np.int64),
                      np.asarray(self.pose, np.float64), np.asarray([self.asset.mass], np.float64)):
            h.update(np.ascontiguousarray(array).tobytes())
        h.update(f"{self.source}|{self.mass_source}|{self.completion}".encode())
        return h.hexdigest()[:16]

    @property
    def centre(self) -> np.ndarray:
        """(3,) centre of mass of the model, world frame (m)."""
        return np.asarray(self.pose[:3], float)

    def signed_distance(self, points: np.ndarray) -> np.ndarray:
        """(N,) exact signed distance (m, negative inside) of world points (N, 3) to :attr:`mesh`
        (the project's mesh distance; the planners query the same mesh through the
        refinement's ``MeshSurface``, which adds closest points, normals and derivatives)."""
        return MeshDistance.of(self.mesh).signed_distance(points)


def convex_hull_model(cloud: np.ndarray, *, mass: float | None = None, name: str = "observed",
                      table_height: float | None = 0.0) -> ObjectModel:
    """The convex hull model of a segmented object cloud (M, 3) world (m), its unseen underside
    completed down to the table: by the first rule of
    :func:`~dexgrasp_env.perception.complete.underside_completions` under which the model
    rests where it was seen (:func:`~dexgrasp_env.perception.rest.rest_motion`), else by the
    one under which it moves least.

    Args:
        mass: the stated mass (kg); None = unknown.
        table_height: the table's height (m, world z); None: no completion (the hull of the
            cloud alone).

    Raises:
        InvalidArgumentError: fewer than 4 points, or points spanning no volume.
    """
    p = np.asarray(cloud, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) < 4:
        raise InvalidArgumentError(f"cloud must be (M >= 4, 3) in m, got shape {p.shape}")
    candidates = [] if table_height is None else underside_completions(p, table_height)
    if not candidates:
        return _hull_model(p, p, mass, name, "none")
    best: tuple[ObjectModel, RestMotion] | None = None
    for rule, extra in candidates:
        model = _hull_model(np.vstack([p, extra]), p, mass, name, rule)
        motion = rest_motion(model.asset, model.pose)
        if motion.rests:
            return model
        if best is None or best[1].worse_than(motion):
            best = (model, motion)
    return best[0]


def _hull_model(filled: np.ndarray, cloud: np.ndarray, mass: float | None, name: str,
                completion: str) -> ObjectModel:
    with np.errstate(invalid="ignore", divide="ignore"):  # a flat hull has no centre of mass
        try:
            hull = trimesh.convex.convex_hull(filled)
        except Exception as err:  # noqa: BLE001 - qhull errors on flat or degenerate clouds
            raise InvalidArgumentError(f"the cloud of {len(cloud)} points spans no volume ({err})") from err
        flat = not hull.is_watertight or not hull.volume > 1e-9
    if flat:
        raise InvalidArgumentError(f"the convex hull of {len(cloud)} points has no volume "
                                   f"({hull.volume:.3g} m^3)")
    if mass is None:
        return _model(hull, "convex_hull", NOMINAL_MASS, name, cloud, "unknown", completion)
    return _model(hull, "convex_hull", mass, name, cloud, "stated", completion)


def privileged_model(name: str, object_pose: np.ndarray) -> ObjectModel:
    """The simulator's true collision proxy of catalog object ``name`` at ``object_pose`` (7,)
    (position m + quaternion w, x, y, z), with its true mass."""
    pose = np.asarray(object_pose, dtype=float)
    if pose.shape != (7,) or not np.isfinite(pose).all():
        raise InvalidArgumentError(f"object_pose must be a finite (7,) position + quaternion, got {pose}")
    asset = load_object(name)
    mesh = asset.sdf_mesh.copy()
    mesh.apply_transform(_transform(pose))
    return ObjectModel(mesh=mesh, source="privileged", asset=asset, pose=pose, mass_source="true")


def _transform(pose: np.ndarray) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3] = quat_to_mat(pose[3:] / np.linalg.norm(pose[3:]))
    t[:3, 3] = pose[:3]
    return t


def _model(mesh: trimesh.Trimesh, source: str, mass: float, name: str,
           cloud: np.ndarray, mass_source: str, completion: str = "none") -> ObjectModel:
    check_positive("mass", mass)
    geometry = {"mesh": mesh, "sdf_mesh": mesh, "parts": [np.asarray(mesh.vertices)],
                "sdf_source": source}
    asset = assemble(geometry, mass=float(mass), scale=1.0, down=np.array([0.0, 0.0, -1.0]),
                     meta={"name": name, "sets": (), "kind": "mesh"})
    com = np.asarray(mesh.center_mass, dtype=float)
    return ObjectModel(mesh=mesh, source=source, asset=asset,
                       pose=np.r_[com, 1.0, 0.0, 0.0, 0.0], cloud=cloud, mass_source=mass_source,
                       completion=completion)


def build_model(source: str, cloud: np.ndarray, *, object_name: str | None = None,
                object_pose: np.ndarray | None = None, mass: float | None = None,
                table_height: float = 0.0) -> ObjectModel:
    """The model of ``source`` (see :data:`MODEL_SOURCES`) from a segmented cloud, or (privileged)
    from the catalog name and the true pose.

    ``mass`` (kg), when given, is the observed model's stated mass (None: unknown); the
    privileged model always has the true mass. ``table_height`` (m): the table the observed
    object rests on, down to which its hull is completed.

    Raises:
        UnknownNameError: an unknown source.
        InvalidArgumentError: the privileged model without ``object_name`` and ``object_pose``.
    """
    if source == "convex_hull":
        return convex_hull_model(cloud, mass=mass, table_height=table_height)
    if source == "privileged":
        if object_name is None or object_pose is None:
            raise InvalidArgumentError("the privileged model needs the observation's 'object' "
                                       "(catalog name) and 'object_pose' (7,)")
        return privileged_model(object_name, object_pose)
    raise unknown_name("object model source", source, MODEL_SOURCES)


__all__ = ["MASS_SOURCES", "NOMINAL_MASS", "MODEL_SOURCES", "ObjectModel", "build_model", "convex_hull_model",
           "privileged_model"]
