"""``execute_plan``: run one planned grasp through a named evaluation protocol."""

from __future__ import annotations

import time

import numpy as np

from dexgrasp_env.errors import InvalidArgumentError, unknown_name
from dexgrasp_env.execution.approach import GraspRecord, form_grasp
from dexgrasp_env.execution.config import ExecutionConfig
from dexgrasp_env.execution.divergence import Diverged, clear_warnings
from dexgrasp_env.execution.lift import run_lift
from dexgrasp_env.execution.phases import FrameCallback, PhaseRunner
from dexgrasp_env.execution.six_direction import run_six_direction
from dexgrasp_env.execution.tabletop import run_tabletop
from dexgrasp_env.sim.physics import Physics, validate_q
from dexgrasp_env.sim.presets import model_preset

PROTOCOLS = ("lift", "six_direction", "tabletop")


def _validate_forces(contact_forces: np.ndarray) -> np.ndarray:
    forces = np.asarray(contact_forces, dtype=float)
    if forces.shape != (3, 3):
        raise InvalidArgumentError(f"contact_forces must have shape (3, 3) (thumb, index, "
                                   f"middle x world xyz, N), got shape {forces.shape}")
    if not np.all(np.isfinite(forces)):
        raise InvalidArgumentError(f"contact_forces must be finite, got {forces.tolist()}")
    return forces


def _run(physics: Physics, protocol: str, q: np.ndarray, forces: np.ndarray,
         pregrasp: np.ndarray | None, config: ExecutionConfig, runner: PhaseRunner,
         record: GraspRecord) -> dict:
    preset = model_preset(physics.model)
    if protocol == "lift":
        object_start = physics.object_pose()[0]
        targets = form_grasp(physics, q, forces, config, runner, record, pregrasp)
        return run_lift(physics, targets, config, runner, object_start)
    run = run_six_direction if protocol == "six_direction" else run_tabletop
    return run(physics, q, forces, pregrasp, config, runner, record, preset)


def _diverged_info(error: Diverged, grasp_fingers: tuple[str, ...]) -> dict:
    """The outcome terms of a diverged episode: a failure, never a measurement."""
    return {"is_success": False, "lift_height": float("nan"),
            "object_displacement": float("nan"),
            "finger_contact": {f: False for f in grasp_fingers},
            "diverged_phase": error.phase}


def execute_plan(physics: Physics, q: np.ndarray, contact_forces: np.ndarray, *,
                 protocol: str = "lift", config: ExecutionConfig = ExecutionConfig(),
                 frame_callback: FrameCallback | None = None, callback_every: int = 10,
                 pregrasp: np.ndarray | None = None) -> dict:
    """Execute a planned grasp from the current object pose and report every outcome term.

    Args:
        physics: the scene (object already placed, e.g. at rest on the table); its physics
            preset (read from the model) fills the ``None`` fields of ``config``
            (:meth:`ExecutionConfig.for_preset`) and, for six_direction and tabletop, decides
            how the grasp is formed (docs/protocols.md).
        q: (nq,) planned hand configuration (the scene's hand, ``physics.hand``) (m, rad); targets outside the joint limits are
            clipped and their names reported in ``info["clipped_joints"]``.
        contact_forces: (3, 3) forces (N, world) the hand applies to the object at (thumb,
            index, middle); all zeros = default squeeze (each pad towards the pads' centroid
            with ``config.default_force``).
        protocol: one of :data:`PROTOCOLS`: ``"lift"`` (the paper's), ``"six_direction"`` and
            ``"tabletop"`` (DexGraspBench's fc and tabletop tests).
        frame_callback: called as ``frame_callback(physics, phase)`` about every
            ``callback_every`` sim steps (e.g. to record video frames).
        pregrasp: (nq,) where the hand starts (the plan's pre-grasp); None = the default
            ``pregrasp_configuration(q, config.pregrasp_backoff)``.

    Returns:
        info dict: is_success, diverged (MuJoCo warnings fired: the episode ended early and
        is_success is False), warnings (their names), lift_height (object rise, m),
        object_displacement (m; lift: slip of the object relative to the wrist during
        lift+hold; six_direction: the largest push displacement; tabletop: distance to the
        raised initial pose), finger_contact {th, ff, mf}, max_penetration (m, hand-object,
        from the close phase on), planned_penetration (m, hand teleported to q),
        approach_collision, clipped_joints, squeeze_forces (3, 3), pregrasp_source ("plan" or
        "default"), sim_steps, phase_times {phase: s}, wall_time (s), protocol, physics; for
        six_direction: directions {"-x": {displacement, rotation, success}, ...} (the
        directions run), push_mass, pregrasp_penetration, pregrasp_rejected; for tabletop:
        rotation, push_mass, pregrasp_penetration, pregrasp_rejected.

    Raises:
        InvalidArgumentError: q or pregrasp is not a finite (nq,) array or contact_forces not
            finite (3, 3).
        UnknownNameError: protocol is not one of :data:`PROTOCOLS`.
    """
    if protocol not in PROTOCOLS:
        raise unknown_name("protocol", protocol, PROTOCOLS)
    q, forces = validate_q(q, physics.hand), _validate_forces(contact_forces)
    pregrasp = None if pregrasp is None else validate_q(pregrasp, physics.hand)
    preset = model_preset(physics.model)
    config = config.for_preset(preset)
    wall = time.perf_counter()
    runner = PhaseRunner(physics, config.control_period, frame_callback, callback_every)
    record = GraspRecord()
    clear_warnings(physics.data)
    try:
        info = _run(physics, protocol, q, forces, pregrasp, config, runner, record)
        info.update(diverged=False, warnings=[])
    except Diverged as error:
        info = _diverged_info(error, physics.hand.grasp_fingers)
        info.update(diverged=True, warnings=list(error.warnings))
    info.update(max_penetration=record.max_penetration,
                planned_penetration=record.planned_penetration,
                approach_collision=record.approach_collision,
                clipped_joints=record.clipped_joints, squeeze_forces=record.squeeze_forces,
                pregrasp_source=record.pregrasp_source,
                sim_steps=runner.steps, phase_times=dict(runner.phase_times),
                wall_time=time.perf_counter() - wall, protocol=protocol, physics=preset)
    return info


__all__ = ["PROTOCOLS", "execute_plan"]
