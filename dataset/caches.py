"""Per-process caches of what a worker needs for its tasks: the object, its scene, the hand.

Loading an object (and a convex decomposition) and compiling a scene take longer than one task's
bookkeeping, so each worker keeps the last few; the caches hold only immutable inputs.
"""

from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path

import mujoco

from dexgrasp_env.objects import ObjectAsset, list_objects, load_object
from dexgrasp_env.errors import unknown_name
from dexgrasp_env.objects.catalog import SETS, is_catalog_name


def is_mesh_path(spec: str) -> bool:
    """True when an ``--objects`` entry names a mesh file rather than a catalog object."""
    return os.sep in spec or Path(spec).suffix.lower() in (".obj", ".stl", ".ply", ".glb", ".gltf")


def expand_objects(specs: str | list[str]) -> list[str]:
    """Object specs from ``--objects``: comma-separated catalog names, ``ycb:<name>``, mesh paths,
    or a set name (``training``, ``seen``, ``familiar``, ``novel``, ``all``); order kept, no repeats."""
    items = specs.split(",") if isinstance(specs, str) else list(specs)
    out: list[str] = []
    for item in (s.strip() for s in items):
        names = list_objects() if item == "all" else list_objects(item) if item in SETS else [item]
        out.extend(n for n in names if n and n not in out)
    for name in out:  # a typo is bad input: refused before any work, not a failed task
        if not (is_catalog_name(name) or name.startswith("ycb:") or is_mesh_path(name)):
            raise unknown_name("object, object set or mesh path", name,
                               [*list_objects(), *SETS, "all", "ycb:<name>", "<mesh file path>"])
    return out


@lru_cache(maxsize=4)
def cached_asset(spec: str, mesh_density: float) -> ObjectAsset:
    """``load_object(spec)``; mesh paths get ``density=mesh_density`` (kg/m^3)."""
    if is_mesh_path(spec):
        return load_object(spec, density=mesh_density)
    return load_object(spec)


@lru_cache(maxsize=2)
def cached_model(spec: str, mesh_density: float, hand: str, physics: str) -> mujoco.MjModel:
    """The compiled scene (table + hand + object) of an object spec."""
    from dexgrasp_env.sim.scene import SceneConfig, build_scene

    return build_scene(cached_asset(spec, mesh_density), SceneConfig(hand=hand, physics=physics))


@lru_cache(maxsize=1)
def cached_kinematics(hand: str):
    """``HandKinematics(dtype=float64)`` of a hand source."""
    import torch

    from dexgrasp_env.kinematics import HandKinematics

    return HandKinematics(dtype=torch.float64, source=hand)


__all__ = ["cached_asset", "cached_kinematics", "cached_model", "expand_objects", "is_mesh_path"]
