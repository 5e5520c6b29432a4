"""Resolve the env's object arguments (catalog name or mesh path, mass override) to an ObjectAsset."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from dexgrasp_env.errors import AssetError, InvalidArgumentError

if TYPE_CHECKING:
    from dexgrasp_env.objects import ObjectAsset

OBJECT_MASS_RANGE = (1e-3, 100.0)
"""kg: the object masses the scene accepts (a gram to 100 kg). MuJoCo itself refuses far lighter
bodies only once their inertia rounds to zero (about 1e-12 kg for a gelatin box), with a raw
``ValueError``; nothing a hand grasps lies outside this range."""


def check_object_mass(mass: object) -> None:
    """Raise unless ``mass`` is None or a number (kg) inside :data:`OBJECT_MASS_RANGE`."""
    if mass is None:
        return
    lo, hi = OBJECT_MASS_RANGE
    try:
        ok = bool(np.isfinite(float(mass)) and lo <= float(mass) <= hi)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        ok = False
    if not ok or isinstance(mass, bool):
        raise InvalidArgumentError(
            f"object_mass must be a finite number of kg in [{lo:g}, {hi:g}], got {mass!r}"
        )


def load_env_asset(
    name: str, path: str | None = None, mass: float | None = None
) -> ObjectAsset:
    """The asset for ``name`` (catalog or ``ycb:<name>``) or for the mesh file ``path``.

    Args:
        mass: kg, overriding the catalog mass (required for a mesh file).

    Raises:
        UnknownNameError: ``name`` is not in the catalog (the message lists it).
        AssetError: ``path`` does not exist or cannot be read as a mesh.
        InvalidArgumentError: ``mass`` is not a number in :data:`OBJECT_MASS_RANGE` kg (or
            missing for a mesh file).
    """
    from dexgrasp_env.objects import load_object

    check_object_mass(mass)
    if path is None:
        return load_object(name, mass=mass)
    if not Path(path).is_file():
        raise AssetError(f"object mesh file {str(path)!r} does not exist")
    if mass is None:
        raise InvalidArgumentError(
            f"object_mass (kg) is required with object_path={str(path)!r}"
        )
    return load_object(str(path), mass=mass)


__all__ = ["OBJECT_MASS_RANGE", "check_object_mass", "load_env_asset"]
