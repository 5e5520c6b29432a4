"""DexGraspBench's tabletop test, step by step (its ``tabletop_mocap.py``).

Gravity is off and a constant force ``push_mass x push_accel`` (1 N under ``dexgraspbench``)
pulls the object down onto the table (its top at z = 0) for the whole episode. A pre-grasp
deeper than ``max_pregrasp_penetration`` in the object, the table or the hand itself fails
outright. Otherwise the grasp is formed (:mod:`dexgrasp_env.execution.bench`), then the wrist
target rises by ``tabletop_lift`` (0.1 m) in ``stage_time`` (0.4 s, 10 stages of 10 mm,
:func:`~dexgrasp_env.execution.bench.bench_stages`). Under ``dexgraspbench`` those targets move
the mocap body the hand root is welded to, as DexGraspBench's lift moves its mocap
(:mod:`dexgrasp_env.sim.mocap_root`): the soft weld carries the object up smoothly, where stiff
wrist servos jerked it 10 mm per stage (docs/protocols.md). Success: the object ends within
``max_push_displacement`` and ``max_push_rotation`` of its initial pose raised by
``tabletop_lift``.
"""

from __future__ import annotations

import numpy as np

from dexgrasp_env.execution.approach import GraspRecord, clip_to_limits, start_configuration
from dexgrasp_env.execution.bench import (
    bench_stages,
    floating_object,
    form_bench_grasp,
    pose_error,
    pregrasp_penetration,
)
from dexgrasp_env.execution.config import ExecutionConfig
from dexgrasp_env.execution.phases import PhaseRunner
from dexgrasp_env.sim.physics import Physics


def run_tabletop(physics: Physics, q: np.ndarray, forces: np.ndarray,
                 pregrasp: np.ndarray | None, config: ExecutionConfig,
                 runner: PhaseRunner, record: GraspRecord, preset: str) -> dict:
    """The whole test from the current object pose (see the module docstring); returns the info
    terms (``object_displacement`` m and ``rotation`` rad against the raised initial pose; for a
    rejected pre-grasp, of the untouched object: about ``tabletop_lift`` and 0)."""
    body = physics.index.object_body
    with floating_object(physics, config.push_mass, table=True) as mass:
        pos0, quat0 = physics.object_pose()
        target_pos = pos0 + np.array([0.0, 0.0, config.tabletop_lift])
        pre = start_configuration(physics, clip_to_limits(physics, q)[0], pregrasp, config,
                                  record)
        depth = pregrasp_penetration(physics, pre, with_table=True)
        rejected = depth > config.max_pregrasp_penetration
        if not rejected:
            physics.data.xfrc_applied[body, 2] = -mass * config.push_accel
            targets = form_bench_grasp(physics, q, forces, config, runner, record, pregrasp,
                                       preset)
            lifted = targets.copy()
            lifted[2] += config.tabletop_lift
            lifted = clip_to_limits(physics, lifted)[0]
            bench_stages(physics, runner, "lift", targets, lifted, config.stage_time)
    moved, turned = pose_error(target_pos, quat0, *physics.object_pose())
    contacts = physics.finger_object_contacts()
    success = (not rejected and moved < config.max_push_displacement
               and turned < config.max_push_rotation)
    rise = float(physics.object_pose()[0][2] - pos0[2])
    return {"is_success": bool(success), "lift_height": rise, "push_mass": mass,
            "object_displacement": moved, "rotation": turned,
            "finger_contact": {f: contacts[f] for f in physics.hand.grasp_fingers},
            "pregrasp_penetration": depth, "pregrasp_rejected": bool(rejected)}


__all__ = ["run_tabletop"]
