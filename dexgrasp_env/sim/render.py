"""Human-facing RGB frames of a scene from its ``overview`` camera."""

from __future__ import annotations


import mujoco
import numpy as np

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.sim.perception import open_renderer

OVERVIEW_CAMERA = "overview"
HAND_AND_OBJECT_GROUPS = (0, 1, 2, 3)
"""Geom groups drawn: the table (0), the object's visual mesh (2) and the hand (3)."""


TRACK_DISTANCE, TRACK_AZIMUTH, TRACK_ELEVATION = 0.7, 135.0, -25.0
"""Free tracking camera: distance (m), azimuth and elevation (deg), as the overview camera."""


class FrameRenderer:
    """RGB frames (H, W, 3) uint8 of ``camera``; object collision parts are hidden (visual mesh only).

    Args:
        model: a dexgrasp scene (body ``object``); size: (width, height) px.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        size: tuple[int, int],
        camera: str = OVERVIEW_CAMERA,
    ) -> None:
        if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera) < 0:
            names = [model.camera(i).name for i in range(model.ncam)]
            raise InvalidArgumentError(
                f"unknown camera {camera!r}; valid choices: {', '.join(names)}"
            )
        self.camera = camera
        self._option = mujoco.MjvOption()
        for group in HAND_AND_OBJECT_GROUPS:
            self._option.geomgroup[group] = 1
        body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "object")
        visual = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "object_visual")
        self._hidden = {
            int(g) for g in np.flatnonzero(model.geom_bodyid == body) if g != visual
        }
        if visual < 0:  # no separate visual mesh: draw the collision parts
            self._hidden = set()
        self._renderer: mujoco.Renderer | None = open_renderer(
            model, int(size[0]), int(size[1])
        )

    def render(
        self, data: mujoco.MjData, fast: bool = False, lookat: np.ndarray | None = None
    ) -> np.ndarray:
        """The current frame (H, W, 3) uint8, a new array each call.

        ``lookat`` (3,) m, world: instead of the fixed camera, a free camera 0.7 m away from the
        overview camera's direction, aimed at this point (e.g. the lifted object).

        ``fast`` turns shadows and reflections off (video frames; several times faster on a
        software renderer: docs/benchmark.md, "The report").
        """
        if self._renderer is None:
            raise InvalidArgumentError("the renderer is closed")
        self._renderer.update_scene(
            data, camera=self._camera(lookat), scene_option=self._option
        )
        scene = self._renderer.scene
        for flag in (
            mujoco.mjtRndFlag.mjRND_SHADOW,
            mujoco.mjtRndFlag.mjRND_REFLECTION,
        ):
            scene.flags[flag] = not fast
        for i in range(scene.ngeom):
            geom = scene.geoms[i]
            if geom.objtype == mujoco.mjtObj.mjOBJ_GEOM and geom.objid in self._hidden:
                geom.rgba[3] = 0.0
        return self._renderer.render().copy()

    def _camera(self, lookat: np.ndarray | None) -> str | mujoco.MjvCamera:
        if lookat is None:
            return self.camera
        cam = mujoco.MjvCamera()
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        cam.lookat[:] = lookat
        cam.distance, cam.azimuth, cam.elevation = (
            TRACK_DISTANCE,
            TRACK_AZIMUTH,
            TRACK_ELEVATION,
        )
        return cam

    def close(self) -> None:
        """Free the GL context (idempotent)."""
        renderer, self._renderer = getattr(self, "_renderer", None), None
        if renderer is not None:
            renderer.close()


__all__ = ["OVERVIEW_CAMERA", "FrameRenderer"]
