"""The object catalog as data: shape kind, dimensions (m), mass (kg), sets, evaluation pose.

Training objects use the YCB oriented bounding boxes and masses of design/objects.md. Familiar and
novel objects were given realistic household sizes and masses (chosen here; each line says what the
numbers stand for). ``size`` is the expected axis-aligned bounding box (x, y, z) in the build frame,
used by tests to check the builders. ``down``: the object-frame direction that points to the table
in the evaluation pose (default -z, the object stands as built); ``"stable"``: the most stable face
of its convex hull.
"""

from __future__ import annotations

from typing import Any

# Revolve profiles, (r, z) in m (bottom on the axis -> up the outside -> top on the axis).
_MUSTARD_BODY = [(0, 0), (0.92, 0), (1.0, 0.01), (1.0, 0.135), (0.8, 0.152), (0.5, 0.162),
                 (0, 0.162)]  # radius relative to the half-axes
_MUSTARD_CAP = [(0, 0.16), (0.014, 0.16), (0.014, 0.178), (0.006, 0.191), (0, 0.191)]
_SODA = [(0, 0), (0.026, 0), (0.033, 0.008), (0.033, 0.108), (0.027, 0.122), (0, 0.122)]
_CASTLE = [(0, 0), (0.025, 0), (0.025, 0.11), (0.032, 0.11), (0, 0.165)]
_PILL = [(0, 0), (0.020, 0), (0.020, 0.060), (0.0215, 0.060), (0.0215, 0.078), (0, 0.078)]
_CONDIMENT = [(0, 0), (0.0275, 0), (0.0275, 0.14), (0.015, 0.16), (0.016, 0.16), (0.016, 0.18),
              (0.004, 0.19), (0, 0.19)]
_HAIRSPRAY = [(0, 0), (0.0225, 0), (0.0225, 0.17), (0.015, 0.18), (0.0215, 0.18), (0.0215, 0.215),
              (0, 0.215)]
_RAMEN = [(0, 0), (0.032, 0), (0.046, 0.085), (0.0495, 0.085), (0.0495, 0.09), (0, 0.09)]
_PEAR = [(0, 0), (0.015, 0), (0.027, 0.006), (0.033, 0.018), (0.034, 0.030), (0.031, 0.045),
         (0.025, 0.058), (0.021, 0.068), (0.019, 0.080), (0.015, 0.091), (0.008, 0.098), (0, 0.1)]
_ALCOHOL = [(0, 0), (0.033, 0), (0.035, 0.005), (0.035, 0.15), (0.030, 0.172), (0.014, 0.19),
            (0.014, 0.225), (0.015, 0.225), (0.015, 0.245), (0, 0.245)]

_TRAIN, _SEEN, _FAM, _NOVEL = ("training",), ("training", "seen"), ("familiar",), ("novel",)


def _entry(kind: str, mass: float, sets: tuple[str, ...], size=None, down=None, **args) -> dict:
    """One catalog record: builder ``kind`` with ``args``, ``mass`` kg, bounding ``size`` m."""
    if kind in ("box", "rounded_box"):  # these builders take the size itself
        args["size"] = size
    out: dict[str, Any] = dict(kind=kind, args=args, mass=mass, sets=sets, size=tuple(size))
    if down is not None:
        out["down"] = down
    return out


def _can(d: float, h: float) -> list[tuple[float, float]]:
    return [(0, 0), (d / 2, 0), (d / 2, h), (0, h)]


