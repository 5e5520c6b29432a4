"""Resolve the benchmark's ``--objects`` argument to :class:`ObjectSpec` entries.

An entry is a catalog set (``seen``, ``familiar``, ``novel``, ``training``, ``all``; ``dev`` for
the development set, on which constants are tuned), a catalog or development-set name, or a
folder of mesh files (one object per file, see :mod:`.folder`); entries are
comma-separated, order kept, no duplicates.
"""

from __future__ import annotations

from pathlib import Path

from dexgrasp_agents.benchmark.object_spec import EVAL_SETS, ObjectSpec, category
from dexgrasp_env.cli import object_set_choices
from dexgrasp_env.errors import InvalidArgumentError, unknown_name

OBJECT_SETS = object_set_choices()


def resolve_objects(spec: str | list[str] | tuple[str, ...]) -> list[str]:
    """Catalog names for ``spec`` (sets or names; see :func:`resolve_object_specs`)."""
    return [o.name for o in resolve_object_specs(spec, allow_folders=False)]


def resolve_object_specs(spec: str | list[str] | tuple[str, ...], *,
                         allow_folders: bool = True,
                         default_density: float | None = None) -> list[ObjectSpec]:
    """The objects selected by ``spec``: sets, catalog names and (``allow_folders``) mesh folders.

    Raises:
        UnknownNameError: an entry is neither a set, a catalog object nor an existing folder.
        InvalidArgumentError: the selection is empty, or two objects share a name.
        AssetError: a folder holds no mesh file or a bad ``masses.json``.
    """
    from dexgrasp_env.objects import list_objects
    from dexgrasp_env.objects.catalog import is_catalog_name

    items = spec.split(",") if isinstance(spec, str) else list(spec)
    catalog = list(list_objects())
    out: dict[str, ObjectSpec] = {}
    for item in (s.strip() for s in items if s.strip()):
        if item in OBJECT_SETS:
            found = [_catalog_spec(n) for n in
                     (catalog if item == "all" else list_objects(item))]
        elif is_catalog_name(item):
            found = [_catalog_spec(item)]
        elif allow_folders and Path(item).is_dir():
            from dexgrasp_agents.benchmark.folder import folder_objects

            found = folder_objects(item, default_density)
        else:
            choices = [*OBJECT_SETS, *catalog] + (["<mesh folder>"] if allow_folders else [])
            raise unknown_name("object, object set or mesh folder", item, choices)
        for obj in found:
            if obj.name in out and out[obj.name] != obj:
                raise InvalidArgumentError(
                    f"two objects are named {obj.name!r} ({out[obj.name].path or 'catalog'} and "
                    f"{obj.path or 'catalog'}); rename one mesh file")
            out.setdefault(obj.name, obj)
    if not out:
        raise InvalidArgumentError(
            f"no objects selected by {spec!r}; use a set ({', '.join(OBJECT_SETS)}), catalog "
            "names or a mesh folder")
    return list(out.values())


def _catalog_spec(name: str) -> ObjectSpec:
    from dexgrasp_env.objects.catalog import catalog_entry

    return ObjectSpec(name, category(tuple(catalog_entry(name)["sets"])))


__all__ = ["EVAL_SETS", "OBJECT_SETS", "ObjectSpec", "category", "resolve_object_specs",
           "resolve_objects"]
