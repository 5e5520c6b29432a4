"""Compose the simulated world: arena (table, floor, lights, cameras) + hand + object.

Why ``mujoco.MjSpec`` rather than dm_control's PyMJCF: the scene is three parts with globally
unique names (the hand's joint, body, site and actuator names are the design's public names and
must stay exactly as in the hand MJCF), so PyMJCF's automatic namespacing (``hand/ffj0``) would
have to be undone everywhere; MjSpec edits the compiled-model source directly, adds meshes from
memory (trimesh arrays, no temporary files) and is what the object catalog already uses.
dm_control remains the better tool for its interactive viewer and for composing many prop copies
with namespaces (e.g. a clutter scene); neither is needed here.

The hand's ``MjSpec`` is the root of the scene (a copy, so names are unchanged by construction);
the arena and the object are added to its world body, then a physics preset sets options and
contacts. The model names its hand in the custom text :data:`~dexgrasp_env.sim.index.HAND_TAG`, so
that :class:`~dexgrasp_env.sim.physics.Physics` finds the hand's :class:`HandSpec` from the model.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco

from dexgrasp_env.sim.arena import add_arena
from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.hand import DEFAULT_HAND, HandSpec, resolve_hand
from dexgrasp_env.sim.index import HAND_TAG
from dexgrasp_env.sim.presets import apply_physics_preset
from dexgrasp_env.sim.arena import CAMERA_SIZE

if TYPE_CHECKING:
    from dexgrasp_env.objects import ObjectAsset

OBJECT_NAME = "object"


@dataclass(frozen=True)
class SceneConfig:
    """How to build a scene.

    Attributes:
        hand: a registered hand name (:func:`dexgrasp_env.list_hands`) or a :class:`HandSpec`.
        physics: physics preset, see :data:`dexgrasp_env.sim.presets.PHYSICS_PRESETS`.
        camera_size: (width, height) px of the depth cameras.
        render_size: (width, height) px of human-facing renders.
    """

    hand: str | HandSpec = DEFAULT_HAND
    physics: str = "default"
    camera_size: tuple[int, int] = CAMERA_SIZE
    render_size: tuple[int, int] = (640, 480)

    def __post_init__(self) -> None:
        resolve_hand(self.hand)  # an unknown name fails here, naming the registered hands
        for field_name in ("camera_size", "render_size"):
            size = getattr(self, field_name)
            if len(size) != 2 or min(int(s) for s in size) <= 0:
                raise InvalidArgumentError(f"{field_name} must be (width, height) > 0, got {size}")


def build_scene_spec(asset: ObjectAsset, config: SceneConfig = SceneConfig()) -> mujoco.MjSpec:
    """The scene as an editable ``MjSpec`` (see :func:`build_scene`)."""
    from dexgrasp_env.objects.mjcf import add_object

    hand = resolve_hand(config.hand)
    spec = hand.mjspec()
    spec.add_text(name=HAND_TAG, data=hand.name)
    spec.modelname = f"dexgrasp_{asset.name}"
    offscreen = (max(config.camera_size[0], config.render_size[0]),
                 max(config.camera_size[1], config.render_size[1]))
    add_arena(spec, offscreen)
    add_object(spec, asset, name=OBJECT_NAME)
    _hide_object_collision(spec)
    apply_physics_preset(spec, config.physics, hand)
    return spec


def _hide_object_collision(spec: mujoco.MjSpec) -> None:
    """Zero alpha on the object's collision geoms: renders (which must show group 3 for the
    hand) then show only its visual mesh, without z-fighting; contacts are unaffected."""
    prefix = f"{OBJECT_NAME}_col"
    for geom in spec.geoms:
        if geom.name.startswith(prefix):
            geom.rgba = [geom.rgba[0], geom.rgba[1], geom.rgba[2], 0.0]


def build_scene(asset: ObjectAsset, config: SceneConfig = SceneConfig()) -> mujoco.MjModel:
    """Compile table + hand + ``asset`` (free body ``object``) into a model.

    The object starts at the model's default pose; place it with
    :meth:`dexgrasp_env.sim.physics.Physics.set_object_pose`.
    """
    return build_scene_spec(asset, config).compile()


__all__ = ["OBJECT_NAME", "SceneConfig", "build_scene", "build_scene_spec"]
