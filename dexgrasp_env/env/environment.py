"""The Gymnasium environment ``DexGrasp-v0``: observe an object on the table, execute one grasp plan."""

from __future__ import annotations

import time
from typing import Any, ClassVar

import gymnasium as gym
import mujoco
import numpy as np

from dexgrasp_env.env.assets import load_env_asset
from dexgrasp_env.env.config import EnvConfig
from dexgrasp_env.env.episode import deterministic_info, park_q, reward_terms, settle
from dexgrasp_env.env.placement import DEFAULT_XY_RANGE, DEFAULT_YAW_RANGE
from dexgrasp_env.env.reset_options import RESET_OPTIONS, check_options, placement_for
from dexgrasp_env.env.resting import check_settled
from dexgrasp_env.sim.render import FrameRenderer
from dexgrasp_env.env.observation import observe, reset_info
from dexgrasp_env.env.spaces import action_space, observation_space, parse_action
from dexgrasp_env.errors import InvalidArgumentError, unknown_name
from dexgrasp_env.execution import ExecutionConfig, Schedule, Segment, execute_plan
from dexgrasp_env.hand import DEFAULT_HAND, HandSpec, joint_limits, resolve_hand
from dexgrasp_env.sim.perception import DepthCameraRig
from dexgrasp_env.sim.physics import Physics
from dexgrasp_env.sim.arena import CAMERA_SIZE


