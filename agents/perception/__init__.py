"""The perception pipeline, as the planners and the robot use it: a re-export of
:mod:`dexgrasp_env.perception`, where it lives since issue 21 (so that the dataset's camera
clouds go through the same ``perceive`` as the planners; the layers are dexgrasp_env <-
dexgrasp_dataset <- dexgrasp_agents). Import from either; there is one implementation."""

from dexgrasp_env.perception import (MODEL_SOURCES, NOMINAL_MASS, ObjectModel, Perceived,
                                     PerceptionConfig, TablePlane, build_model, convex_hull_model,
                                     fit_table_plane, perceive, privileged_model, remove_outliers,
                                     segment_object)

__all__ = ["MODEL_SOURCES", "NOMINAL_MASS", "ObjectModel", "Perceived", "PerceptionConfig",
           "TablePlane", "build_model", "convex_hull_model", "fit_table_plane", "perceive",
           "privileged_model", "remove_outliers", "segment_object"]
