"""DexGraspBench's force-closure test (``fc``), step by step (its ``fc_mocap.py``).

Gravity and the table are off for the whole episode, so the object floats at its initial pose.
A pre-grasp deeper than ``max_pregrasp_penetration`` in the object (or the hand in itself) fails
outright. Otherwise the grasp is formed, and for each of -x, +x, -y, +y, -z, +z in turn, from
that same formed state (DexGraspBench resets to the pre-grasp and forms the grasp again; the
simulation is deterministic, so restoring the formed state is the same), a force
``push_mass x push_accel`` (1 N under ``dexgraspbench``) pushes the object for ``push_time`` s,
its pose checked ``push_checks`` times. The first check beyond ``max_push_displacement`` or
``max_push_rotation`` of the *initial* pose (before the grasp was formed) fails the test and
ends it. Success: all six directions held.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from dexgrasp_env.execution.bench import admit_pregrasp, floating_object, pose_error
from dexgrasp_env.execution.config import ExecutionConfig
from dexgrasp_env.execution.episode import Episode, Snapshot
from dexgrasp_env.execution.phases import PhaseRunner
from dexgrasp_env.execution.protocol import Protocol
from dexgrasp_env.sim.physics import Physics

DIRECTIONS = {"-x": (-1, 0, 0), "+x": (1, 0, 0), "-y": (0, -1, 0), "+y": (0, 1, 0),
              "-z": (0, 0, -1), "+z": (0, 0, 1)}
"""Push directions (world) in DexGraspBench's order."""


def push(physics: Physics, runner: PhaseRunner, config: ExecutionConfig, name: str,
         force: np.ndarray, reference: tuple[np.ndarray, np.ndarray]) -> dict:
    """Apply ``force`` (3,) N on the object for ``push_time`` s, checking its pose against
    ``reference`` (pos, quat) ``push_checks`` times; stops at the first failed check."""
    body = physics.index.object_body
    physics.data.xfrc_applied[body, :3] = force
    result = {"displacement": 0.0, "rotation": 0.0, "success": True}
    for _ in range(int(config.push_checks)):
        runner.hold(name, config.push_time / config.push_checks)
        moved, turned = pose_error(*reference, *physics.object_pose())
        result = {"displacement": moved, "rotation": turned,
                  "success": moved < config.max_push_displacement
                  and turned < config.max_push_rotation}
        if not result["success"]:
            break
    physics.data.xfrc_applied[body] = 0.0
    return result


@dataclass(frozen=True)
class SixDirectionProtocol(Protocol):
    """``six_direction`` (module docstring). Notes ``push_mass`` (kg), ``pregrasp_penetration``
    (m), ``pregrasp_rejected`` and ``directions`` {name: {displacement m, rotation rad,
    success}} for the directions run (all six unless one failed)."""

    name: str = "six_direction"

    @contextmanager
    def scene(self, episode: Episode) -> Iterator[None]:
        """Gravity and the table off, the object at ``push_mass``."""
        with floating_object(episode.physics, episode.config.push_mass, table=False) as mass:
            episode.notes["push_mass"] = mass
            yield

    def admit(self, episode: Episode) -> bool:
        """The pre-grasp rejection, the table not counted."""
        return admit_pregrasp(episode, with_table=False)

    def after(self, episode: Episode) -> None:
        """The six pushes, each from the formed state, which is restored at the end."""
        physics, config = episode.physics, episode.config
        m, d = physics.model, physics.data
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        state = np.empty(mujoco.mj_stateSize(m, spec))
        mujoco.mj_getState(m, d, state, spec)
        start = episode.marks["start"]
        results: dict[str, dict] = {}
        for name, direction in DIRECTIONS.items():
            mujoco.mj_setState(m, d, state, spec)
            force = episode.notes["push_mass"] * config.push_accel * np.asarray(direction, float)
            results[name] = push(physics, episode.runner, config, f"push{name}", force,
                                 (start.object_pos, start.object_quat))
            if not results[name]["success"]:
                break
        mujoco.mj_setState(m, d, state, spec)
        mujoco.mj_forward(m, d)
        episode.notes["directions"] = results

    def judge(self, physics: Physics, marks: Mapping[str, Snapshot], config: ExecutionConfig,
              notes: Mapping[str, Any]) -> dict[str, Any]:
        """Success: the pre-grasp was admitted and all six pushes held. ``lift_height`` is 0,
        ``object_displacement`` the largest push displacement (m)."""
        results = notes.get("directions", {})
        rejected = notes["pregrasp_rejected"]
        contacts = physics.finger_object_contacts()
        success = not rejected and len(results) == len(DIRECTIONS) and all(
            r["success"] for r in results.values())
        return {"is_success": bool(success), "lift_height": 0.0, "push_mass": notes["push_mass"],
                "object_displacement": max((r["displacement"] for r in results.values()),
                                           default=0.0),
                "finger_contact": {f: contacts[f] for f in physics.hand.grasp_fingers},
                "directions": dict(results),
                "pregrasp_penetration": notes["pregrasp_penetration"],
                "pregrasp_rejected": bool(rejected)}


SIX_DIRECTION = SixDirectionProtocol()
"""The registered ``six_direction`` protocol."""

__all__ = ["DIRECTIONS", "SIX_DIRECTION", "SixDirectionProtocol", "push"]
