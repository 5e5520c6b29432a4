"""One execution of a plan: its state, the phases it runs, and what was seen at each phase start.

A :class:`Phase` is data: a name, the shape its targets move in
(:data:`~dexgrasp_env.execution.schedule.SHAPES`), the :class:`ExecutionConfig` field holding its
duration, the rule giving its end targets from the episode at its start, and what is watched
while it runs. :meth:`Episode.run` turns each phase into a
:class:`~dexgrasp_env.execution.schedule.Segment` (start = the targets the last phase ended at)
and runs it, after taking a :class:`Snapshot` under the phase's name. Protocols judge the end
state against those snapshots (:meth:`~dexgrasp_env.execution.protocol.Protocol.judge`); the
robot pipeline takes the same snapshots while it streams, so one rule judges both.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from dexgrasp_env.execution.approach import GraspRecord
from dexgrasp_env.execution.config import ExecutionConfig
from dexgrasp_env.execution.phases import Monitor, PhaseRunner
from dexgrasp_env.execution.schedule import SHAPES, Segment
from dexgrasp_env.errors import unknown_name
from dexgrasp_env.sim.physics import Physics

WATCHES = ("approach", "contact")
"""What a phase may watch: ``approach`` (any hand-scene contact sets
``GraspRecord.approach_collision``), ``contact`` (the deepest hand-object penetration,
``GraspRecord.max_penetration``)."""


@dataclass(frozen=True)
class Snapshot:
    """The state a success rule needs, world frame: object position (3,) m and quaternion (4,)
    (w, x, y, z), hand configuration (22,) (m, rad)."""

    object_pos: np.ndarray
    object_quat: np.ndarray
    hand_q: np.ndarray


def snapshot(physics: Physics) -> Snapshot:
    """The current :class:`Snapshot` of ``physics``."""
    pos, quat = physics.object_pose()
    return Snapshot(pos, quat, physics.hand_q())


EndRule = Callable[["Episode", np.ndarray], np.ndarray]
"""``end(episode, start) -> end``: a phase's end targets (22,) from its start targets (22,)."""


@dataclass(frozen=True)
class Phase:
    """One phase of a protocol (module docstring).

    Attributes:
        name: the phase's name (its segment's, its snapshot's, its key in ``phase_times``).
        shape: one of :data:`~dexgrasp_env.execution.schedule.SHAPES`.
        duration: the :class:`ExecutionConfig` field holding the duration (s).
        end: the end-target rule; None = hold the start targets.
        watch: one of :data:`WATCHES` or None.
    """

    name: str
    shape: str
    duration: str
    end: EndRule | None = None
    watch: str | None = None

    def __post_init__(self) -> None:
        if self.shape not in SHAPES:
            raise unknown_name("phase shape", self.shape, SHAPES)
        if self.watch is not None and self.watch not in WATCHES:
            raise unknown_name("phase watch", self.watch, WATCHES)
        if self.duration not in ExecutionConfig.__dataclass_fields__:
            raise unknown_name("ExecutionConfig duration field", self.duration,
                               ExecutionConfig.__dataclass_fields__)


@dataclass
class Episode:
    """The execution of one plan in one scene.

    Attributes:
        physics: the scene. q: (22,) the planned configuration (m, rad; clipped to the joint
            limits once the grasp is being formed). forces: (3, 3) N planned forces (thumb,
            index, middle x world xyz). pregrasp: (22,) the plan's pre-grasp or None.
        config: the settings with every default resolved (:meth:`Protocol.configure`).
        runner: the clock the segments run on. record: what happened while forming the grasp.
        targets: (22,) the hand targets the last phase ended at (None before the hand is placed).
        marks: a :class:`Snapshot` per phase name, taken at the phase's start (and ``"start"``,
            taken by the protocol before anything moves).
        notes: what a protocol measured besides the snapshots (for its success rule).
    """

    physics: Physics
    q: np.ndarray
    forces: np.ndarray
    pregrasp: np.ndarray | None
    config: ExecutionConfig
    runner: PhaseRunner
    record: GraspRecord = field(default_factory=GraspRecord)
    targets: np.ndarray | None = None
    marks: dict[str, Snapshot] = field(default_factory=dict)
    notes: dict[str, Any] = field(default_factory=dict)

    def mark(self, name: str) -> None:
        """Take the snapshot ``name`` now."""
        self.marks[name] = snapshot(self.physics)

    def run(self, phases: tuple[Phase, ...], monitor: Monitor | None = None) -> np.ndarray:
        """Run ``phases`` in order from :attr:`targets`; ``monitor`` is called after every
        control period of each, after the phase's own watch. Returns the final targets (22,)."""
        for phase in phases:
            self.mark(phase.name)
            start = np.array(self.targets, float)
            end = start if phase.end is None else phase.end(self, start)
            segment = Segment(phase.name, start, end, float(getattr(self.config, phase.duration)),
                              phase.shape)
            self.runner.run(segment, self._monitor(phase.watch, monitor))
            self.targets = segment.end
        return np.array(self.targets, float)

    def watch_approach(self) -> None:
        """Record a hand-scene contact (``approach`` watch)."""
        self.record.approach_collision |= self.physics.hand_touches_scene()

    def watch_contact(self) -> None:
        """Record the deepest hand-object penetration so far (``contact`` watch)."""
        self.record.max_penetration = max(self.record.max_penetration,
                                          self.physics.hand_object_penetration())

    def _monitor(self, watch: str | None, extra: Monitor | None) -> Monitor | None:
        own = {"approach": self.watch_approach, "contact": self.watch_contact}.get(watch or "")
        if own is None or extra is None:
            return own or extra

        def both() -> None:
            own()
            extra()

        return both


__all__ = ["WATCHES", "EndRule", "Episode", "Phase", "Snapshot", "snapshot"]
