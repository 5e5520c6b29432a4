"""Perception: segmenting an object from a raw cloud, and the object model planned on.

``perceive(cloud, config, rng, mass=None)`` is the one pipeline every consumer calls, once per
observation (:mod:`dexgrasp_env.perception.pipeline`): the planners, the robot pipeline (both
through the re-export :mod:`dexgrasp_agents.perception`) and the dataset's camera clouds. Its
steps: the table plane, ``segment_object`` (the paper's scene observation: table, crop box,
outliers), denoising, and ``build_model``, an :class:`ObjectModel` (a watertight world-frame
mesh, its completion down to the table, an asset for the certificate and a ``digest`` that
names it). The depth cameras that render a cloud are :mod:`dexgrasp_env.sim.perception`.
"""

from dexgrasp_env.perception.model import (MODEL_SOURCES, NOMINAL_MASS, ObjectModel, build_model,
                                           convex_hull_model, privileged_model)
from dexgrasp_env.perception.pipeline import Perceived, PerceptionConfig, perceive
from dexgrasp_env.perception.segment import (TablePlane, fit_table_plane, remove_outliers,
                                             segment_object)

__all__ = ["MODEL_SOURCES", "NOMINAL_MASS", "ObjectModel", "Perceived", "PerceptionConfig",
           "TablePlane", "build_model", "convex_hull_model", "fit_table_plane", "perceive",
           "privileged_model", "remove_outliers", "segment_object"]
