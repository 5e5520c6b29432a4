"""The ``Protocol`` base class: an evaluation protocol as an object (as dm_control's ``Task``).

A protocol owns the world its episode runs in (:meth:`Protocol.scene`), a check before anything
is simulated (:meth:`~Protocol.admit`), the phases it runs once the grasp is formed
(:meth:`~Protocol.phases`, data: :class:`~dexgrasp_env.execution.episode.Phase`), anything it
does besides phases (:meth:`~Protocol.after`), and the **one** success rule that judges the end
state (:meth:`~Protocol.judge`). :meth:`Protocol.run` is the template every protocol shares::

    with scene:
        snapshot "start"
        if admit: begin, form the grasp (the grasp style's phases), run phases(), after
    return judge(physics, snapshots, config, notes)

The same ``judge`` decides the executor's episode (``DexGrasp-v0``) and the robot pipeline's
simulated stream (:func:`dexgrasp_agents.deploy.stream.stream_judged`), from snapshots taken at
the same phase starts. Protocols are registered by name (:mod:`dexgrasp_env.execution.registry`).
"""

from __future__ import annotations

import abc
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import replace
from typing import Any, ClassVar

from dexgrasp_env.execution.config import PRESET_GRASP_STYLES, ExecutionConfig
from dexgrasp_env.execution.episode import Episode, Phase, Snapshot
from dexgrasp_env.execution.formation import FORMATIONS, form
from dexgrasp_env.sim.physics import Physics


class Protocol(abc.ABC):
    """An evaluation protocol (module docstring). Subclasses are frozen dataclasses with a
    ``name`` field; they implement :meth:`judge` and override the hooks they need.

    Class attributes:
        on_robot: True when the whole episode is a motion a real robot performs in the real
            world (gravity on, the table there, no force applied to the object): only such
            protocols can gate a plan for the robot (``RobotConfig.protocol``).
        default_grasp_style: the grasp style when ``ExecutionConfig.grasp_style`` is None;
            None = the physics preset's (:data:`~dexgrasp_env.execution.config.PRESET_GRASP_STYLES`).
    """

    name: str
    on_robot: ClassVar[bool] = False
    default_grasp_style: ClassVar[str | None] = None

    def configure(self, config: ExecutionConfig, preset: str) -> ExecutionConfig:
        """``config`` with every default resolved for physics preset ``preset``: the preset's
        values for the ``None`` fields (:meth:`ExecutionConfig.for_preset`) and the grasp style
        (the config's, else :attr:`default_grasp_style`, else the preset's).

        Raises:
            UnknownNameError: ``preset`` is not a physics preset.
        """
        config = config.for_preset(preset)
        style = config.grasp_style or self.default_grasp_style or PRESET_GRASP_STYLES[preset]
        return replace(config, grasp_style=style)

    def phases(self, config: ExecutionConfig) -> tuple[Phase, ...]:
        """The phases run after the grasp is formed (none by default)."""
        return ()

    def all_phases(self, config: ExecutionConfig) -> tuple[Phase, ...]:
        """Every phase of an episode under the resolved ``config``: the grasp style's, then
        :meth:`phases` (what :meth:`run` runs when :meth:`admit` lets it)."""
        return FORMATIONS[str(config.grasp_style)] + self.phases(config)

    @contextmanager
    def scene(self, episode: Episode) -> Iterator[None]:
        """The world the episode runs in, restored on exit (as is by default)."""
        yield

    def admit(self, episode: Episode) -> bool:
        """Whether to simulate at all (True by default); a protocol may note why not."""
        return True

    def begin(self, episode: Episode) -> None:
        """Called after :meth:`admit` let the episode run, before the grasp is formed."""

    def after(self, episode: Episode) -> None:
        """Called after :meth:`phases` ran (e.g. pushes that are not hand motions)."""

    @abc.abstractmethod
    def judge(self, physics: Physics, marks: Mapping[str, Snapshot], config: ExecutionConfig,
              notes: Mapping[str, Any]) -> dict[str, Any]:
        """The success rule: the outcome terms of the state ``physics`` is in now.

        Args:
            marks: the snapshots taken at the start (``"start"``) and at each phase's start.
            config: the resolved settings. notes: what :meth:`admit` / :meth:`after` measured.

        Returns:
            at least ``is_success`` (bool), ``lift_height`` (m: the object's rise),
            ``object_displacement`` (m) and ``finger_contact`` ({th, ff, mf}: bool).
        """

    def run(self, episode: Episode) -> dict[str, Any]:
        """Run ``episode`` (the module docstring's template); returns :meth:`judge`'s terms."""
        with self.scene(episode):
            episode.mark("start")
            if self.admit(episode):
                self.begin(episode)
                form(episode)
                episode.run(self.phases(episode.config))
                self.after(episode)
        return self.judge(episode.physics, episode.marks, episode.config, episode.notes)


__all__ = ["Protocol"]
