"""The ``DexGrasp-v0`` action that replays one stored record, as stored or as exported.

``record``: the record itself (its ``q`` with the pads sunk into the object, its forces, its
certified pre-grasp): what our executor and the ``default`` physics run. ``exported``: the grasp
``dexgrasp-dataset export-dexgraspbench`` writes for it (:func:`~dexgrasp_dataset.io.export.
exported_q`: the contact pose with the pads on the surface, the pre-grasp computed for
DexGraspBench's straight-line motion, the forces scaled to 4 N mean normal force), so that a
replay under ``physics="dexgraspbench"`` judges the same grasp DexGraspBench's own evaluator
judges on the export (docs/certificate.md, "Agreement with DexGraspBench").
"""

from __future__ import annotations

from typing import Any

import numpy as np

from dexgrasp_dataset.caches import cached_kinematics, cached_model
from dexgrasp_dataset.io.dexgraspbench_hand import HandObjectScene
from dexgrasp_dataset.io.export import SQUEEZE_FORCE, exported_q
from dexgrasp_env.errors import unknown_name

REPLAYS = ("record", "exported")


def record_action(columns: dict[str, list], k: int) -> dict[str, np.ndarray]:
    """Row ``k`` of a shard's columns as stored: ``q``, ``contact_forces`` and, where the dataset
    has one, its certified ``pregrasp_q``."""
    action = {"q": np.asarray(columns["q"][k], np.float32),
              "contact_forces": np.asarray(columns["forces"][k], np.float32).reshape(3, 3)}
    if "pregrasp_q" in columns and np.isfinite(columns["pregrasp_q"][k]).all():
        action["pregrasp_q"] = np.asarray(columns["pregrasp_q"][k], np.float32)
    return action


class ExportedActions:
    """Row -> the action of its exported grasp, for the shards of one object (``spec``) in the
    scene the dataset was generated in (``hand``, ``physics``, ``mesh_density``); the export's
    squeeze is ``squeeze_force`` N mean normal force (the CLI's default, 4 N)."""

    def __init__(self, spec: str, hand: str, physics: str, mesh_density: float,
                 squeeze_force: float = SQUEEZE_FORCE) -> None:
        self.kin = cached_kinematics(hand)
        self.model = cached_model(spec, mesh_density, hand, physics)
        self.squeeze_force = float(squeeze_force)

    def __call__(self, columns: dict[str, list], k: int) -> dict[str, np.ndarray]:
        rec = {"q": np.asarray(columns["q"][k], float),
               "normals": np.asarray(columns["normals"][k], float).reshape(3, 3),
               "forces": np.asarray(columns["forces"][k], float).reshape(3, 3)}
        scene = HandObjectScene(self.model, np.asarray(columns["rest_pose"][k], float))
        pre, q, forces, _ = exported_q(self.kin, scene, rec, self.squeeze_force)
        return {"q": q.astype(np.float32), "pregrasp_q": pre.astype(np.float32),
                "contact_forces": forces.astype(np.float32)}


def action_source(replay: str, spec: str, scene: dict[str, Any]) -> Any:
    """A callable ``(columns, k) -> action`` for ``replay`` (:data:`REPLAYS`); ``scene`` holds
    the dataset's ``hand``, ``physics`` and ``mesh_density``."""
    if replay == "record":
        return record_action
    if replay == "exported":
        return ExportedActions(spec, scene["hand"], scene["physics"], scene["mesh_density"])
    raise unknown_name("replay", replay, REPLAYS)


__all__ = ["REPLAYS", "ExportedActions", "action_source", "record_action"]
