"""``perceive``: the one perception pipeline, from a raw cloud to the object model planned on.

Every consumer calls it once per observation: the planners (``PlanningScene.from_observation``
when the observation carries no model), the robot pipeline (whose simulation gate then runs on the
very model the planner planned on: the robot hands it over as ``observation["object_model"]``)
and the dataset's camera-cloud records. Steps, all in the cloud's frame (world or planning, z up,
m):

1. the table plane: ``config.table_height`` when known, else a seeded RANSAC fit
   (:func:`~dexgrasp_env.perception.segment.fit_table_plane`); a cloud without a table (an
   already segmented one, as ``DexGrasp-v0`` observes) has none and the model is completed down
   to ``config.default_table_height``;
2. segmentation (:func:`~dexgrasp_env.perception.segment.segment_object`): table points, the
   crop box and outliers removed;
3. denoising (:func:`~dexgrasp_env.perception.denoise.smooth_cloud`, ``smoothing_neighbours``;
   1 = off);
4. the model (:func:`~dexgrasp_env.perception.model.build_model`): the convex hull, its unseen
   underside completed down to the table, or the privileged truth for studies.

The model's :attr:`~dexgrasp_env.perception.model.ObjectModel.digest` names it in logs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dexgrasp_env.perception.denoise import smooth_cloud
from dexgrasp_env.perception.model import MODEL_SOURCES, ObjectModel, build_model
from dexgrasp_env.perception.segment import TablePlane, fit_table_plane, segment_object
from dexgrasp_env.errors import InvalidArgumentError, unknown_name
from dexgrasp_env.validation import check_positive

Box = tuple[tuple[float, float, float], tuple[float, float, float]]


@dataclass(frozen=True)
class PerceptionConfig:
    """How an observed cloud becomes an object model (module docstring).

    Attributes:
        model_source: one of :data:`~dexgrasp_env.perception.model.MODEL_SOURCES`.
        table_height: the table's height (m, the cloud's frame); None: fit it.
        default_table_height: m, the height the model is completed down to when the cloud shows no
            table and none is known (``DexGrasp-v0``'s table top is z = 0).
        table_tolerance: m; points this close to the table (or under it) are table.
        crop: ((x, y, z) min, (x, y, z) max) m, the cloud's frame; None = no crop.
        smoothing_neighbours: k of the neighbour-mean denoising; 0 or 1 = off.
    """

    model_source: str = "convex_hull"
    table_height: float | None = None
    default_table_height: float = 0.0
    table_tolerance: float = 0.004
    crop: Box | None = None
    smoothing_neighbours: int = 1

    def __post_init__(self) -> None:
        if self.model_source not in MODEL_SOURCES:
            raise unknown_name("object model source", self.model_source, MODEL_SOURCES)
        check_positive("table_tolerance", self.table_tolerance)
        check_positive("smoothing_neighbours", self.smoothing_neighbours, allow_zero=True,
                       integer=True)
        for name in ("table_height", "default_table_height"):
            value = getattr(self, name)
            if value is not None and not np.isfinite(value):
                raise InvalidArgumentError(f"{name} must be a finite height in m, got {value!r}")


@dataclass(frozen=True)
class Perceived:
    """What :func:`perceive` found: the model, the segmented (and denoised) object points (N, 3)
    m, and the table's height (m) the model was completed down to (``table_found``: seen in the
    cloud or known, rather than the default)."""

    model: ObjectModel
    points: np.ndarray
    table_height: float
    table_found: bool


def perceive(cloud: np.ndarray, config: PerceptionConfig, rng: np.random.Generator, *,
             mass: float | None = None, object_name: str | None = None,
             object_pose: np.ndarray | None = None) -> Perceived:
    """The object model of the raw cloud ``cloud`` (N, 3) m (module docstring).

    Args:
        config: the pipeline's settings. rng: seeds the table fit.
        mass: the stated mass (kg); None = unknown.
        object_name, object_pose: the catalog name and (7,) true pose, for the privileged model.

    Raises:
        InvalidArgumentError: a bad cloud, or a segmentation that leaves too few points.
    """
    raw = np.asarray(cloud, dtype=float)
    plane, height, found = _table(raw, config, rng)
    points = segment_object(raw, table_height=config.table_height, plane=plane, fit_table=False,
                            crop=config.crop, rng=rng, plane_tol=config.table_tolerance)
    points = smooth_cloud(points, config.smoothing_neighbours)
    model = build_model(config.model_source, points, object_name=object_name,
                        object_pose=object_pose, mass=mass, table_height=height)
    return Perceived(model=model, points=points, table_height=height, table_found=found)


def _table(cloud: np.ndarray, config: PerceptionConfig,
           rng: np.random.Generator) -> tuple[TablePlane | None, float, bool]:
    """The fitted plane (None when known or not found), the table height (m) and whether it was
    known or seen (else the default)."""
    if config.table_height is not None:
        return None, float(config.table_height), True
    if cloud.ndim != 2 or cloud.shape[1:] != (3,):
        raise InvalidArgumentError(f"cloud must have shape (N, 3) in m, got {cloud.shape}")
    finite = cloud[np.all(np.isfinite(cloud), axis=1)]
    plane = fit_table_plane(finite, rng, plane_tol=config.table_tolerance)
    if plane is None:
        return None, float(config.default_table_height), False
    centre = finite.mean(axis=0)
    # the plane's height under the cloud's centre: a plane tilted by a few degrees is a table
    height = -(plane.offset + plane.normal[0] * centre[0] + plane.normal[1] * centre[1]) / plane.normal[2]
    return plane, float(height), True


__all__ = ["Perceived", "PerceptionConfig", "perceive"]
