"""The decision log: ``DIR/decisions.jsonl``, one JSON object per line with an ``event`` field.

Events written by the pipeline (docs/robot.md): ``start``, ``observation``, ``segmentation``,
``object_model``, ``plan``, ``sim_validation``, ``command`` (one per tick sent), ``executed``,
``abort``. Every line is flushed and fsync'ed as it is written, so the log is complete up to the
moment of a crash or a fault. Arrays become lists, numpy scalars plain numbers, NaN ``null``.
"""

from __future__ import annotations

import json
import math
import os
import time
from pathlib import Path
from typing import Any

import numpy as np


def jsonable(value: Any) -> Any:
    """``value`` with arrays, numpy scalars, tuples and non-finite floats made JSON-ready."""
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return jsonable(value.tolist())
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, (np.integer, int)):
        return int(value)
    if isinstance(value, (np.floating, float)):
        return float(value) if math.isfinite(value) else None
    return value if value is None or isinstance(value, str) else str(value)


class DecisionLog:
    """Appends events to ``path`` (created with its folder; an existing file is replaced).

    Attributes:
        events: the events written so far (as written), for callers and tests.
    """

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = open(self.path, "w", encoding="utf-8")  # noqa: SIM115 - closed in close()
        self.events: list[dict[str, Any]] = []
        self._t0 = time.monotonic()

    def write(self, event: str, **fields: Any) -> dict[str, Any]:
        """Write one event (``event`` name, ``t`` s since the log opened, then ``fields``)."""
        record = {"event": event, "t": round(time.monotonic() - self._t0, 4), **jsonable(fields)}
        self._file.write(json.dumps(record) + "\n")
        self._file.flush()
        os.fsync(self._file.fileno())
        self.events.append(record)
        return record

    def close(self) -> None:
        """Close the file (idempotent)."""
        if not self._file.closed:
            self._file.close()

    def __enter__(self) -> DecisionLog:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def read_decisions(path: str | os.PathLike[str]) -> list[dict[str, Any]]:
    """Every event of a decision log file, in order."""
    with open(path, encoding="utf-8") as f:
        return [json.loads(line) for line in f if line.strip()]


__all__ = ["DecisionLog", "jsonable", "read_decisions"]
