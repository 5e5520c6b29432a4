"""DexGraspBench object folders: the convex collision parts of an :class:`ObjectAsset`.

DexGraspBench loads an object from a FOLDER (its ``obj_path``)::

    <folder>/info/simplified.json       {"mass": m, "density": rho, "scale": s}
    <folder>/urdf/meshes/*.obj          the convex collision pieces, every file loaded as one geom

in the object frame of ``obj_pose`` (metres). It reads ``m / (rho s^3)`` as the mesh volume at
scale 1 and sets the density so that the object weighs its configured mass (0.1 kg), so the rule
``m / (rho s^3) = V`` must hold with ``V`` the volume MuJoCo integrates: the sum of the pieces'
volumes. ``mass`` is the asset's real mass (kg); ``scale`` is 1 (the pieces are in metres).
"""

from __future__ import annotations

import json
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh

from dexgrasp_env.objects import ObjectAsset
from dexgrasp_env.rotations import quat_to_mat

PIECE_DIR = Path("urdf") / "meshes"
INFO_FILE = Path("info") / "simplified.json"


@dataclass(frozen=True)
class ObjectFolder:
    """A written object folder: ``path`` (absolute), piece count, total piece volume (m^3),
    mass (kg) and density (kg/m^3) as written to ``info/simplified.json``."""

    path: Path
    pieces: int
    volume: float
    mass: float
    density: float


def convex_pieces(asset: ObjectAsset) -> list[trimesh.Trimesh]:
    """The asset's collision parts as closed convex meshes (object frame, m): the convex hull
    of each part's vertices (k, 3), which is the shape MuJoCo collides for a mesh geom."""
    return [trimesh.Trimesh(np.asarray(p, float), process=True).convex_hull
            for p in asset.collision_parts]


def write_object_folder(asset: ObjectAsset, folder: str | Path) -> ObjectFolder:
    """Write ``asset`` as a DexGraspBench object folder at ``folder`` (replacing an existing one,
    since every file under ``urdf/meshes`` is loaded). Returns what was written."""
    folder = Path(folder).resolve()
    if folder.exists():
        shutil.rmtree(folder)
    (folder / PIECE_DIR).mkdir(parents=True)
    (folder / INFO_FILE).parent.mkdir(parents=True)
    pieces = convex_pieces(asset)
    for i, piece in enumerate(pieces):
        piece.export(folder / PIECE_DIR / f"convex_piece_{i:03d}.obj")
    volume = float(sum(p.volume for p in pieces))
    mass = float(asset.mass)
    density = mass / volume
    info = {"mass": mass, "density": density, "scale": 1.0, "object": asset.name,
            "volume_m3": volume, "pieces": len(pieces)}
    (folder / INFO_FILE).write_text(json.dumps(info, indent=1))
    return ObjectFolder(folder, len(pieces), volume, mass, density)


def lowest_point(asset: ObjectAsset, pose: np.ndarray) -> float:
    """World z (m) of the lowest collision vertex of ``asset`` at ``pose`` (7,) (position m,
    quaternion w, x, y, z): 0 when it rests on DexGraspBench's tabletop floor z = 0."""
    pose = np.asarray(pose, float)
    rot = quat_to_mat(pose[3:7] / np.linalg.norm(pose[3:7]))
    return float(pose[2] + min((np.asarray(p, float) @ rot[2]).min() for p in asset.collision_parts))


__all__ = ["INFO_FILE", "PIECE_DIR", "ObjectFolder", "convex_pieces", "lowest_point",
           "write_object_folder"]
