"""Catalog look-ups: object names by set, and the procedural shape of a catalog entry."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from dexgrasp_env.errors import unknown_name
from dexgrasp_env.objects import shapes_basic, shapes_composite, shapes_revolved
from dexgrasp_env.objects.catalog_data import CATALOG
from dexgrasp_env.objects.shapes_basic import Shape

SETS = ("training", "seen", "familiar", "novel")

BUILDERS: dict[str, Callable[..., Shape]] = {
    "box": shapes_basic.box,
    "rounded_box": shapes_basic.rounded_box,
    "right_prism": shapes_basic.right_prism,
    "tetrahedron": shapes_basic.tetrahedron,
    "revolve": shapes_revolved.revolve,
    "bumpy_sphere": shapes_composite.bumpy_sphere,
    "studded_brick": shapes_composite.studded_brick,
    "flat_bottle": shapes_composite.flat_bottle,
}


def list_objects(which: str | None = None) -> list[str]:
    """Catalog names: all 23 when ``which`` is None, else those of the set ``which``.

    ``which``: one of 'training', 'seen', 'familiar', 'novel'. Names keep the catalog order.
    """
    if which is None:
        return list(CATALOG)
    if which not in SETS:
        raise unknown_name("object set", which, SETS)
    return [name for name, entry in CATALOG.items() if which in entry["sets"]]


def catalog_entry(name: str) -> dict[str, Any]:
    """The catalog record of ``name`` (kind, args, mass, sets, ...); UnknownNameError otherwise."""
    if name not in CATALOG:
        raise unknown_name("object", name, CATALOG)
    return CATALOG[name]


def build_shape(name: str) -> Shape:
    """The procedural :class:`Shape` of catalog entry ``name`` in its build frame (m, z up)."""
    entry = catalog_entry(name)
    return BUILDERS[entry["kind"]](**entry["args"])


def expected_size(name: str) -> np.ndarray:
    """Catalog bounding-box size (3,) in m of ``name`` in its build frame (x, y, z)."""
    return np.asarray(catalog_entry(name)["size"], dtype=float)
