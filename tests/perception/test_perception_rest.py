"""A model rests on the table as the object was seen resting: the completion that tips is refused."""

from __future__ import annotations

import numpy as np
import trimesh

from dexgrasp_env.perception import convex_hull_model
from dexgrasp_env.perception import model as perception_model
from dexgrasp_env.perception.complete import underside_completions
from dexgrasp_env.perception.rest import rest_motion


def _pear() -> trimesh.Trimesh:
    """A wide round body under a narrow, leaning neck (a pear), resting on the table z = 0."""
    body = trimesh.creation.icosphere(subdivisions=3, radius=0.035)
    body.apply_translation([0, 0, 0.035])
    neck = trimesh.creation.cylinder(radius=0.012, height=0.05, sections=32)
    neck.apply_translation([0.02, 0, 0.08])  # leaning: the mirrored neck is not under the body
    return trimesh.convex.convex_hull(np.vstack([body.vertices, neck.vertices]))


def _seen(mesh: trimesh.Trimesh, above: float) -> np.ndarray:
    points = trimesh.sample.sample_surface_even(mesh, 4000, seed=0)[0]
    return points[points[:, 2] >= above]


def _hull(points: np.ndarray, rule: str):
    return perception_model._hull_model(points, points, None, "observed", rule)


def test_a_pear_whose_mirrored_underside_tips_gets_a_base_that_rests():
    seen = _seen(_pear(), 0.016)  # the round bottom curves away from the cameras
    candidates = dict(underside_completions(seen))
    assert list(dict(underside_completions(seen))) == ["mirror", "vertical"]  # gap 16 mm: mirror first
    mirrored = _hull(np.vstack([seen, candidates["mirror"]]), "mirror")
    assert not rest_motion(mirrored.asset, mirrored.pose).rests  # the narrow neck below: it tips
    model = convex_hull_model(seen)
    assert model.completion == "vertical"
    assert rest_motion(model.asset, model.pose).rests


def test_a_lying_capsule_keeps_its_round_underside_when_that_rests():
    capsule = trimesh.creation.capsule(height=0.1, radius=0.025)
    capsule.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
    capsule.apply_translation([0, 0, 0.025])
    model = convex_hull_model(_seen(capsule, 0.012))
    assert model.completion == "mirror"
    assert rest_motion(model.asset, model.pose).rests


def test_a_model_released_in_the_air_or_tilted_over_an_edge_does_not_rest():
    box = trimesh.creation.box(extents=(0.05, 0.05, 0.05))
    box.apply_translation([0, 0, 0.025])
    model = convex_hull_model(_seen(box, 0.0))
    assert rest_motion(model.asset, model.pose).rests
    high = model.pose.copy()
    high[2] += 0.05
    assert not rest_motion(model.asset, high).rests  # it drops 5 cm
    tilted = model.pose.copy()
    tilted[2] += 0.012
    tilted[3:] = [np.cos(np.pi / 12), np.sin(np.pi / 12), 0.0, 0.0]  # 30 deg: falls back onto a face
    motion = rest_motion(model.asset, tilted)
    assert not motion.rests and motion.turned > np.deg2rad(20)
