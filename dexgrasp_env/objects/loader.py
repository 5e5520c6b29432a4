"""``load_object``: a catalog name, ``ycb:<name>`` or a mesh file path -> :class:`ObjectAsset`."""

from __future__ import annotations

import os
from pathlib import Path

from dexgrasp_env.errors import unknown_name
from dexgrasp_env.objects.asset import ObjectAsset
from dexgrasp_env.objects.assemble import assemble, resolve_mass
from dexgrasp_env.validation import check_optional_positive
from dexgrasp_env.objects.catalog import build_shape, catalog_entry, is_catalog_name
from dexgrasp_env.objects.catalog_data import CATALOG, YCB_MASSES
from dexgrasp_env.objects.decompose import convex_parts
from dexgrasp_env.objects.meshfile import MESH_SUFFIXES, find_ycb_mesh, read_mesh
from dexgrasp_env.objects.repair import repaired, sdf_proxy

PathLike = str | os.PathLike[str]


MESH_DENSITY = 500.0
"""kg/m^3: the density given to a mesh file whose mass nobody stated, wherever the project must
simulate one (the dataset generator, camera clouds, renders, a benchmark folder without
``masses.json``); a solid plastic part is about this dense."""


def load_object(
    name: str | os.PathLike[str],
    *,
    mass: float | None = None,
    density: float | None = None,
    scale: float = 1.0,
    ycb_dir: PathLike | None = None,
    cache_dir: PathLike | None = None,
) -> ObjectAsset:
    """Load an object with its origin at the centre of mass (object frame, m).

    Args:
        name: a catalog name (``list_objects()``), ``'ycb:<name>'`` (resolved in ``ycb_dir`` or
            ``$DEXGRASP_YCB_DIR``), or a mesh file path (.obj .stl .ply .glb .gltf, metres).
        mass: kg; default: the catalog / YCB mass (times ``scale**3``); required (or ``density``)
            for a file path.
        density: kg/m^3, instead of ``mass``.
        scale: uniform scale factor applied to the geometry.
        ycb_dir: folder of YCB meshes (official or flat layout).
        cache_dir: cache of convex decompositions (default ``$DEXGRASP_CACHE_DIR`` or
            ``~/.cache/dexgrasp``).

    Raises UnknownNameError (unknown name), AssetError (missing or unreadable file),
    InvalidArgumentError (mass, density or scale not finite and > 0).
    """
    check_optional_positive("scale", scale)
    check_optional_positive("mass", mass)
    check_optional_positive("density", density)
    text = os.fspath(name)
    if is_catalog_name(text):
        return _catalog(text, mass, density, scale)
    if text.startswith("ycb:"):
        path = find_ycb_mesh(text[4:], ycb_dir)
        default = YCB_MASSES.get(_bare(text[4:]))
        meta = dict(name=text, kind="ycb", sets=CATALOG.get(_bare(text[4:]), {}).get("sets", ()))
        return _from_file(path, meta, mass, density, default, scale, cache_dir)
    if Path(text).suffix.lower() in MESH_SUFFIXES or os.sep in text:
        meta = dict(name=Path(text).stem, kind="mesh", sets=())
        return _from_file(Path(text), meta, mass, density, None, scale, cache_dir)
    raise unknown_name("object", text, list(CATALOG) + ["ycb:<name>", "<mesh file path>"])


def _catalog(name: str, mass: float | None, density: float | None, scale: float) -> ObjectAsset:
    entry = catalog_entry(name)
    shape = build_shape(name)
    volume = shape.mesh.volume * scale**3
    kg = resolve_mass(mass, density, volume, entry["mass"] * scale**3)
    geometry = dict(mesh=shape.mesh, parts=shape.parts, sdf_mesh=shape.mesh, sdf_source="mesh")
    meta = dict(name=name, kind="procedural", sets=entry["sets"])
    return assemble(geometry, mass=kg, scale=scale, down=entry.get("down", (0, 0, -1)), meta=meta)


def _from_file(
    path: Path,
    meta: dict,
    mass: float | None,
    density: float | None,
    default: float | None,
    scale: float,
    cache_dir: PathLike | None,
) -> ObjectAsset:
    mesh = read_mesh(path)
    resolve_mass(mass, density, 1.0, default)  # validate before the slow decomposition
    fixed = mesh if mesh.is_watertight else repaired(mesh)
    parts = convex_parts(fixed, cache_dir=cache_dir)
    sdf, source = sdf_proxy(mesh, fixed, parts, meta["name"])
    kg = resolve_mass(mass, density, sdf.volume * scale**3, default)
    surface = mesh if source != "mesh" else sdf
    geometry = dict(mesh=surface, parts=parts, sdf_mesh=sdf, sdf_source=source)
    return assemble(geometry, mass=kg, scale=scale, down=(0, 0, -1), meta=meta)


def _bare(name: str) -> str:
    return name.split("_", 1)[1] if name[:3].isdigit() and name[3:4] == "_" else name

