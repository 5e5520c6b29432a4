"""Perception for the planners: segmenting an object from a raw cloud, and the object model.

``segment_object(points, ...)`` is the paper's scene-observation pipeline (table plane fit, crop
box, outlier removal); ``build_model(source, cloud, ...)`` returns an :class:`ObjectModel` (a
watertight world-frame mesh with its signed-distance surface and an asset for the certificate).
"""

from dexgrasp_agents.perception.model import (MODEL_SOURCES, NOMINAL_MASS, ObjectModel,
                                              build_model, convex_hull_model, privileged_model)
from dexgrasp_agents.perception.segment import (TablePlane, fit_table_plane, remove_outliers,
                                                segment_object)

__all__ = ["MODEL_SOURCES", "NOMINAL_MASS", "ObjectModel", "TablePlane", "build_model",
           "convex_hull_model", "fit_table_plane", "privileged_model", "remove_outliers",
           "segment_object"]
