"""The development set: procedural objects for choosing constants, apart from the evaluation set.

Every constant of the certificate, the planner and perception is chosen on these objects (or on
the six training objects); the 20 evaluation objects are only measured. The set is generated from
a fixed seed (:data:`DEV_SEED`): :data:`DEV_SIZE` objects drawn round-robin from
:data:`FAMILIES` (boxes, rounded boxes, cylinders, cups, bottles with a neck, waisted vases,
capsules, ellipsoids, regular prisms, pyramids, wedges, L / T brackets, dumbbells, bumpy balls,
studded bricks), each with sampled dimensions, a density of 150-1000 kg/m^3 (mass kept within
0.03-0.8 kg, the range of the evaluation set) and a resting pose, standing or lying (``down``;
capsules always lie: they cannot stand on a round end).

A draw is rejected, and drawn again, when no horizontal cross-section fits the hand's grasp
(every side of its table footprint above ``MAX_GRASP_WIDTH``) or when it copies a paper object:
the same family as an evaluation or training object with every sorted bounding-box dimension
within ``COPY_TOLERANCE`` of it (``is_copy``). Names are ``dev_<family>_<index>``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from dexgrasp_env.objects.builders import BUILDERS
from dexgrasp_env.objects.catalog_data import CATALOG

DEV_SEED = 20261223
DEV_SIZE = 36
MASS_RANGE = (0.03, 0.8)
"""kg: the evaluation set's masses span 0.04 (lego) to 0.80 (alcohol bottle)."""
DENSITY_RANGE = (150.0, 1000.0)
MAX_GRASP_WIDTH = 0.10
"""m: the narrowest side of a dev object's table footprint, or its height, stays within this."""
MAX_FOOTPRINT = 0.095
"""m: a box lies flat only when the narrow side of its footprint is within this (a pinch across it)."""
COPY_TOLERANCE = 0.15
"""Relative: a draw whose sorted bounding box is this close to a paper object of its family is a copy."""

_UP, _LYING = None, (1.0, 0.0, 0.0)
PAPER_FAMILY = {"box": "box", "rounded_box": "rounded_box", "revolve": "revolve",
                "right_prism": "wedge", "tetrahedron": "pyramid", "bumpy_sphere": "bumpy_ball",
                "studded_brick": "studded_brick", "flat_bottle": "revolve"}
"""The dev family each paper catalog kind counts as, for the copy check."""


