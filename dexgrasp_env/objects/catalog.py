"""Catalog look-ups: object names by set, and the procedural shape of a catalog entry.

Two catalogs share these look-ups: the paper's 23 objects (:data:`~.catalog_data.CATALOG`:
training, seen, familiar and novel sets) and the development set
(:func:`~dexgrasp_env.objects.dev_set.dev_catalog`, set ``"dev"``), on which constants are chosen.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np

from dexgrasp_env.errors import unknown_name
from dexgrasp_env.objects.builders import BUILDERS
from dexgrasp_env.objects.catalog_data import CATALOG
from dexgrasp_env.objects.shapes.basic import Shape

SETS = ("training", "seen", "familiar", "novel", "dev")


@lru_cache(maxsize=1)
def dev_entries() -> dict[str, dict[str, Any]]:
    """The development catalog (generated once per process from its fixed seed)."""
    from dexgrasp_env.objects.dev_set import dev_catalog

    return dev_catalog()


def is_catalog_name(name: str) -> bool:
    """Whether ``name`` is a paper catalog object or a development-set object."""
    return name in CATALOG or (name.startswith("dev_") and name in dev_entries())


def list_objects(which: str | None = None) -> list[str]:
    """Catalog names: the paper's 23 when ``which`` is None, else those of the set ``which``.

    ``which``: one of 'training', 'seen', 'familiar', 'novel' (the paper's sets) or 'dev' (the
    development set, :mod:`dexgrasp_env.objects.dev_set`). Names keep the catalog order.
    """
    if which is None:
        return list(CATALOG)
    if which not in SETS:
        raise unknown_name("object set", which, SETS)
    if which == "dev":
        return list(dev_entries())
    return [name for name, entry in CATALOG.items() if which in entry["sets"]]


def catalog_entry(name: str) -> dict[str, Any]:
    """The catalog record of ``name`` (kind, args, mass, sets, ...); UnknownNameError otherwise."""
    if name in CATALOG:
        return CATALOG[name]
    if is_catalog_name(name):
        return dev_entries()[name]
    raise unknown_name("object", name, list(CATALOG) + ["dev_* (list_objects('dev'))"])


def build_shape(name: str) -> Shape:
    """The procedural :class:`Shape` of catalog entry ``name`` in its build frame (m, z up)."""
    entry = catalog_entry(name)
    return BUILDERS[entry["kind"]](**entry["args"])


def expected_size(name: str) -> np.ndarray:
    """Catalog bounding-box size (3,) in m of ``name`` in its build frame (x, y, z)."""
    return np.asarray(catalog_entry(name)["size"], dtype=float)


__all__ = ["BUILDERS", "SETS", "build_shape", "catalog_entry", "dev_entries", "expected_size",
           "is_catalog_name", "list_objects"]
