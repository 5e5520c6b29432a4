"""``execute_plan``: run one planned grasp through a registered evaluation protocol."""

from __future__ import annotations

import time

import numpy as np

from dexgrasp_env.errors import InvalidArgumentError
from dexgrasp_env.execution.approach import GraspRecord
from dexgrasp_env.execution.config import ExecutionConfig
from dexgrasp_env.execution.divergence import Diverged, clear_warnings
from dexgrasp_env.execution.episode import Episode
from dexgrasp_env.execution.phases import FrameCallback, PhaseRunner
from dexgrasp_env.execution.registry import get_protocol
from dexgrasp_env.execution.schedule import Segment
from dexgrasp_env.sim.physics import Physics, validate_q
from dexgrasp_env.sim.presets import model_preset


def _validate_forces(contact_forces: np.ndarray) -> np.ndarray:
    forces = np.asarray(contact_forces, dtype=float)
    if forces.shape != (3, 3):
        raise InvalidArgumentError(f"contact_forces must have shape (3, 3) (thumb, index, "
                                   f"middle x world xyz, N), got shape {forces.shape}")
    if not np.all(np.isfinite(forces)):
        raise InvalidArgumentError(f"contact_forces must be finite, got {forces.tolist()}")
    return forces


def _diverged_info(error: Diverged, grasp_fingers: tuple[str, ...]) -> dict:
    """The outcome terms of a diverged episode: a failure, never a measurement."""
    return {"is_success": False, "lift_height": float("nan"),
            "object_displacement": float("nan"),
            "finger_contact": {f: False for f in grasp_fingers},
            "diverged_phase": error.phase}


def execute_plan(physics: Physics, q: np.ndarray, contact_forces: np.ndarray, *,
                 protocol: str = "lift", config: ExecutionConfig = ExecutionConfig(),
                 frame_callback: FrameCallback | None = None, callback_every: int = 10,
                 pregrasp: np.ndarray | None = None,
                 schedule: list[Segment] | None = None) -> dict:
    """Execute a planned grasp from the current object pose and report every outcome term.

    Args:
        physics: the scene (object already placed, e.g. at rest on the table); its physics
            preset (read from the model) fills the ``None`` fields of ``config``
            (:meth:`~dexgrasp_env.execution.protocol.Protocol.configure`: the preset's gains
            and push mass; the grasp style, docs/protocols.md).
        q: (nq,) planned hand configuration of the scene's hand (``physics.hand``; m, rad);
            targets outside the joint limits are
            clipped and their names reported in ``info["clipped_joints"]``.
        contact_forces: (3, 3) forces (N, world) the hand applies to the object at (thumb,
            index, middle); all zeros = default squeeze (each pad towards the pads' centroid
            with ``config.default_force``).
        protocol: a registered protocol name (:func:`~dexgrasp_env.execution.list_protocols`):
            ``"lift"`` (the paper's), ``"six_direction"`` and ``"tabletop"`` (DexGraspBench's
            fc and tabletop tests) are built in.
        frame_callback: called as ``frame_callback(physics, phase)`` about every
            ``callback_every`` sim steps (e.g. to record video frames).
        pregrasp: (nq,) where the hand starts (the plan's pre-grasp); None = the default
            ``pregrasp_configuration(q, config.pregrasp_backoff)``.
        schedule: a list to which every segment run is appended, in order: the hand-target
            schedule the robot pipeline streams (:mod:`~dexgrasp_env.execution.schedule`).

    Returns:
        info dict: the protocol's terms (:meth:`Protocol.judge`: is_success, lift_height
        (object rise, m), object_displacement (m; lift: slip of the object relative to the
        wrist during lift+hold; six_direction: the largest push displacement; tabletop:
        distance to the raised initial pose), finger_contact {th, ff, mf}; lift: wrist_rise;
        six_direction: directions {"-x": {displacement, rotation, success}, ...} (the
        directions run), push_mass, pregrasp_penetration, pregrasp_rejected; tabletop:
        rotation, push_mass, pregrasp_penetration, pregrasp_rejected), then diverged (MuJoCo
        warnings fired: the episode ended early and is_success is False), warnings (their
        names), max_penetration (m, hand-object, from the close phase on),
        planned_penetration (m, hand teleported to q), approach_collision, clipped_joints,
        squeeze_forces (3, 3), pregrasp_source ("plan" or "default"), sim_steps, phase_times
        {phase: s}, wall_time (s), protocol, physics.

    Raises:
        InvalidArgumentError: q or pregrasp is not a finite (nq,) array or contact_forces not
            finite (3, 3).
        UnknownNameError: protocol is not registered (the message lists the registered ones).
    """
    chosen = get_protocol(protocol)
    q, forces = validate_q(q, physics.hand), _validate_forces(contact_forces)
    pregrasp = None if pregrasp is None else validate_q(pregrasp, physics.hand)
    preset = model_preset(physics.model)
    config = chosen.configure(config, preset)
    wall = time.perf_counter()
    runner = PhaseRunner(physics, config.control_period, frame_callback, callback_every)
    episode = Episode(physics, q, forces, pregrasp, config, runner, GraspRecord())
    clear_warnings(physics.data)
    try:
        info = chosen.run(episode)
        info.update(diverged=False, warnings=[])
    except Diverged as error:
        info = _diverged_info(error, physics.hand.grasp_fingers)
        info.update(diverged=True, warnings=list(error.warnings))
    record = episode.record
    info.update(max_penetration=record.max_penetration,
                planned_penetration=record.planned_penetration,
                approach_collision=record.approach_collision,
                clipped_joints=record.clipped_joints, squeeze_forces=record.squeeze_forces,
                pregrasp_source=record.pregrasp_source,
                sim_steps=runner.steps, phase_times=dict(runner.phase_times),
                wall_time=time.perf_counter() - wall, protocol=protocol, physics=preset)
    if schedule is not None:
        schedule.extend(runner.schedule)
    return info


__all__ = ["execute_plan"]
