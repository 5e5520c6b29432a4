"""``execute_plan``: run one planned grasp through a named evaluation protocol."""

from __future__ import annotations

import time

import numpy as np

from dexgrasp_env.errors import InvalidArgumentError, unknown_name
from dexgrasp_env.execution.config import ExecutionConfig
from dexgrasp_env.execution.approach import GraspRecord, form_grasp
from dexgrasp_env.execution.lift import run_lift
from dexgrasp_env.execution.phases import FrameCallback, PhaseRunner
from dexgrasp_env.execution.six_direction import run_six_direction
from dexgrasp_env.sim.physics import Physics, validate_q

PROTOCOLS = ("lift", "six_direction")


def _validate_forces(contact_forces: np.ndarray) -> np.ndarray:
    forces = np.asarray(contact_forces, dtype=float)
    if forces.shape != (3, 3):
        raise InvalidArgumentError(f"contact_forces must have shape (3, 3) (thumb, index, "
                                   f"middle x world xyz, N), got shape {forces.shape}")
    if not np.all(np.isfinite(forces)):
        raise InvalidArgumentError(f"contact_forces must be finite, got {forces.tolist()}")
    return forces


def execute_plan(physics: Physics, q: np.ndarray, contact_forces: np.ndarray, *,
                 protocol: str = "lift", config: ExecutionConfig = ExecutionConfig(),
                 frame_callback: FrameCallback | None = None, callback_every: int = 10) -> dict:
    """Execute a planned grasp from the current object pose and report every outcome term.

    Args:
        physics: the scene (object already placed, e.g. at rest on the table).
        q: (22,) planned hand configuration (m, rad); targets outside the joint limits are
            clipped and their names reported in ``info["clipped_joints"]``.
        contact_forces: (3, 3) forces (N, world) the hand applies to the object at (thumb,
            index, middle); all zeros = default squeeze (each pad towards the pads' centroid
            with ``config.default_force``).
        protocol: ``"lift"`` (the paper's) or ``"six_direction"`` (DexGraspBench's).
        frame_callback: called as ``frame_callback(physics, phase)`` about every
            ``callback_every`` sim steps (e.g. to record video frames).

    Returns:
        info dict: is_success, lift_height (object rise, m), object_displacement (m; lift: slip
        of the object relative to the wrist during lift+hold; six_direction: the largest push
        displacement), finger_contact {th, ff, mf}, max_penetration (m, hand-object, from the
        close phase on), planned_penetration (m, hand teleported to q), approach_collision,
        clipped_joints, squeeze_forces (3, 3), sim_steps, phase_times {phase: s}, wall_time (s),
        protocol, and for six_direction: directions {"+x": {displacement, rotation, success}..}.

    Raises:
        InvalidArgumentError: q is not a finite (22,) array or contact_forces not finite (3, 3).
        UnknownNameError: protocol is not one of :data:`PROTOCOLS`.
        SimulationError: the simulation diverged.
    """
    if protocol not in PROTOCOLS:
        raise unknown_name("protocol", protocol, PROTOCOLS)
    q, forces = validate_q(q), _validate_forces(contact_forces)
    wall = time.perf_counter()
    runner = PhaseRunner(physics, config.control_period, frame_callback, callback_every)
    record = GraspRecord()
    object_start = physics.object_pose()[0]
    targets = form_grasp(physics, q, forces, config, runner, record)
    if protocol == "lift":
        info = run_lift(physics, targets, config, runner, object_start)
    else:
        info = run_six_direction(physics, config, runner)
        if record.planned_penetration > config.max_pregrasp_penetration:
            info["is_success"] = False
    info.update(max_penetration=record.max_penetration,
                planned_penetration=record.planned_penetration,
                approach_collision=record.approach_collision,
                clipped_joints=record.clipped_joints, squeeze_forces=record.squeeze_forces,
                sim_steps=runner.steps, phase_times=dict(runner.phase_times),
                wall_time=time.perf_counter() - wall, protocol=protocol)
    return info


__all__ = ["PROTOCOLS", "execute_plan"]
