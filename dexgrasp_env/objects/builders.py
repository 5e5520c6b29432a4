"""The procedural shape builders by kind: what a catalog record's ``kind`` names."""

from __future__ import annotations

from collections.abc import Callable

from dexgrasp_env.objects.shapes import basic as shapes_basic, composite as shapes_composite, extra as shapes_extra, revolved as shapes_revolved
from dexgrasp_env.objects.shapes.basic import Shape

BUILDERS: dict[str, Callable[..., Shape]] = {
    "box": shapes_basic.box,
    "rounded_box": shapes_basic.rounded_box,
    "right_prism": shapes_basic.right_prism,
    "tetrahedron": shapes_basic.tetrahedron,
    "revolve": shapes_revolved.revolve,
    "bumpy_sphere": shapes_composite.bumpy_sphere,
    "studded_brick": shapes_composite.studded_brick,
    "flat_bottle": shapes_composite.flat_bottle,
    "ellipsoid": shapes_extra.ellipsoid,
    "regular_prism": shapes_extra.regular_prism,
    "pyramid": shapes_extra.pyramid,
    "box_union": shapes_extra.box_union,
}


__all__ = ["BUILDERS"]
