"""``--export-dexgraspbench DIR``: every executed plan also as a DexGraspBench grasp file.

The grasp dict is built by the dataset exporter's :func:`dexgrasp_dataset.io.export.grasp_dict`
(pads moved to the surface, squeeze target, a pre-grasp computed for DexGraspBench's motion,
heights relative to the object's lowest point) from the plan's ``q``, ``normals`` and ``forces``
and the object pose the trial started from (``info["initial_object_pose"]``). A plan without
contact normals (the hardcoded baseline's) gets the outward mesh normal at the surface point
nearest each pad site; a plan without forces (the executor's default squeeze) gets equal
forces along the inward normals, scaled like any other to the exporter's mean normal force.

Files: ``DIR/<planner>/<object>/<object>-<mode>-<index:03d>.npy``; object folders (written once,
by the parent before the workers start) in ``DIR``'s sibling ``<DIR name>_objects/<object>``,
outside the grasp tree (the evaluator loads every ``**/*.npy`` under ``DIR``).
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from dexgrasp_agents.benchmark.object_spec import ObjectSpec
from dexgrasp_agents.benchmark.results import TrialResult
from dexgrasp_agents.benchmark.schedule import TrialKey
from dexgrasp_agents.benchmark.store import safe
from dexgrasp_env.hand import DEFAULT_HAND
from dexgrasp_env.hand.layout import GRASP_FINGER_INDEX, GRASP_FINGERS
from dexgrasp_env.rotations import quat_to_mat


def objects_dir(export_dir: Path) -> Path:
    """Where the object folders of an export go."""
    return export_dir.parent / f"{export_dir.name}_objects"


def write_object_folders(export_dir: Path, specs: list[ObjectSpec]) -> None:
    """Write each object's DexGraspBench folder (call once, before trials export into it)."""
    from dexgrasp_dataset.io.dexgraspbench_object import write_object_folder

    for spec in specs:
        write_object_folder(_asset(spec), objects_dir(export_dir) / safe(spec.name))


@lru_cache(maxsize=4)
def _asset(spec: ObjectSpec):
    return spec.load_asset()


@lru_cache(maxsize=2)
def _model(spec: ObjectSpec, hand: str, physics: str):
    from dexgrasp_env.sim.scene import SceneConfig, build_scene

    return build_scene(_asset(spec), SceneConfig(hand=hand, physics=physics))


def surface_normals(spec: ObjectSpec, q: np.ndarray, pose: np.ndarray) -> np.ndarray:
    """(3, 3) outward unit normals (world) of the mesh at the points nearest the thumb, index and
    middle pad sites at ``q`` (22,), for the object at ``pose`` (7,)."""
    import trimesh

    from dexgrasp_dataset.caches import cached_kinematics

    kin = cached_kinematics(DEFAULT_HAND)
    pads = kin.fingertips(np.asarray(q, float)[None])[0, list(GRASP_FINGER_INDEX)]
    rot = quat_to_mat(np.asarray(pose[3:7], float) / np.linalg.norm(pose[3:7]))
    local = (pads.detach().numpy().astype(float) - pose[:3]) @ rot
    mesh = _asset(spec).mesh
    _, _, tri = trimesh.proximity.closest_point(mesh, local)
    return mesh.face_normals[tri] @ rot.T


def _plan_arrays(spec: ObjectSpec, plan: dict[str, Any], pose: np.ndarray):
    order = [list(plan["fingers"]).index(f) for f in GRASP_FINGERS]
    as_array = lambda rows: np.array([[np.nan if v is None else v for v in r] for r in rows],  # noqa: E731
                                     float)[order]
    q = np.asarray(plan["q"], float)
    normals, forces = as_array(plan["normals"]), as_array(plan["forces"])
    filled = []
    if not np.isfinite(normals).all():
        normals = surface_normals(spec, q, pose)
        filled.append("normals")
    if not np.any(forces):
        forces = -normals
        filled.append("forces")
    return q, normals, forces, filled


def export_trial(export_dir: Path, spec: ObjectSpec, key: TrialKey, result: TrialResult,
                 settings: dict[str, Any]) -> dict[str, Any]:
    """Write the trial's plan as a grasp file; returns ``{"export": rel path}`` or
    ``{"export_error": reason}`` (an export failure does not fail the trial)."""
    from dexgrasp_dataset.caches import cached_kinematics
    from dexgrasp_dataset.io.dexgraspbench_hand import FINGER_KP, HandObjectScene
    from dexgrasp_dataset.io.dexgraspbench_object import lowest_point
    from dexgrasp_dataset.io.export import SQUEEZE_FORCE, grasp_dict

    try:
        pose = np.asarray(result.info["initial_object_pose"], float)
        q, normals, forces, _ = _plan_arrays(spec, result.plan, pose)
        hand = settings.get("hand", DEFAULT_HAND)
        scene = HandObjectScene(_model(spec, hand, settings["physics"]), pose)
        rec = {"q": q, "rest_pose": pose, "normals": normals, "forces": forces}
        grasp, _ = grasp_dict(cached_kinematics(hand), scene, rec,
                                 objects_dir(export_dir) / safe(spec.name),
                                 lowest_point(_asset(spec), pose), SQUEEZE_FORCE, FINGER_KP)
        rel = Path(safe(key.planner)) / safe(spec.name) / \
            f"{safe(spec.name)}-{key.mode}-{key.index:03d}.npy"
        (export_dir / rel).parent.mkdir(parents=True, exist_ok=True)
        np.save(export_dir / rel, grasp, allow_pickle=True)
        return {"export": str(rel)}
    except Exception as err:  # noqa: BLE001 - the trial stands; the file is reported missing
        return {"export_error": f"{type(err).__name__}: {err}"}


__all__ = ["export_trial", "objects_dir", "surface_normals", "write_object_folders"]
