"""Reading mesh files, and finding ``ycb:<name>`` inside a YCB folder.

glTF files are y-up by specification; they are turned to z-up (+90 degrees about x) on load, so a
YCB object stands upright in its own frame whichever layout it came in.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np
import trimesh

from dexgrasp_env.errors import AssetError, InvalidArgumentError, unknown_name

MESH_SUFFIXES = (".obj", ".stl", ".ply", ".glb", ".gltf")
Y_UP_SUFFIXES = (".glb", ".gltf")
_Y_TO_Z = np.array([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]], dtype=float)


def read_mesh(path: str | os.PathLike[str]) -> trimesh.Trimesh:
    """The triangle mesh in file ``path`` (units as stored, m expected), z up."""
    path = Path(path)
    if not path.is_file():
        raise AssetError(f"mesh file {str(path)!r} does not exist")
    if path.suffix.lower() not in MESH_SUFFIXES:
        raise InvalidArgumentError(
            f"mesh file {str(path)!r}: unsupported suffix {path.suffix!r}; valid: "
            + ", ".join(MESH_SUFFIXES)
        )
    try:
        mesh = trimesh.load(path, force="mesh", process=True)
    except Exception as exc:  # trimesh raises many types on corrupt files
        raise AssetError(f"mesh file {str(path)!r} could not be read: {exc}") from exc
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise AssetError(f"mesh file {str(path)!r} holds no triangles")
    mesh = trimesh.Trimesh(mesh.vertices, mesh.faces, process=True)  # drop visuals, keep geometry
    if path.suffix.lower() in Y_UP_SUFFIXES:
        mesh.apply_transform(_Y_TO_Z)
    return mesh


def ycb_root(ycb_dir: str | os.PathLike[str] | None) -> Path:
    """The YCB folder: ``ycb_dir``, else ``$DEXGRASP_YCB_DIR``; AssetError when neither exists."""
    folder = ycb_dir if ycb_dir is not None else os.environ.get("DEXGRASP_YCB_DIR")
    if folder is None:
        raise AssetError("ycb objects need ycb_dir= or the environment variable DEXGRASP_YCB_DIR")
    if not Path(folder).is_dir():
        raise AssetError(f"YCB folder {str(folder)!r} does not exist")
    return Path(folder)


def find_ycb_mesh(name: str, ycb_dir: str | os.PathLike[str] | None) -> Path:
    """Path of YCB object ``name`` ('gelatin_box' or '009_gelatin_box') in the folder.

    Accepts ``<id>_<name>/google_16k/textured.obj`` (official layout) and
    ``<id>_<name>_textured.gltf`` (flat layout, also .glb/.obj), the id being optional.
    """
    root = ycb_root(ycb_dir)
    found = _ycb_index(root)
    bare = re.sub(r"^\d{3}_", "", name)
    for key in (name, bare):
        if key in found:
            return found[key]
    raise unknown_name(f"YCB object in {str(root)!r}", name, sorted(found))


def _ycb_index(root: Path) -> dict[str, Path]:
    """Map both '<id>_<name>' and '<name>' to the mesh file of every object in ``root``."""
    index: dict[str, Path] = {}
    for entry in sorted(root.iterdir()):
        official = entry / "google_16k" / "textured.obj"
        match = re.fullmatch(r"(.+?)_textured\.(gltf|glb|obj)", entry.name)
        if entry.is_dir() and official.is_file():
            stem, path = entry.name, official
        elif entry.is_file() and match:
            stem, path = match.group(1), entry
        else:
            continue
        index.setdefault(stem, path)
        index.setdefault(re.sub(r"^\d{3}_", "", stem), path)
    return index
