"""Planners that fail, for the error-handling tests of ``dexgrasp-plan`` (imported by name as
``robot_testplanners:...``)."""

from __future__ import annotations

from dexgrasp_env.errors import InvalidArgumentError


class BadArgument:
    """Raises the planner's own ``InvalidArgumentError`` (e.g. a cloud it cannot use)."""

    name = "bad_argument"

    def plan(self, observation, rng):
        raise InvalidArgumentError("the cloud needs at least 4096 points, got 1200")


class Buggy:
    """A planner with a bug: ``RuntimeError`` from inside ``plan``."""

    name = "buggy"

    def plan(self, observation, rng):
        raise RuntimeError("index out of sync")
