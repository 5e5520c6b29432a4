"""Timed phases of a scripted execution: smooth actuator-target ramps stepped in chunks.

The controller touches Python only once per ``control_period`` (20 ms = 10 steps by default):
it writes the ramp's next target into ``data.ctrl`` and advances MuJoCo with one
``mj_step(model, data, nstep)`` call, so per-step Python overhead is avoided. After every such
call MuJoCo's divergence warnings are read (:mod:`dexgrasp_env.execution.divergence`); one that
fired raises :class:`~dexgrasp_env.execution.divergence.Diverged`, which ``execute_plan`` turns
into ``info["diverged"] = True``.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import mujoco
import numpy as np

from dexgrasp_env.execution.divergence import Diverged, fired_warnings
from dexgrasp_env.sim.physics import Physics

FrameCallback = Callable[[Physics, str], None]


def min_jerk(s: float) -> float:
    """Minimum-jerk blend 10 s^3 - 15 s^4 + 6 s^5 of a phase fraction ``s`` in [0, 1]."""
    s = min(max(s, 0.0), 1.0)
    return s * s * s * (10.0 + s * (-15.0 + 6.0 * s))


class PhaseRunner:
    """Steps a :class:`Physics` through named phases and records sim time spent in each."""

    def __init__(self, physics: Physics, control_period: float,
                 callback: FrameCallback | None = None, callback_every: int = 10) -> None:
        self.physics = physics
        dt = physics.model.opt.timestep
        self.chunk = max(1, round(control_period / dt))
        self.callback = callback
        self.callback_every = max(1, int(callback_every))
        self.steps = 0
        self.phase_times: dict[str, float] = {}

    def ramp(self, name: str, start: np.ndarray, end: np.ndarray, duration: float,
             monitor: Callable[[], None] | None = None) -> None:
        """Blend the hand targets (22,) from ``start`` to ``end`` over ``duration`` s."""
        n_chunks = max(1, math.ceil(duration / (self.chunk * self.physics.model.opt.timestep)))
        delta = np.asarray(end, float) - np.asarray(start, float)
        for i in range(1, n_chunks + 1):
            self.physics.set_hand_ctrl(start + min_jerk(i / n_chunks) * delta)
            self._advance(name, self.chunk)
            if monitor is not None:
                monitor()

    def stages(self, name: str, start: np.ndarray, end: np.ndarray, duration: float,
               n_stages: int = 10) -> None:
        """DexGraspBench's interpolation: ``n_stages`` equal stages over ``duration`` s, the
        targets (22,) jumping at the start of stage i (1..n) to ``start + i / n (end - start)``
        (piecewise constant, linear in i) and held for the stage."""
        start, end = np.asarray(start, float), np.asarray(end, float)
        steps = max(1, round(duration / n_stages / self.physics.model.opt.timestep))
        for i in range(1, n_stages + 1):
            self.physics.set_hand_ctrl(start + i / n_stages * (end - start))
            self._advance(name, steps)

    def hold(self, name: str, duration: float, monitor: Callable[[], None] | None = None) -> None:
        """Keep the current targets for ``duration`` s (one mj_step call when unobserved)."""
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


__all__ = ["FrameCallback", "PhaseRunner", "min_jerk"]
