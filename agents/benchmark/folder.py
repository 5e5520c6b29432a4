"""A folder of mesh files as a benchmark object set (held-out generalisation studies).

Every file with a mesh suffix (.obj .stl .ply .glb .gltf, in metres) is one object named by its
stem; files are taken in sorted name order. Masses (kg) come from an optional ``masses.json``
next to them (``{"<stem>": kg, ...}``); objects it does not list get the mass of their watertight
volume at ``default_density`` (:data:`DEFAULT_DENSITY`, the dataset generator's mesh density).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from dexgrasp_agents.benchmark.object_spec import ObjectSpec
from dexgrasp_env.errors import AssetError
from dexgrasp_env.objects.loader import MESH_DENSITY

DEFAULT_DENSITY = MESH_DENSITY
"""kg/m^3 for mesh files without a ``masses.json`` entry
(:data:`~dexgrasp_env.objects.loader.MESH_DENSITY`)."""
MASSES_FILE = "masses.json"


def folder_objects(folder: str | Path, default_density: float | None = None) -> list[ObjectSpec]:
    """One :class:`ObjectSpec` per mesh file of ``folder`` (category: the folder's name).

    Raises:
        AssetError: no mesh file in the folder; ``masses.json`` unreadable, naming a file that is
            not there, or holding a mass that is not a finite number > 0.
    """
    from dexgrasp_env.objects import load_object
    from dexgrasp_env.objects.meshfile import MESH_SUFFIXES

    root = Path(folder).resolve()
    files = sorted(p for p in root.iterdir() if p.is_file() and p.suffix.lower() in MESH_SUFFIXES)
    if not files:
        raise AssetError(f"mesh folder {str(root)!r} holds no mesh file (expected one of "
                         f"{', '.join(MESH_SUFFIXES)})")
    masses = _masses(root, {p.stem for p in files})
    density = DEFAULT_DENSITY if default_density is None else float(default_density)
    out = []
    for path in files:
        if path.stem in masses:
            mass, source = masses[path.stem], MASSES_FILE
        else:
            mass = float(load_object(str(path), density=density).mass)
            source = f"density {density:g} kg/m^3"
        out.append(ObjectSpec(path.stem, root.name, str(path), mass, source))
    return out


def _masses(root: Path, stems: set[str]) -> dict[str, float]:
    path = root / MASSES_FILE
    if not path.is_file():
        return {}
    try:
        doc = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as err:
        raise AssetError(f"{path} is not readable JSON ({err})") from err
    if not isinstance(doc, dict):
        raise AssetError(f"{path} must hold an object {{\"<mesh stem>\": kg}}, got {type(doc).__name__}")
    out = {}
    for name, kg in doc.items():
        if name not in stems:
            raise AssetError(f"{path} names {name!r}, which is no mesh file there; valid names: "
                             f"{', '.join(sorted(stems))}")
        if isinstance(kg, bool) or not isinstance(kg, (int, float)) or not (math.isfinite(kg) and kg > 0):
            raise AssetError(f"{path}: mass of {name!r} must be a finite number > 0 kg, got {kg!r}")
        out[name] = float(kg)
    return out


__all__ = ["DEFAULT_DENSITY", "MASSES_FILE", "folder_objects"]
