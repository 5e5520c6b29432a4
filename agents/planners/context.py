"""What the CVAE-based planners share: the observed model, its seeder and certifier, and a
single-threaded section.

``PlanningScene.from_observation`` takes the observation's model (``"object_model"``) or
perceives its cloud (:func:`dexgrasp_env.perception.perceive`: segmentation, the model of the chosen source),
the IK seeder on it and the :class:`~dexgrasp_env.certificate.Certifier` on the same model and the
same cloud (its payload: ``observation["object_mass"]`` when the task states one, else unknown:
the certificate then states the capacity it found), once per ``plan`` call. ``single_threaded`` runs the planning with one numba and one
torch thread, so that numba's parallel workers do not slow the torch IK in the same process
(docs/planners.md, "Calibration notes").
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from dexgrasp_agents.planners.bilevel.surface import MeshSurface
from dexgrasp_agents.planners.screening import PlacementScreen, ScreenConfig
from dexgrasp_agents.planners.seeding import GraspSeeder, SeedConfig
from dexgrasp_env.certificate import CertificateConfig, Certifier
from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.grasp.mesh_distance import serial_queries
from dexgrasp_env.hand import DEFAULT_HAND, HandSpec, hand_name, resolve_hand
from dexgrasp_env.perception import ObjectModel, PerceptionConfig, perceive


@contextmanager
def single_threaded() -> Iterator[None]:
    """One numba thread (:func:`~dexgrasp_env.grasp.mesh_distance.serial_queries`), one torch
    intra-op thread and one BLAS thread (threadpoolctl: OpenBLAS threads made one SLSQP solve
    6x slower, design notes section 11) inside the block (restored after)."""
    import torch
    from threadpoolctl import threadpool_limits

    saved = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        with serial_queries(), threadpool_limits(limits=1):
            yield
    finally:
        torch.set_num_threads(saved)


def observed_cloud(observation: Mapping[str, Any]) -> np.ndarray:
    """The finite rows (N, 3) of ``observation["point_cloud"]`` (world, m)."""
    if "point_cloud" not in observation:
        raise InvalidArgumentError(f"observation needs 'point_cloud' (N, 3); got keys {sorted(observation)}")
    cloud = np.asarray(observation["point_cloud"], dtype=float)
    if cloud.ndim != 2 or cloud.shape[1] != 3:
        raise InvalidArgumentError(f"point_cloud must be (N, 3), got shape {cloud.shape}")
    cloud = cloud[np.all(np.isfinite(cloud), axis=1)]
    if len(cloud) < 16:
        raise InvalidArgumentError(f"point_cloud has {len(cloud)} finite points; need >= 16")
    return cloud


def stated_mass(observation: Mapping[str, Any]) -> float | None:
    """``observation["object_mass"]`` (kg): the payload a task states (a scale, a product
    database; ``dexgrasp-bench --object-mass known`` passes the simulator's), or None when absent.

    Raises:
        InvalidArgumentError: a mass that is not one finite number > 0.
    """
    if observation.get("object_mass") is None:
        return None
    value = np.asarray(observation["object_mass"], dtype=float).reshape(-1)
    if value.shape != (1,) or not np.isfinite(value[0]) or value[0] <= 0:
        raise InvalidArgumentError(f"object_mass must be one finite number > 0 (kg), got "
                                   f"{observation['object_mass']!r}")
    return float(value[0])


@dataclass(frozen=True)
class SceneOptions:
    """How a planner models the scene.

    Attributes:
        model_source: ``"convex_hull"`` (the paper) or ``"privileged"`` (needs the observation's
            ``"object"`` name and ``"object_pose"``; studies only).
        table_height: known table height (m) for the segmentation; None fits the plane.
        seeds: the IK seeding parameters (fields left None: the hand's).
        certificate: the certificate's thresholds; None: the hand's
            (:meth:`CertificateConfig.for_hand`).
        hand: the hand, a registered name (``dexgrasp_env.list_hands()``) or a spec; stored as
            given (a name: its registered name).
        screen: the placement screen's thresholds
            (:class:`~dexgrasp_agents.planners.screening.ScreenConfig`) applied to every batch of
            latents sampled on the scene; None: no screen (every placement is solved and refined).
    """

    model_source: str = "convex_hull"
    table_height: float | None = None
    seeds: SeedConfig = field(default_factory=SeedConfig)
    certificate: CertificateConfig | None = None
    hand: str | HandSpec = DEFAULT_HAND
    screen: ScreenConfig | None = field(default_factory=ScreenConfig)

    def __post_init__(self) -> None:
        if not isinstance(self.hand, HandSpec):
            object.__setattr__(self, "hand", hand_name(self.hand))  # unknown: an error naming the hands
        if self.certificate is None:
            object.__setattr__(self, "certificate", CertificateConfig.for_hand(self.hand))

    @property
    def hand_spec(self) -> HandSpec:
        """The :class:`HandSpec` of :attr:`hand`."""
        return resolve_hand(self.hand)

    @property
    def perception(self) -> PerceptionConfig:
        """The perception pipeline's settings these options imply: the model source and the table
        height (None: fitted; an observed cloud without a table is completed down to z = 0,
        ``DexGrasp-v0``'s table top)."""
        return PerceptionConfig(model_source=self.model_source, table_height=self.table_height)


def scene_options(options: SceneOptions | None, defaults: Mapping[str, Any],
                  scene: Mapping[str, Any]) -> SceneOptions:
    """``options``, or ``SceneOptions(**defaults, **scene)`` when None; a planner given both
    ``options`` and scene keywords refuses them (they would be ignored)."""
    if options is None:
        return SceneOptions(**{**defaults, **scene})
    if scene:
        raise InvalidArgumentError(f"give either options or scene keywords, not both: "
                                   f"{sorted(scene)} would be ignored beside options={options!r}")
    return options


def observation_model(observation: Mapping[str, Any], options: SceneOptions,
                      rng: np.random.Generator) -> tuple[ObjectModel, np.ndarray]:
    """The model and the object's observed points (N, 3) m: ``observation["object_model"]``
    when given (an :class:`ObjectModel` with its cloud), else what
    :func:`~dexgrasp_env.perception.perceive` builds from ``observation["point_cloud"]``
    (with the stated ``"object_mass"``, and ``"object"`` / ``"object_pose"`` for the
    privileged source)."""
    given = observation.get("object_model")
    if given is not None:
        if not isinstance(given, ObjectModel) or len(given.cloud) < 16:
            raise InvalidArgumentError(
                "observation['object_model'] must be an ObjectModel built from an observed cloud "
                f"(dexgrasp_env.perception.perceive), got {type(given).__name__}"
                + (f" with {len(given.cloud)} cloud points" if isinstance(given, ObjectModel) else ""))
        return given, given.cloud
    pose = observation.get("object_pose")
    name = observation.get("object")
    seen = perceive(observed_cloud(observation), options.perception, rng,
                    mass=stated_mass(observation), object_name=None if name is None else str(name),
                    object_pose=None if pose is None else np.asarray(pose, float))
    return seen.model, seen.points


@dataclass(frozen=True, eq=False)
class PlanningScene:
    """The observed cloud (segmented), the model, its surface (for projection and refinement),
    its seeder, its certifier and its placement screen (None: unscreened)."""

    cloud: np.ndarray
    model: ObjectModel
    surface: MeshSurface
    seeder: GraspSeeder
    certifier: Certifier
    screen: PlacementScreen | None = None

    @classmethod
    def from_observation(cls, observation: Mapping[str, Any], options: SceneOptions, kinematics,
                         rng: np.random.Generator) -> PlanningScene:
        """The scene of ``observation``: its ``"object_model"`` (an :class:`ObjectModel` a caller
        already perceived, e.g. the robot pipeline, whose simulation gate runs on the same
        model) or else :func:`~dexgrasp_env.perception.perceive` of its ``"point_cloud"``."""
        model, cloud = observation_model(observation, options, rng)
        surface = MeshSurface(model.mesh)
        seeder = GraspSeeder(model, surface, kinematics, options.seeds, hand=options.hand)
        observed = model.cloud if model.source != "privileged" else None
        certifier = Certifier(model.asset, model.pose, options.certificate,
                              mass=model.stated_mass, cloud=observed, hand=options.hand)
        screen = None if options.screen is None else PlacementScreen(certifier, seeder, options.screen)
        return cls(cloud, model, surface, seeder, certifier, screen)

    def pad_signed_distances(self, q: np.ndarray) -> np.ndarray:
        """(3,) signed distances (m) of the pads (thumb, index, middle) of ``q`` (nq,) to the model."""
        import torch

        kin = self.seeder.kin
        pads = kin.fingertips(torch.as_tensor(np.array(q, float)[None]))[0, list(kin.hand.grasp_finger_index)]
        return self.surface.signed_distance(pads.numpy())

    def describe(self) -> dict[str, Any]:
        """JSON-ready facts about the model for a plan's metadata."""
        return {"model_source": self.model.source, "stated_mass": self.model.stated_mass,
                "mass_source": self.model.mass_source,
                "cloud_points": int(len(self.cloud))}


class Models:
    """The CVAE and the hand kinematics of one planner, loaded on first use (kept per instance).

    Args:
        cvae_path: a CVAE checkpoint; None = the shipped one. hand: the hand of the kinematics
            (a registered name or a spec).
    """

    def __init__(self, cvae_path: str | None = None, hand: str | HandSpec = DEFAULT_HAND) -> None:
        self.cvae_path, self.hand = cvae_path, hand
        self._cvae = self._kin = None

    @property
    def cvae(self):
        if self._cvae is None:
            from dexgrasp_agents.models import load_cvae

            self._cvae = load_cvae(self.cvae_path)
        return self._cvae

    @property
    def kinematics(self):
        if self._kin is None:
            import torch

            from dexgrasp_env.kinematics import HandKinematics

            self._kin = HandKinematics(dtype=torch.float64, source=self.hand)
        return self._kin


class StageClock:
    """Seconds per named stage, accumulated (``with clock("ik"): ...``).

    Args:
        timer: the clock the stages and the planners' time budgets read, in seconds: wall time
            (``time.perf_counter``, the default), or e.g. the planning thread's CPU time
            (``time.thread_time``; the planners run single-threaded) for a benchmark on a
            machine shared with other jobs. Each clock keeps its own.
    """

    def __init__(self, timer: Callable[[], float] = time.perf_counter) -> None:
        self._now = timer
        self.start = self._now()
        self.seconds: dict[str, float] = {}

    @contextmanager
    def __call__(self, stage: str) -> Iterator[None]:
        t0 = self._now()
        try:
            yield
        finally:
            self.seconds[stage] = self.seconds.get(stage, 0.0) + self._now() - t0

    def elapsed(self) -> float:
        """Seconds since the clock was made."""
        return self._now() - self.start

    def report(self) -> dict[str, float]:
        """The stages' seconds and ``total``."""
        return {**self.seconds, "total": self.elapsed()}


__all__ = ["Models", "PlanningScene", "StageClock", "SceneOptions", "observed_cloud", "scene_options", "single_threaded", "stated_mass"]