class DexGraspEnv(gym.Env):
    """One grasp trial per episode: the paper's evaluation (Sec. 4, supplement "Scene observation").

    **Episode.** ``reset`` builds (or reuses) the scene of table + hand (``hand=``, default
    ``"allegro"``; ``dexgrasp_env.list_hands()``) + object, places the object in its base orientation (the catalog evaluation pose ``eval_quat``, or with
    ``options={"rest_pose": k}`` pose k of :func:`dexgrasp_env.objects.rest_poses`, the list the
    dataset uses, cached per object; the evaluation pose is index
    :func:`~dexgrasp_env.objects.eval_rest_index`), turned by a seeded yaw ``U(-30, 30) deg``
    about world z and shifted by ``U(-2, 2) cm`` in x and y (the paper's trials re-placed the
    object by hand); ``options={"object_pose": (7,)}`` instead places it exactly at that pose
    (COM position m, quaternion w, x, y, z; world), with no yaw or offset, and refuses
    (``InvalidArgumentError`` naming it) a pose the object does not stay at while settling
    (below the table top or in the air: :mod:`dexgrasp_env.env.resting`). It then lets the
    object settle for ``settle_time`` (0.5 s) with the hand parked 0.6 m above the table, open,
    and observes.
    ``step(action)`` executes the whole plan with :func:`dexgrasp_env.execution.execute_plan`
    under ``protocol`` and ends the episode: ``terminated=True``, ``truncated=False``.

    **Observation** (``Dict``, float32):

    ============== ========== ===================================================================
    key            shape      meaning
    ============== ========== ===================================================================
    point_cloud    (N, 3)     object points, world frame (m), clipped to x, y in [-1, 1],
                              z in [-0.1, 1]; fused from the 4 depth cameras (``"cameras"``)
                              or sampled on the mesh (``"surface"``); + N(0, point_noise^2)
    hand_q         (nq,)      hand joint vector (m, rad), the hand's ``q`` layout (22 for the
                              Allegro and the LEAP hand), joint limits
    ============== ========== ===================================================================

    **Action** (``Dict``, float32; e.g. ``GraspPlan.action()``):

    ============== ========== ===================================================================
    key            shape      meaning
    ============== ========== ===================================================================
    q              (nq,)      planned hand configuration (m, rad); the Box is the joint limits,
                              but values outside are accepted, clipped by execution and reported
                              in ``info["clipped_joints"]``
    contact_forces (3, 3)     planned forces on the object (N, world), rows thumb, index, middle;
                              components clipped to [-50, 50] (``info["forces_clipped"]``)
    pregrasp_q     (nq,)      optional: where the hand starts (m, rad; the plan's certified
                              pre-grasp, ``GraspPlan.pregrasp``); the Box is the joint limits,
                              values outside are clipped. Left out: the default pre-grasp (wrist
                              backed off 0.1 m along the palm normal, fingers open);
                              ``info["pregrasp_source"]`` says which ("plan" or "default")
    ============== ========== ===================================================================

    A NaN/inf entry, a wrong shape or a missing ``q`` / ``contact_forces`` raises
    ``InvalidArgumentError``. ``protocol`` is a registered protocol
    (:func:`dexgrasp_env.list_protocols`: ``"lift"``, ``"six_direction"``, ``"tabletop"`` and any
    registered at run time; docs/protocols.md). An episode in which MuJoCo raised a divergence
    warning ends early with ``info["diverged"] = True``, ``is_success = False`` and the names in
    ``info["warnings"]``.

    **Reward**: ``info["reward_terms"] = {"success": 1.0 if info["is_success"] else 0.0}``; the
    reward is the sum of the terms. **Info** after ``step``: every deterministic term
    ``execute_plan`` returns (``is_success``, ``lift_height``, ``finger_contact``,
    ``max_penetration``, ``approach_collision``, ``clipped_joints``, ``sim_steps``,
    ``phase_times`` ...), ``reward_terms``, ``forces_clipped``, ``object``, ``rest_pose``,
    ``initial_object_pose`` (7,). Wall-clock time is kept out of ``info`` (so that a seed and an
    action determine it) and stored in ``env.last_wall_time`` (s); the hand-target schedule the
    step ran (its phases with their targets, :class:`dexgrasp_env.execution.Schedule`) is
    ``env.last_schedule``. After ``reset`` the info has
    ``object``, ``rest_pose``, ``yaw`` (rad), ``offset`` (2,) m and ``object_pose`` (7,) (settled).

    ``render()`` (``render_mode="rgb_array"``) returns the ``overview`` camera (H, W, 3) uint8;
    with ``record_video=True`` the frames of the last executed episode are kept in ``frames``
    and :meth:`save_video` writes them. ``model``, ``data`` and ``physics`` expose the simulation.

    Version history: v0 (2026-12) initial version; v0 (2026-12, issue 8) adds the optional
    ``pregrasp_q`` action key, the ``tabletop`` protocol, the ``object_pose`` reset option,
    ``info["diverged"]`` / ``info["warnings"]`` / ``info["pregrasp_source"]``, rest poses from
    ``rest_poses`` (seeded by the object's name: indices differ from the earlier seed-0 list),
    and ``six_direction`` following DexGraspBench's fc test (gravity and table off throughout).
    """

    metadata: ClassVar[dict[str, Any]] = {
        "render_modes": ["rgb_array"],
        "render_fps": 30,
    }

    def __init__(
        self,
        object_name: str = "sugar_box",
        protocol: str = "lift",
        render_mode: str | None = None,
        *,
        hand: str | HandSpec = DEFAULT_HAND,
        physics: str = "default",
        n_points: int = 1024,
        point_cloud_mode: str = "cameras",
        point_noise: float = 0.0,
        object_path: str | None = None,
        object_mass: float | None = None,
        record_video: bool = False,
        camera_size: tuple[int, int] = CAMERA_SIZE,
        render_size: tuple[int, int] = (640, 480),
        yaw_range: float = DEFAULT_YAW_RANGE,
        xy_range: float = DEFAULT_XY_RANGE,
        settle_time: float = 0.5,
        execution_config: ExecutionConfig | None = None,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise unknown_name(
                "render mode", render_mode, self.metadata["render_modes"]
            )
        self.config = EnvConfig(
            protocol=protocol,
            hand=hand,
            physics=physics,
            n_points=n_points,
            point_cloud_mode=point_cloud_mode,
            point_noise=point_noise,
            object_path=object_path,
            object_mass=object_mass,
            record_video=bool(record_video),
            camera_size=tuple(camera_size),
            render_size=tuple(render_size),
            yaw_range=yaw_range,
            xy_range=xy_range,
            settle_time=settle_time,
            execution_config=execution_config or ExecutionConfig(),
        )
        self.render_mode = render_mode
        self._rest_cache: dict[str, list[np.ndarray]] = {}
        self._rig: DepthCameraRig | None = None
        self._frames: FrameRenderer | None = None
        self.frames: list[np.ndarray] = []
        self.last_wall_time = float("nan")
        self.last_schedule: Schedule | None = None
        self._ready = False
        self._load(object_name)

    # --- scene ------------------------------------------------------------------------------
    def _load(self, object_name: str) -> None:
        """Load the object, compile the scene, and rebuild spaces, cameras and renderer."""
        from dexgrasp_env.sim.scene import SceneConfig, build_scene

        cfg = self.config
        self.asset = load_env_asset(object_name, cfg.object_path, cfg.object_mass)
        config = SceneConfig(
            hand=cfg.hand,
            physics=cfg.physics,
            camera_size=cfg.camera_size,
            render_size=cfg.render_size,
        )
        self.close()
        self.model = build_scene(self.asset, config)
        self.data = mujoco.MjData(self.model)
        self.hand = resolve_hand(cfg.hand)
        self.physics = Physics(self.model, self.data, self.hand)
        limits = joint_limits(self.model, self.hand)
        self._park = park_q(limits, self.hand)
        self.observation_space = observation_space(int(cfg.n_points), limits)
        self.action_space = action_space(limits)
        self._hand_limits = limits
        if cfg.point_cloud_mode == "cameras":
            self._rig = DepthCameraRig(
                self.model, width=cfg.camera_size[0], height=cfg.camera_size[1]
            )
        self.object_name = self.asset.name

    # --- gymnasium API ----------------------------------------------------------------------
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """Place and settle the object, park the hand, observe. See the class docstring."""
        super().reset(seed=seed)
        options = check_options(options)
        name = options.get("object_name")
        if name is not None and name != self.object_name:
            self._load(name)
        self._placement = placement_for(self.asset, options, self._rest_cache, self.np_random,
                                        self.config.yaw_range, self.config.xy_range)
        mujoco.mj_resetData(self.model, self.data)
        self._ready = False
        settle(self.physics, self._park, self._placement, self.config.settle_time)
        if options.get("object_pose") is not None:
            check_settled((self._placement.position, self._placement.quat),
                          self.physics.object_pose(), self.config.settle_time)
        self._ready = True
        return self._observe(), reset_info(self.object_name, self._placement, self.physics)

    def step(
        self, action: dict[str, np.ndarray]
    ) -> tuple[dict[str, np.ndarray], float, bool, bool, dict[str, Any]]:
        """Execute the whole plan; the episode ends (``terminated=True``)."""
        if not self._ready:
            raise InvalidArgumentError(
                "call reset() before step() (once per episode: step() ends it)"
            )
        q, forces, forces_clipped, pregrasp = parse_action(action, self.hand.nq)
        initial_pose = np.concatenate(self.physics.object_pose())
        self.frames = []
        callback = self._record_frame if self.config.record_video else None
        start = time.perf_counter()
        segments: list[Segment] = []
        raw = execute_plan(self.physics, q, forces, protocol=self.config.protocol,
                           config=self.config.execution_config, frame_callback=callback,
                           callback_every=self._callback_every(), pregrasp=pregrasp,
                           schedule=segments)
        self.last_wall_time = time.perf_counter() - start
        self.last_schedule = Schedule(tuple(segments))
        self._ready = False
        terms = reward_terms(raw)
        info = deterministic_info(raw)
        info.update(
            reward_terms=terms,
            forces_clipped=forces_clipped,
            object=self.object_name,
            rest_pose=self._placement.rest_pose,
            initial_object_pose=initial_pose,
        )
        return self._observe(terminal=True), float(sum(terms.values())), True, False, info

    def render(self) -> np.ndarray | None:
        """(H, W, 3) uint8 RGB frame of the ``overview`` camera (``render_mode="rgb_array"``)."""
        if self.render_mode is None:
            gym.logger.warn(
                "render() called with render_mode=None; pass render_mode='rgb_array'"
            )
            return None
        return self._frame_renderer().render(self.data)

    def render_object_view(self) -> np.ndarray:
        """(H, W, 3) uint8 frame of a camera aimed at the object's current position (e.g. lifted)."""
        return self._frame_renderer().render(
            self.data, lookat=self.physics.object_pose()[0]
        )

    def save_video(self, path: str, fps: float | None = None) -> str:
        """Write the last episode's frames (``record_video=True``) to ``path`` (mp4, else gif)."""
        from dexgrasp_env.sim.recording import write_video

        return str(write_video(self.frames, path, fps or self.metadata["render_fps"]))

    def close(self) -> None:
        """Free the renderers (idempotent)."""
        for attr in ("_rig", "_frames"):
            obj = getattr(self, attr, None)
            if obj is not None:
                obj.close()
            setattr(self, attr, None)

    @property
    def protocol(self) -> str:
        """The name of the evaluation protocol of every step (a registered protocol)."""
        return self.config.protocol

    # --- helpers ----------------------------------------------------------------------------
    def _observe(self, terminal: bool = False) -> dict[str, np.ndarray]:
        return observe(self.physics, self.asset, self._rig, self._hand_limits,
                       int(self.config.n_points), self.config.point_noise, self.np_random,
                       terminal)

    def _callback_every(self) -> int:
        return max(
            1, round(1.0 / (self.metadata["render_fps"] * self.model.opt.timestep))
        )

    def _frame_renderer(self) -> FrameRenderer:
        if self._frames is None:  # created on first use: a GL context costs memory
            self._frames = FrameRenderer(self.model, self.config.render_size)
        return self._frames

    def _record_frame(self, physics: Physics, phase: str) -> None:
        self.frames.append(self._frame_renderer().render(physics.data, fast=True))


__all__ = ["RESET_OPTIONS", "DexGraspEnv"]
