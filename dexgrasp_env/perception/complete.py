"""Completing the underside of an object cloud that cameras above the table cannot see.

Cameras look down on the object, so the lowest observed point lies ``gap`` above the table: a
fraction of a millimetre to a few millimetres for an object with vertical sides (a box, a standing
can), one to two centimetres for a curved underside (a can or a capsule lying down, an ellipsoid,
a ball). The object rests on the table, so its model must reach it: a model left floating drops
by ``gap`` when it is simulated, and every pad planned on it misses.

- ``gap <= vertical_gap``: the sides are visible down to the table; the points of the lowest
  ``base_band`` are projected onto the table (the sides continue straight down). The band is
  thick because a fused cloud holds few points near the table (9 of the sugar box's 1,019
  within 4 mm of its lowest one, all on two faces: a base made of them alone was a sliver under
  one edge, on which the model toppled).
- a larger ``gap``: the hidden band is filled by mirror symmetry about the object's mid-height
  (the top band ``[top - gap, top]`` reflected onto ``[0, gap]``): a lying can, capsule or
  ellipsoid gets its round underside back and rests on a line or a point, as the object does.
  A flat support face there would make the model stand steady where the object rolls.

Each rule is a guess about what the cameras did not see; :func:`underside_completions` returns
both, the one the gap suggests first, and the model keeps the first under which it rests on the
table as the object was seen resting (:mod:`dexgrasp_env.perception.rest`): a mirrored
underside can be narrower than the real one (a pear's round bottom is wider than its top), and a
model that rolls over in simulation makes every grasp formed on it fail.

Only the model is completed; the support check (``Certifier``'s ``support``) keeps judging pads
against the observed points, so no plan rests a pad on completed surface.
"""

from __future__ import annotations

import numpy as np

from dexgrasp_env.errors import InvalidArgumentError

VERTICAL_GAP = 0.004
"""m: a gap up to this is closed by continuing the sides straight down (the segmentation's own
table tolerance is 4 mm, so a box's lowest observed points sit about that high)."""
BASE_BAND = 0.015
"""m: the height of the lowest band of points whose projection makes a vertical-sided base."""


COMPLETIONS = ("vertical", "mirror")
"""The underside completion rules (module docstring)."""


def underside_completions(points: np.ndarray, table_height: float = 0.0,
                          vertical_gap: float = VERTICAL_GAP,
                          base_band: float = BASE_BAND) -> list[tuple[str, np.ndarray]]:
    """The candidate completions of the unseen underside of the object cloud ``points`` (N, 3)
    world (m) resting on the table ``z = table_height``: ``(rule, points (M, 3))`` per rule of
    :data:`COMPLETIONS`, the one the gap suggests first; empty when the cloud reaches the table."""
    p = np.asarray(points, float)
    if p.ndim != 2 or p.shape[1] != 3 or not len(p):
        raise InvalidArgumentError(f"points must be a non-empty (N, 3) cloud in m, got shape {p.shape}")
    z = p[:, 2] - float(table_height)
    gap, top = float(z.min()), float(z.max())
    if gap <= 1e-6:
        return []
    low = p[z <= gap + base_band].copy()
    low[:, 2] = float(table_height)
    band = p[z >= top - gap].copy()
    band[:, 2] = float(table_height) + (top - (band[:, 2] - float(table_height)))
    both = [("vertical", low), ("mirror", band)]
    return both if gap <= vertical_gap else both[::-1]


def complete_underside(points: np.ndarray, table_height: float = 0.0,
                       vertical_gap: float = VERTICAL_GAP, base_band: float = BASE_BAND) -> np.ndarray:
    """The points (M, 3) world (m) of the completion the gap suggests (the first of
    :func:`underside_completions`); empty (0, 3) when the cloud already reaches the table."""
    candidates = underside_completions(points, table_height, vertical_gap, base_band)
    return candidates[0][1] if candidates else np.zeros((0, 3))


__all__ = ["BASE_BAND", "COMPLETIONS", "VERTICAL_GAP", "complete_underside", "underside_completions"]
