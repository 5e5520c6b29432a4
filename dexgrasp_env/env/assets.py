"""Resolve the env's object arguments (catalog name or mesh path, mass override) to an ObjectAsset."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from dexgrasp_env.errors import AssetError, InvalidArgumentError

if TYPE_CHECKING:
    from dexgrasp_env.objects import ObjectAsset


def load_env_asset(
    name: str, path: str | None = None, mass: float | None = None
) -> ObjectAsset:
    """The asset for ``name`` (catalog or ``ycb:<name>``) or for the mesh file ``path``.

    Args:
        mass: kg, overriding the catalog mass (required for a mesh file).

    Raises:
        UnknownNameError: ``name`` is not in the catalog (the message lists it).
        AssetError: ``path`` does not exist or cannot be read as a mesh.
        InvalidArgumentError: ``mass`` is not a finite number > 0 (or missing for a mesh file).
    """
    from dexgrasp_env.objects import load_object

    if mass is not None and not (np.isfinite(mass) and mass > 0):
        raise InvalidArgumentError(
            f"object_mass must be a finite number > 0 kg, got {mass!r}"
        )
    if path is None:
        return load_object(name, mass=mass)
    if not Path(path).is_file():
        raise AssetError(f"object mesh file {str(path)!r} does not exist")
    if mass is None:
        raise InvalidArgumentError(
            f"object_mass (kg) is required with object_path={str(path)!r}"
        )
    return load_object(str(path), mass=mass)


__all__ = ["load_env_asset"]
