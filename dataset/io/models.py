"""The objects of a dataset folder as its records were generated: spec, simulated mass, mesh file.

``meta/info.json``'s ``object_models`` (name -> spec, mass in kg, the mesh file's SHA-256) says
what the generator simulated. Replaying a record faithfully needs the same object: a mesh file
that still exists with the same bytes, and the same mass. Datasets written before masses were
stored get the mass by the generator's own rule (catalog and ``ycb:`` objects their catalog mass,
mesh files ``mesh_density`` x volume; :func:`dexgrasp_dataset.caches.cached_asset`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from dexgrasp_dataset.caches import cached_asset, is_mesh_path
from dexgrasp_dataset.io.manifest import file_sha256
from dexgrasp_dataset.io.meta import object_specs, read_info
from dexgrasp_env.errors import DatasetError, DexGraspError
from dexgrasp_env.hand import DEFAULT_HAND
from dexgrasp_env.objects.loader import MESH_DENSITY


@dataclass(frozen=True)
class ReplayObject:
    """One object as generated: ``name`` (the shards' ``object``), ``spec`` (catalog name,
    ``ycb:`` name or mesh path) and ``mass`` (kg)."""

    name: str
    spec: str
    mass: float

    def env_kwargs(self) -> dict[str, Any]:
        """``DexGrasp-v0`` keyword arguments that build this object with this mass."""
        where = {"object_path": self.spec} if is_mesh_path(self.spec) else {"object_name": self.spec}
        return {**where, "object_mass": self.mass}


def mesh_file_sha256(spec: str) -> str | None:
    """SHA-256 of the file an object spec loads (a mesh path or ``ycb:<name>``), None for a
    catalog object (its geometry is the package's own)."""
    if spec.startswith("ycb:"):
        from dexgrasp_env.objects.meshfile import find_ycb_mesh

        return file_sha256(find_ycb_mesh(spec[4:], None))
    return file_sha256(Path(spec)) if is_mesh_path(spec) else None


def _resolve(name: str, spec: str, model: dict[str, Any], density: float) -> ReplayObject:
    """The object ``name`` as generated, or a DatasetError saying why it cannot be replayed."""
    if is_mesh_path(spec) and not Path(spec).is_file():
        raise DatasetError(f"object {name!r} was generated from the mesh file {spec!r}, which "
                           "does not exist (any more): put it back to replay its records")
    try:
        digest = mesh_file_sha256(spec)
    except DexGraspError as err:
        raise DatasetError(f"object {name!r} ({spec!r}) cannot be loaded: {err}") from err
    stored = model.get("mesh_sha256")
    if stored is not None and digest != stored:
        raise DatasetError(f"object {name!r}: the mesh file {spec!r} changed since the dataset "
                           f"was generated (SHA-256 {digest[:12]}..., generated from "
                           f"{stored[:12]}...): its records would replay on another object")
    mass = model.get("mass")
    if mass is None:  # generated before masses were stored: the generator's rule
        mass = cached_asset(spec, density).mass
    return ReplayObject(name, spec, float(mass))


def _entries(root: Path) -> tuple[dict[str, str], dict[str, dict[str, Any]], float]:
    """(name -> spec, name -> stored model, mesh density kg/m^3) of a dataset folder."""
    info = read_info(root)
    models = info.get("object_models") or {}
    specs = {**object_specs(root), **{n: m["spec"] for n, m in models.items() if "spec" in m}}
    return specs, models, float(info["parameters"].get("mesh_density", MESH_DENSITY))


def replay_objects(dataset_dir: str | Path) -> dict[str, ReplayObject]:
    """Object name -> :class:`ReplayObject` for every object of a dataset folder.

    Raises:
        DatasetError: a corrupt ``meta/info.json``, or an object that cannot be replayed as it
            was generated (its mesh file missing or changed), naming it.
    """
    specs, models, density = _entries(Path(dataset_dir))
    return {name: _resolve(name, spec, models.get(name, {}), density)
            for name, spec in sorted(specs.items())}


def object_problems(dataset_dir: str | Path) -> dict[str, str]:
    """Object name -> why it cannot be replayed faithfully (empty when all can)."""
    specs, models, density = _entries(Path(dataset_dir))
    out = {}
    for name, spec in sorted(specs.items()):
        try:
            _resolve(name, spec, models.get(name, {}), density)
        except DatasetError as err:
            out[name] = str(err)
    return out


def replay_settings(dataset_dir: str | Path) -> dict[str, Any]:
    """The scene a dataset's records were generated in: ``{"hand": registered name, "physics":
    preset, "mesh_density": kg/m^3}`` (the hand named in ``meta/info.json``; ``"builtin"``, as
    datasets before the hand registry say, is the Allegro's alias)."""
    info = read_info(Path(dataset_dir))
    params = info["parameters"]
    return {"hand": str(params.get("hand", info.get("hand", {}).get("source", DEFAULT_HAND))),
            "physics": str(params.get("physics", "default")),
            "mesh_density": float(params.get("mesh_density", MESH_DENSITY))}


__all__ = ["ReplayObject", "mesh_file_sha256", "object_problems", "replay_objects",
           "replay_settings"]
