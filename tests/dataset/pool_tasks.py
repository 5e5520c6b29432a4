"""Module-level tasks for the pool tests (spawned workers import them by name)."""

from __future__ import annotations

import os


def square(x: int) -> int:
    return x * x


def die_on_three(x: int) -> int:
    """Kill the worker process running task 3, as an out-of-memory kill or a segfault would."""
    if x == 3:
        os._exit(1)
    return x


def raise_on_two(x: int) -> int:
    if x == 2:
        raise ValueError("task 2 is bad")
    return x