CATALOG: dict[str, dict[str, Any]] = {
    # --- training (YCB sizes and masses) ---
    "cracker_box": _entry("box", 0.411, _TRAIN, size=(0.164, 0.072, 0.214)),
    "sugar_box": _entry("box", 0.514, _SEEN, size=(0.092, 0.045, 0.176)),
    "tomato_soup_can": _entry("revolve", 0.349, _SEEN, (0.0675, 0.0675, 0.102),
                              profile=_can(0.0675, 0.102)),
    "mustard_bottle": _entry("flat_bottle", 0.603, _SEEN, (0.096, 0.058, 0.191), width=0.096,
                             depth=0.058, body=_MUSTARD_BODY, cap=_MUSTARD_CAP),
    # gelatin box lies flat (as the YCB scan's own frame has it)
    "gelatin_box": _entry("box", 0.097, _TRAIN, size=(0.089, 0.073, 0.030)),
    # 10.2 wide, 5.7 deep, 8.4 tall (as the YCB scan stands), vertical edges rounded 12 mm
    "potted_meat_can": _entry("rounded_box", 0.370, _TRAIN, size=(0.102, 0.057, 0.084),
                              radius=0.012),
    # --- familiar ---
    # retail box of a webcam, standing upright
    "webcam_box": _entry("box", 0.22, _FAM, size=(0.095, 0.060, 0.135)),
    # box of 50 disposable masks, lying flat
    "mask_box": _entry("box", 0.20, _FAM, size=(0.190, 0.100, 0.090)),
    # tall crisps can (d 7.5 cm, h 23.5 cm, about 200 g full)
    "chips_can": _entry("revolve", 0.20, _FAM, (0.075, 0.075, 0.235), profile=_can(0.075, 0.235)),
    # 330 ml can with bevelled bottom and top, full
    "soda_can": _entry("revolve", 0.35, _FAM, (0.066, 0.066, 0.122), profile=_SODA),
    # --- novel ---
    # toy regular tetrahedron, edge 10 cm, hollow plastic
    "tetrahedron": _entry("tetrahedron", 0.10, _NOVEL, (0.0866, 0.10, 0.0816), edge=0.10),
    # rigid massage ball: core d 7 cm, 32 bumps d 1.2 cm (spiral-placed: bounding box 7.9 cm);
    # evaluated on its most stable face (resting on three bumps)
    "massage_ball": _entry("bumpy_sphere", 0.10, _NOVEL, (0.0786, 0.0788, 0.0798), down="stable",
                           radius=0.035, bump_radius=0.006, n_bumps=32),
    # toy castle tower: d 5 cm tower 11 cm tall, cone roof d 6.4 cm to 16.5 cm
    "castle": _entry("revolve", 0.15, _NOVEL, (0.064, 0.064, 0.165), profile=_CASTLE),
    # pill bottle: d 4 cm body, d 4.3 cm child-proof cap, 7.8 cm tall
    "pill_bottle": _entry("revolve", 0.06, _NOVEL, (0.043, 0.043, 0.078), profile=_PILL),
    # hard glasses case lying flat, all edges rounded 15 mm
    "glasses_case": _entry("rounded_box", 0.10, _NOVEL, size=(0.160, 0.065, 0.035), radius=0.015,
                           vertical_only=False),
    # squeeze condiment bottle: d 5.5 cm, shoulder, cap and nozzle, 19 cm tall
    "condiment_bottle": _entry("revolve", 0.30, _NOVEL, (0.055, 0.055, 0.19), profile=_CONDIMENT),
    # slender hairspray can: d 4.5 cm, cap d 4.3 cm, 21.5 cm tall
    "hairspray_bottle": _entry("revolve", 0.28, _NOVEL, (0.045, 0.045, 0.215), profile=_HAIRSPRAY),
    # sealed instant-noodle cup with a rim: base d 6.4 cm, top d 9.9 cm, 9 cm tall
    "ramen": _entry("revolve", 0.075, _NOVEL, (0.099, 0.099, 0.09), profile=_RAMEN),
    # slender stack of five 2x2 Duplo-size bricks (3.2 x 3.2 x 9.6 cm), four studs on top
    "lego": _entry("studded_brick", 0.04, _NOVEL, (0.032, 0.032, 0.1005),
                   block=(0.032, 0.032, 0.096), studs=(2, 2), stud_radius=0.0047,
                   stud_height=0.0045),
    # wedge sandwich box: right isosceles triangle, legs 12.5 cm, 6.5 cm thick. Side: lying on its
    # largest rectangular face (the hypotenuse), apex up. Upright: standing on a leg face with the
    # other leg face vertical (as on a shop shelf).
    "sandwich_box_side": _entry("right_prism", 0.15, _NOVEL, (0.125, 0.065, 0.125),
                                down=(1.0, 0.0, 1.0), leg=0.125, depth=0.065),
    "sandwich_box_upright": _entry("right_prism", 0.15, _NOVEL, (0.125, 0.065, 0.125), leg=0.125,
                                   depth=0.065),
    # pear: d 6.8 cm, 10 cm tall, standing on its flat base
    "pear": _entry("revolve", 0.20, _NOVEL, (0.068, 0.068, 0.10), profile=_PEAR),
    # 500 ml glass spirits bottle: d 7 cm, neck d 2.8 cm, cap d 3 cm, 24.5 cm tall, full
    "alcohol_bottle": _entry("revolve", 0.80, _NOVEL, (0.07, 0.07, 0.245), profile=_ALCOHOL),
}

YCB_MASSES: dict[str, float] = {
    "cracker_box": 0.411,
    "sugar_box": 0.514,
    "tomato_soup_can": 0.349,
    "mustard_bottle": 0.603,
    "gelatin_box": 0.097,
    "potted_meat_can": 0.370,
}
"""YCB masses (kg, Calli et al. 2015) used as the default mass of ``ycb:<name>``."""
