"""Payload capacity: the heaviest object a grasp holds through a protocol, found in simulation.

The certificate's capacity check runs the executor itself (:mod:`dexgrasp_env.execution`) on the
object model it certifies against, in the ``default`` physics: the hand starts at the plan's
pre-grasp with the model resting at its pose, and the grasp is formed exactly as ``DexGrasp-v0``
forms it (approach, close, squeeze scaled to the finger actuators' range, settle) with the model
at ``formation_mass``. From that formed state (saved once per plan), each tested payload ``m``
(kg) restores the state, sets the model's mass to ``m`` (inertia scaled with it) and runs the
protocol's rest:

- ``lift``: the ``lift`` protocol's lift and hold phases judged by its own success rule
  (:meth:`dexgrasp_env.execution.lift.LiftProtocol.judge`: the object rose with the hand, is off
  the table, and thumb, index and middle still touch it);
- ``six_direction``: formed with gravity and the table off (as that protocol does), then pushes of
  ``m x push_accel`` along +-x, +-y, +-z, each from the formed state, all six held
  (:func:`dexgrasp_env.execution.six_direction.push`).

Capacity is the largest payload of the tested ladder that held, by bisection (a grasp that holds
``m`` is taken to hold every lighter payload of the ladder); 0 when even the lightest fails. A
divergence counts as a failure. Why the whole protocol and not a quasi-static load ramp: MuJoCo's
soft contacts creep under a sustained tangential load, so what fails the lift is often slip
accumulated over its 3 s of lift and hold (docs/certificate.md, "Capacity").
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import mujoco
import numpy as np

from dexgrasp_env.execution.approach import GraspRecord
from dexgrasp_env.execution.bench import floating_object
from dexgrasp_env.execution.config import ExecutionConfig
from dexgrasp_env.execution.divergence import Diverged, clear_warnings
from dexgrasp_env.execution.episode import Episode, snapshot
from dexgrasp_env.execution.formation import form_grasp
from dexgrasp_env.execution.lift import LIFT
from dexgrasp_env.execution.phases import PhaseRunner
from dexgrasp_env.execution.six_direction import DIRECTIONS, push
from dexgrasp_env.hand import DEFAULT_HAND, HandSpec, joint_limits, resolve_hand
from dexgrasp_env.hand.park import park_q
from dexgrasp_env.objects import ObjectAsset
from dexgrasp_env.sim.physics import Physics
from dexgrasp_env.sim.scene import SceneConfig, build_scene

CAPACITY_PROTOCOLS = ("lift", "six_direction")
MEMORY = 16
"""Grasps a :class:`CapacityProbe` remembers (formed state and per-payload outcomes)."""
LOST_SLACK = 0.01
"""m: slack over the lag the ``lift`` success rule allows before a test is abandoned as failed."""


class _Lost(Exception):
    """The lift under test can no longer succeed (raised by the lift monitor)."""
_STATE = mujoco.mjtState.mjSTATE_INTEGRATION


@dataclass(frozen=True)
class Capacity:
    """Result of one capacity search.

    Attributes:
        kg: the largest payload (kg) of the ladder that held; 0 when none did.
        tested: payload (kg) -> held, for every simulation run (in the order run).
    """

    kg: float
    tested: dict[float, bool] = field(default_factory=dict)


def bisect_capacity(levels: Sequence[float], holds: Callable[[float], bool],
                    first: float | None = None) -> Capacity:
    """The largest of ``levels`` (kg, any order) for which ``holds`` is true, assuming that a
    payload that holds implies every lighter one holds; ``first`` (one of ``levels``) is tried
    before the bisection (the payload that matters most to the caller)."""
    ladder = sorted({float(x) for x in levels})
    tested: dict[float, bool] = {}

    def test(i: int) -> bool:
        if ladder[i] not in tested:
            tested[ladder[i]] = bool(holds(ladder[i]))
        return tested[ladder[i]]

    lo, hi = -1, len(ladder)  # invariant: ladder[lo] holds (or lo = -1), ladder[hi] fails
    if first is not None:
        k = ladder.index(float(first))
        lo, hi = (k, hi) if test(k) else (lo, k)
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (mid, hi) if test(mid) else (lo, mid)
    return Capacity(ladder[lo] if lo >= 0 else 0.0, tested)


class CapacityProbe:
    """Simulated payload tests of grasps on one object model at one pose (one compiled scene).

    Args:
        asset: the object model (its collision parts are what the fingers meet).
        object_pose: (7,) position (m) + quaternion (w, x, y, z) of the model, world frame.
        formation_mass: the model's mass (kg) while the grasp is formed.
        execution: the executor's settings (``DexGrasp-v0``'s default).
        hand: the hand (a registered name or a spec). settle_time: seconds the model rests before each grasp (as the env's
            reset lets it).
    """

    def __init__(self, asset: ObjectAsset, object_pose: np.ndarray, *, formation_mass: float = 0.1,
                 execution: ExecutionConfig = ExecutionConfig(), hand: str | HandSpec = DEFAULT_HAND,
                 settle_time: float = 0.5) -> None:
        self.hand = resolve_hand(hand)
        self.model = build_scene(replace(asset, mass=float(formation_mass)), SceneConfig(hand=self.hand))
        self.physics = Physics(self.model, hand=self.hand)
        self.config = LIFT.configure(execution, "default")
        self.pose = np.asarray(object_pose, float)
        body = self.physics.index.object_body
        self._body, self._mass0 = body, float(self.model.body_mass[body])
        self._inertia0 = self.model.body_inertia[body].copy()
        self._memory: dict[bytes, tuple[Any, dict[float, bool]]] = {}
        self._rest = self._settled(settle_time)

    def _settled(self, settle_time: float) -> np.ndarray:
        """The state with the hand parked and the model at rest at its pose."""
        ph = self.physics
        mujoco.mj_resetData(self.model, ph.data)
        ph.set_hand_q(park_q(joint_limits(self.model, self.hand), self.hand))
        ph.set_object_pose(self.pose[:3], self.pose[3:])
        mujoco.mj_step(self.model, ph.data, nstep=max(0, round(settle_time / self.model.opt.timestep)))
        return self._save()

    def _save(self) -> np.ndarray:
        state = np.empty(mujoco.mj_stateSize(self.model, _STATE))
        mujoco.mj_getState(self.model, self.physics.data, state, _STATE)
        return state

    def _load(self, state: np.ndarray, mass: float | None = None) -> None:
        mujoco.mj_setState(self.model, self.physics.data, state, _STATE)
        clear_warnings(self.physics.data)
        scale = 1.0 if mass is None else float(mass) / self._mass0
        self.model.body_mass[self._body] = self._mass0 * scale
        self.model.body_inertia[self._body] = self._inertia0 * scale
        mujoco.mj_forward(self.model, self.physics.data)

    def _runner(self) -> PhaseRunner:
        return PhaseRunner(self.physics, self.config.control_period)

    def lift(self, q: np.ndarray, forces: np.ndarray, pregrasp: np.ndarray,
             levels: Sequence[float], first: float | None = None) -> Capacity:
        """Capacity of the grasp ``q`` (22,) with squeeze ``forces`` (3, 3) N (th, ff, mf, world)
        from ``pregrasp`` (22,) through the ``lift`` protocol, over the payload ladder ``levels``.
        The formed state and every payload's outcome are remembered per grasp (the last
        :data:`MEMORY` grasps), so asking again about a grasp only simulates what is new."""
        key = _key("lift", q, forces, pregrasp)
        formed = self._formed(key, lambda: self._form_lift(q, forces, pregrasp))
        if formed is None:
            return Capacity(0.0, {})
        state, targets, start = formed

        def holds(mass: float) -> bool:
            self._load(state, mass)
            episode = Episode(self.physics, np.asarray(q, float), np.asarray(forces, float),
                              pregrasp, self.config, self._runner(), targets=targets,
                              marks={"start": start})
            try:
                episode.run(LIFT.phases(self.config), self._lost_watch(targets, start))
            except (Diverged, _Lost):
                return False
            return bool(LIFT.judge(self.physics, episode.marks, self.config, {})["is_success"])

        try:
            return bisect_capacity(levels, self._remembered(key, holds), first)
        finally:
            self._load(self._rest)

    def _form_lift(self, q: np.ndarray, forces: np.ndarray, pregrasp: np.ndarray):
        self._load(self._rest)
        start = snapshot(self.physics)
        try:
            targets = form_grasp(self.physics, q, forces, self.config, self._runner(), GraspRecord(),
                                 pregrasp)
        except Diverged:
            return None
        return self._save(), targets, start

    def _formed(self, key: bytes, form: Callable[[], Any]) -> Any:
        if key not in self._memory:
            if len(self._memory) >= MEMORY:
                self._memory.pop(next(iter(self._memory)))
            self._memory[key] = (form(), {})
        return self._memory[key][0]

    def _remembered(self, key: bytes, holds: Callable[[float], bool]) -> Callable[[float], bool]:
        results = self._memory[key][1]

        def cached(mass: float) -> bool:
            if mass not in results:
                results[mass] = holds(mass)
            return results[mass]

        return cached

    def _lost_watch(self, targets: np.ndarray, start: Any) -> Callable[[], None]:
        """A lift monitor that raises :class:`_Lost` once the lift cannot succeed any more: no
        grasping finger touches the object, or the object lags the wrist by more than the
        success rule allows at the end (an object does not climb back up in the hand);
        ``start`` is the snapshot before the grasp was formed."""
        ph, cfg = self.physics, self.config
        wrist0 = float(ph.hand_q()[2])
        final_rise = float(LIFT.lift_target(ph, targets, cfg)[2]) - float(targets[2])
        allowed = (1.0 - cfg.lift_ratio) * final_rise + LOST_SLACK
        z0 = float(start.object_pos[2])

        def watch() -> None:
            lag = (float(ph.hand_q()[2]) - wrist0) - (float(ph.object_pose()[0][2]) - z0)
            touching = ph.finger_object_contacts()
            if lag > allowed or not any(touching[f] for f in self.hand.grasp_fingers):
                raise _Lost

        return watch

    def six_direction(self, q: np.ndarray, forces: np.ndarray, pregrasp: np.ndarray,
                      levels: Sequence[float], first: float | None = None) -> Capacity:
        """Capacity of the grasp through the ``six_direction`` pushes (gravity and table off
        during the whole test; pushes of ``m x push_accel`` N), over ``levels``."""
        self._load(self._rest)
        cfg = self.config
        key = _key("six_direction", q, forces, pregrasp)
        with floating_object(self.physics, None, table=False):
            reference = self.physics.object_pose()

            def form() -> np.ndarray | None:
                try:
                    form_grasp(self.physics, q, forces, cfg, self._runner(), GraspRecord(), pregrasp)
                except Diverged:
                    return None
                return self._save()

            formed = self._formed(key, form)
            if formed is None:
                return Capacity(0.0, {})

            def holds(mass: float) -> bool:
                for name, direction in DIRECTIONS.items():
                    self._load(formed, mass)
                    force = mass * cfg.push_accel * np.asarray(direction, float)
                    try:
                        if not push(self.physics, self._runner(), cfg, name, force, reference)["success"]:
                            return False
                    except Diverged:
                        return False
                return True

            try:
                return bisect_capacity(levels, self._remembered(key, holds), first)
            finally:
                self._load(self._rest)


def _key(protocol: str, *arrays: np.ndarray) -> bytes:
    """The memory key of one grasp (its exact numbers) under one protocol."""
    return protocol.encode() + b"".join(np.ascontiguousarray(a, float).tobytes() for a in arrays)


__all__ = ["CAPACITY_PROTOCOLS", "Capacity", "CapacityProbe", "bisect_capacity"]
