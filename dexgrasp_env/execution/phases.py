"""The executor's clock: runs the segments of a schedule in MuJoCo, in chunks of one control
period.

The controller touches Python only once per ``control_period`` (20 ms = 10 steps by default):
it writes the segment's next target into ``data.ctrl`` and advances MuJoCo with one
``mj_step(model, data, nstep)`` call, so per-step Python overhead is avoided. After every such
call MuJoCo's divergence warnings are read (:mod:`dexgrasp_env.execution.divergence`); one that
fired raises :class:`~dexgrasp_env.execution.divergence.Diverged`, which ``execute_plan`` turns
into ``info["diverged"] = True``. Every segment run is appended to :attr:`PhaseRunner.schedule`.
"""

from __future__ import annotations

from collections.abc import Callable

import mujoco

from dexgrasp_env.execution.divergence import Diverged, fired_warnings
from dexgrasp_env.execution.schedule import N_STAGES, Segment, stage_targets
from dexgrasp_env.sim.physics import Physics

FrameCallback = Callable[[Physics, str], None]
Monitor = Callable[[], None]


class PhaseRunner:
    """Steps a :class:`Physics` through the segments of a schedule and records the sim time
    spent in each phase (``phase_times``, s), the steps taken and the segments run."""

    def __init__(self, physics: Physics, control_period: float,
                 callback: FrameCallback | None = None, callback_every: int = 10) -> None:
        self.physics = physics
        dt = physics.model.opt.timestep
        self.chunk = max(1, round(control_period / dt))
        self.period = self.chunk * dt
        """The control period actually used (s): a whole number of physics steps."""
        self.callback = callback
        self.callback_every = max(1, int(callback_every))
        self.steps = 0
        self.phase_times: dict[str, float] = {}
        self.schedule: list[Segment] = []

    def run(self, segment: Segment, monitor: Monitor | None = None) -> None:
        """Run ``segment`` (:mod:`~dexgrasp_env.execution.schedule`): a ``min_jerk`` ramp sets
        each tick's target for one control period; a ``hold`` keeps the current targets; the
        ``stages`` of DexGraspBench are each set at once and held ``duration / 10`` s.
        ``monitor`` is called after every control period (it may raise to end the episode)."""
        self.schedule.append(segment)
        if segment.shape == "min_jerk":
            for target in segment.ticks(self.period):
                self.physics.set_hand_ctrl(target)
                self._advance(segment.phase, self.chunk)
                if monitor is not None:
                    monitor()
        elif segment.shape == "hold":
            self._hold(segment.phase, segment.duration, monitor)
        else:
            for target in stage_targets(segment.start, segment.end, N_STAGES):
                self.physics.set_hand_ctrl(target)
                self._hold(segment.phase, segment.duration / N_STAGES, monitor)

    def hold(self, name: str, duration: float, monitor: Monitor | None = None) -> None:
        """Keep the current targets for ``duration`` s, as the segment ``hold`` of phase
        ``name``."""
        targets = self.physics.hand_ctrl()
        self.run(Segment(name, targets, targets, duration, "hold"), monitor)

    def _hold(self, name: str, duration: float, monitor: Monitor | None) -> None:
        """``duration`` s of steps at the current targets (one mj_step call when unobserved)."""
        n_steps = max(1, round(duration / self.physics.model.opt.timestep))
        stride = n_steps if (self.callback is None and monitor is None) else self.chunk
        done = 0
        while done < n_steps:
            step = min(stride, n_steps - done)
            self._advance(name, step)
            done += step
            if monitor is not None:
                monitor()

    def _advance(self, name: str, n: int) -> None:
        model, data = self.physics.model, self.physics.data
        before = self.steps
        mujoco.mj_step(model, data, nstep=n)
        self.steps += n
        self.phase_times[name] = self.phase_times.get(name, 0.0) + n * model.opt.timestep
        fired = fired_warnings(data)
        if fired:
            raise Diverged(name, fired, self.steps)
        if self.callback is not None and before // self.callback_every != self.steps // self.callback_every:
            self.callback(self.physics, name)


__all__ = ["FrameCallback", "Monitor", "PhaseRunner"]
