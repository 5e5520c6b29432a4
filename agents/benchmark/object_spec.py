"""One benchmark object: its name, evaluation category, and (mesh files) path and mass."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

EVAL_SETS = ("seen", "familiar", "novel")
"""The paper's evaluation categories (Table 1), in its column order."""


@dataclass(frozen=True)
class ObjectSpec:
    """One benchmark object.

    Attributes:
        name: the key used in tables, seeds and file names (catalog name, or the mesh file's stem).
        category: evaluation set (seen, familiar, novel, training, dev, other) or, for a mesh folder,
            the folder's name.
        path: the mesh file (None for catalog objects).
        mass: kg for a mesh file (from ``masses.json`` or the folder's default density).
        mass_source: ``"catalog"``, ``"masses.json"`` or ``"density <d> kg/m^3"``.
    """

    name: str
    category: str
    path: str | None = None
    mass: float | None = None
    mass_source: str = "catalog"

    def env_kwargs(self) -> dict[str, Any]:
        """``DexGraspEnv`` keyword arguments selecting this object."""
        if self.path is None:
            return {"object_name": self.name}
        return {"object_name": self.name, "object_path": self.path, "object_mass": self.mass}

    def load_asset(self):
        """The :class:`~dexgrasp_env.objects.ObjectAsset` (catalog or mesh file at ``mass``)."""
        from dexgrasp_env.objects import load_object

        return load_object(self.name if self.path is None else self.path, mass=self.mass)


def category(sets: tuple[str, ...] | list[str] | frozenset[str]) -> str:
    """The evaluation category of an object with catalog ``sets`` (seen > familiar > novel)."""
    for name in EVAL_SETS:
        if name in sets:
            return name
    if "training" in sets:
        return "training"
    return "dev" if "dev" in sets else "other"


__all__ = ["EVAL_SETS", "ObjectSpec", "category"]
