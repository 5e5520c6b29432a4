"""Resolve the benchmark's ``--objects`` argument: a set name or comma-separated catalog names."""

from __future__ import annotations

from dexgrasp_env.errors import InvalidArgumentError, unknown_name

OBJECT_SETS = ("all", "training", "seen", "familiar", "novel")
EVAL_SETS = ("seen", "familiar", "novel")
"""The paper's evaluation categories (Table 1), in its column order."""


def resolve_objects(spec: str | list[str] | tuple[str, ...]) -> list[str]:
    """Catalog names for ``spec``: ``"seen"`` / ``"familiar"`` / ``"novel"`` / ``"training"`` /
    ``"all"``, a comma-separated list of names, or a sequence of names (order kept, no duplicates).

    Raises:
        UnknownNameError: a name is neither a set nor a catalog object.
        InvalidArgumentError: the selection is empty.
    """
    from dexgrasp_env.objects import list_objects

    items = spec.split(",") if isinstance(spec, str) else list(spec)
    catalog = list(list_objects())
    names: list[str] = []
    for item in (s.strip() for s in items if s.strip()):
        if item in OBJECT_SETS:
            found = catalog if item == "all" else list(list_objects(item))
        elif item in catalog:
            found = [item]
        else:
            raise unknown_name("object or object set", item, [*OBJECT_SETS, *catalog])
        names.extend(n for n in found if n not in names)
    if not names:
        raise InvalidArgumentError(
            f"no objects selected by {spec!r}; use a set ({OBJECT_SETS})"
        )
    return names


def category(sets: tuple[str, ...] | list[str] | frozenset[str]) -> str:
    """The evaluation category of an object with catalog ``sets`` (seen > familiar > novel)."""
    for name in EVAL_SETS:
        if name in sets:
            return name
    return "training" if "training" in sets else "other"


__all__ = ["EVAL_SETS", "OBJECT_SETS", "category", "resolve_objects"]