def _u(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(rng.uniform(lo, hi))


def _pose(rng: np.random.Generator, p_lying: float = 0.5) -> Any:
    return _LYING if rng.random() < p_lying else _UP


def _box(rng):
    a, b, c = sorted([_u(rng, 0.03, 0.08), _u(rng, 0.04, 0.14), _u(rng, 0.06, 0.20)])
    lying = rng.random() < 0.5 and b <= MAX_FOOTPRINT  # lying flat needs a narrow footprint
    size = (c, b, a) if lying else (b, a, c)
    return "box", {"size": size}, None


def _rounded_box(rng):
    a, b, c = sorted([_u(rng, 0.035, 0.08), _u(rng, 0.05, 0.13), _u(rng, 0.06, 0.18)])
    vertical = bool(rng.random() < 0.5)
    radius = _u(rng, 0.006, min(0.018, a / 2 - 0.004))
    lying = rng.random() < 0.5 and b <= MAX_FOOTPRINT
    size = (c, b, a) if lying else (b, a, c)
    return "rounded_box", {"size": size, "radius": radius, "vertical_only": vertical}, None


def _can(rng):
    d, h = _u(rng, 0.04, 0.09), _u(rng, 0.04, 0.22)
    return "revolve", {"profile": [(0, 0), (d / 2, 0), (d / 2, h), (0, h)]}, _pose(rng, 0.4)


def _cup(rng):
    r0, r1, h = _u(rng, 0.02, 0.045), _u(rng, 0.025, 0.05), _u(rng, 0.05, 0.14)
    return "revolve", {"profile": [(0, 0), (r0, 0), (r1, h), (0, h)]}, None


def _bottle(rng):
    r, hb = _u(rng, 0.022, 0.042), _u(rng, 0.07, 0.15)
    rn, hs, hn = _u(rng, 0.008, 0.016), _u(rng, 0.015, 0.035), _u(rng, 0.02, 0.05)
    profile = [(0, 0), (r, 0), (r, hb), (rn, hb + hs), (rn, hb + hs + hn), (0, hb + hs + hn)]
    return "revolve", {"profile": profile}, _pose(rng, 0.35)


def _vase(rng):
    r0, h = _u(rng, 0.025, 0.045), _u(rng, 0.08, 0.18)
    waist, r1 = r0 * _u(rng, 0.55, 0.8), r0 * _u(rng, 0.8, 1.15)
    profile = [(0, 0), (r0, 0), (waist, 0.5 * h), (r1, h), (0, h)]
    return "revolve", {"profile": profile}, None


def _capsule(rng):
    r, h = _u(rng, 0.018, 0.035), _u(rng, 0.04, 0.12)
    ang = np.linspace(0.0, np.pi / 2, 7)[1:]
    bottom = [(r * np.sin(t), r - r * np.cos(t)) for t in ang]  # up to (r, r)
    top = [(r * np.cos(t), r + h + r * np.sin(t)) for t in np.r_[0.0, ang[:-1]]]
    profile = [(0.0, 0.0)] + bottom + top + [(0.0, 2 * r + h)]
    rng.random()  # the standing-or-lying draw of the first version, kept so later draws stay the same
    # A capsule always lies: standing on its round end is an unstable equilibrium (its centre of
    # mass lies above the end's centre of curvature); dev_capsule_01 stood and toppled on its own.
    return "revolve", {"profile": [(float(x), float(z)) for x, z in profile]}, _LYING


def _ellipsoid(rng):
    radii = (_u(rng, 0.025, 0.05), _u(rng, 0.022, 0.045), _u(rng, 0.02, 0.045))
    return "ellipsoid", {"radii": radii}, None


def _prism(rng):
    sides = int(rng.choice([3, 5, 6, 8]))
    radius, height = _u(rng, 0.025, 0.05), _u(rng, 0.04, 0.18)
    return "regular_prism", {"sides": sides, "radius": radius, "height": height}, _pose(rng, 0.35)


def _pyramid(rng):
    base = (_u(rng, 0.05, 0.10), _u(rng, 0.05, 0.10))
    top = 0.0 if rng.random() < 0.5 else _u(rng, 0.3, 0.6)
    return "pyramid", {"base": base, "height": _u(rng, 0.05, 0.11), "top": top}, None


def _wedge(rng):
    return "right_prism", {"leg": _u(rng, 0.06, 0.11), "depth": _u(rng, 0.04, 0.09)}, "stable"


def _bracket(rng):
    t, w = _u(rng, 0.025, 0.04), _u(rng, 0.03, 0.06)
    arm, post = _u(rng, 0.06, 0.11), _u(rng, 0.05, 0.10)
    if rng.random() < 0.5:  # an L: a foot and a post at one end
        boxes = [((arm, w, t), (0.0, 0.0, 0.0)), ((t, w, post), (arm / 2 - t / 2, 0.0, t))]
    else:  # a T: a foot and a post in the middle
        boxes = [((arm, w, t), (0.0, 0.0, 0.0)), ((t, w, post), (0.0, 0.0, t))]
    return "box_union", {"boxes": boxes}, None


def _dumbbell(rng):
    r, bar, length = _u(rng, 0.02, 0.032), _u(rng, 0.008, 0.014), _u(rng, 0.04, 0.08)
    end = _u(rng, 0.015, 0.025)
    profile = [(0, 0), (r, 0), (r, end), (bar, end), (bar, end + length), (r, end + length),
               (r, 2 * end + length), (0, 2 * end + length)]
    return "revolve", {"profile": profile}, _LYING


def _bumpy_ball(rng):
    radius = _u(rng, 0.025, 0.04)
    return "bumpy_sphere", {"radius": radius, "bump_radius": _u(rng, 0.004, 0.008),
                            "n_bumps": int(rng.integers(12, 40))}, "stable"


def _studded_brick(rng):
    nx, ny = int(rng.integers(1, 4)), int(rng.integers(1, 3))
    pitch = 0.016
    block = (nx * pitch * 2, ny * pitch * 2, _u(rng, 0.02, 0.09))
    return "studded_brick", {"block": block, "studs": (2 * nx, 2 * ny), "stud_radius": 0.0047,
                             "stud_height": 0.0045}, None


FAMILIES: dict[str, Callable[[np.random.Generator], tuple[str, dict, Any]]] = {
    "box": _box, "rounded_box": _rounded_box, "can": _can, "cup": _cup, "bottle": _bottle,
    "vase": _vase, "capsule": _capsule, "ellipsoid": _ellipsoid, "prism": _prism,
    "pyramid": _pyramid, "wedge": _wedge, "bracket": _bracket, "dumbbell": _dumbbell,
    "bumpy_ball": _bumpy_ball, "studded_brick": _studded_brick,
}
"""Dev family -> sampler returning (builder kind, builder args, ``down``)."""
_REVOLVED = {"can", "cup", "bottle", "vase", "capsule", "dumbbell"}


def _family_key(family: str) -> str:
    return "revolve" if family in _REVOLVED else family


def is_copy(family: str, size: np.ndarray, tolerance: float = COPY_TOLERANCE) -> str | None:
    """The paper object (evaluation or training set) that a draw of ``family`` with bounding box
    ``size`` (3,) m copies (same family, every sorted dimension within ``tolerance``), or None."""
    dims = np.sort(np.asarray(size, dtype=float))
    for name, entry in CATALOG.items():
        if PAPER_FAMILY.get(entry["kind"]) != _family_key(family):
            continue
        ref = np.sort(np.asarray(entry["size"], dtype=float))
        if np.all(np.abs(dims - ref) <= tolerance * ref):
            return name
    return None


def _entry(family: str, kind: str, args: dict, down: Any, rng: np.random.Generator) -> dict | None:
    shape = BUILDERS[kind](**args)
    size = np.asarray(shape.mesh.extents, dtype=float)
    if is_copy(family, size) is not None or not _graspable(size):
        return None
    volume = float(shape.mesh.volume)
    mass = float(np.clip(volume * rng.uniform(*DENSITY_RANGE), *MASS_RANGE))
    out = {"kind": kind, "args": args, "mass": round(mass, 4), "sets": ("dev",),
           "size": tuple(float(s) for s in size), "family": family}
    if down is not None:
        out["down"] = down
    return out


def _graspable(size: np.ndarray) -> bool:
    """Some dimension of the object fits the hand's grasp."""
    return float(min(size)) <= MAX_GRASP_WIDTH


def dev_catalog(seed: int = DEV_SEED, size: int = DEV_SIZE) -> dict[str, dict[str, Any]]:
    """The development catalog: ``size`` entries drawn as the module docstring says, in the
    catalog's record format (kind, args, mass kg, sets, size m, down) plus their ``family``."""
    rng = np.random.default_rng(seed)
    names = list(FAMILIES)
    out: dict[str, dict[str, Any]] = {}
    index = 0
    while len(out) < size:
        family = names[index % len(names)]
        for _ in range(50):  # redraw a rejected draw (copies, ungraspable sizes)
            entry = _entry(family, *FAMILIES[family](rng), rng=rng)
            if entry is not None:
                out[f"dev_{family}_{index // len(names):02d}"] = entry
                break
        index += 1
    return out


__all__ = ["COPY_TOLERANCE", "DEV_SEED", "DEV_SIZE", "FAMILIES", "dev_catalog", "is_copy"]
