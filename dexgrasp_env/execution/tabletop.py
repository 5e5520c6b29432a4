"""DexGraspBench's tabletop test, step by step (its ``tabletop_mocap.py``).

Gravity is off and a constant force ``push_mass x push_accel`` (1 N under ``dexgraspbench``)
pulls the object down onto the table (its top at z = 0) for the whole episode. A pre-grasp
deeper than ``max_pregrasp_penetration`` in the object, the table or the hand itself fails
outright. Otherwise the grasp is formed, then the wrist target rises by ``tabletop_lift``
(0.1 m) in ``stage_time`` (0.4 s, 10 stages of 10 mm,
:func:`~dexgrasp_env.execution.schedule.stage_targets`). Under ``dexgraspbench`` those targets
move the mocap body the hand root is welded to, as DexGraspBench's lift moves its mocap
(:mod:`dexgrasp_env.sim.mocap_root`): the soft weld carries the object up smoothly, where stiff
wrist servos jerked it 10 mm per stage (docs/protocols.md). Success: the object ends within
``max_push_displacement`` and ``max_push_rotation`` of its initial pose raised by
``tabletop_lift``.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import numpy as np

from dexgrasp_env.execution.approach import clip_to_limits
from dexgrasp_env.execution.bench import admit_pregrasp, floating_object, pose_error
from dexgrasp_env.execution.config import ExecutionConfig
from dexgrasp_env.execution.episode import Episode, Phase, Snapshot
from dexgrasp_env.execution.protocol import Protocol
from dexgrasp_env.sim.physics import Physics


@dataclass(frozen=True)
class TabletopProtocol(Protocol):
    """``tabletop`` (module docstring). Notes ``push_mass`` (kg), ``pregrasp_penetration`` (m)
    and ``pregrasp_rejected``."""

    name: str = "tabletop"

    @contextmanager
    def scene(self, episode: Episode) -> Iterator[None]:
        """Gravity off, the table on, the object at ``push_mass``."""
        with floating_object(episode.physics, episode.config.push_mass, table=True) as mass:
            episode.notes["push_mass"] = mass
            yield

    def admit(self, episode: Episode) -> bool:
        """The pre-grasp rejection, the table counted."""
        return admit_pregrasp(episode, with_table=True)

    def begin(self, episode: Episode) -> None:
        """The object's weight: ``push_mass x push_accel`` N along -z, from now on."""
        body = episode.physics.index.object_body
        episode.physics.data.xfrc_applied[body, 2] = (-episode.notes["push_mass"]
                                                      * episode.config.push_accel)

    @staticmethod
    def _raised(episode: Episode, start: np.ndarray) -> np.ndarray:
        lifted = np.array(start, float)
        lifted[2] += episode.config.tabletop_lift
        return clip_to_limits(episode.physics, lifted)[0]

    def phases(self, config: ExecutionConfig) -> tuple[Phase, ...]:
        """``lift``: the wrist target up by ``tabletop_lift`` in 10 stages over ``stage_time``."""
        return (Phase("lift", "stages", "stage_time", self._raised),)

    def judge(self, physics: Physics, marks: Mapping[str, Snapshot], config: ExecutionConfig,
              notes: Mapping[str, Any]) -> dict[str, Any]:
        """Success: the pre-grasp was admitted and the object is within the thresholds of its
        initial pose raised by ``tabletop_lift`` (``object_displacement`` m and ``rotation``
        rad from it; for a rejected pre-grasp, of the untouched object: about
        ``tabletop_lift`` and 0)."""
        start = marks["start"]
        target = start.object_pos + np.array([0.0, 0.0, config.tabletop_lift])
        pos, quat = physics.object_pose()
        moved, turned = pose_error(target, start.object_quat, pos, quat)
        contacts = physics.finger_object_contacts()
        rejected = notes["pregrasp_rejected"]
        success = (not rejected and moved < config.max_push_displacement
                   and turned < config.max_push_rotation)
        return {"is_success": bool(success), "lift_height": float(pos[2] - start.object_pos[2]),
                "push_mass": notes["push_mass"], "object_displacement": moved, "rotation": turned,
                "finger_contact": {f: contacts[f] for f in physics.hand.grasp_fingers},
                "pregrasp_penetration": notes["pregrasp_penetration"],
                "pregrasp_rejected": bool(rejected)}


TABLETOP = TabletopProtocol()
"""The registered ``tabletop`` protocol."""

__all__ = ["TABLETOP", "TabletopProtocol"]
