"""Per-trial result files: written atomically as each trial ends, read back to resume a run.

Layout under the run folder: ``trials/<planner>/<object>/<mode>-<index:03d>.json``, each a JSON
object ``{"settings": {...}, "result": TrialResult.to_dict()}``. A file is first written to a
temporary name in the same folder and then renamed (``os.replace``), so a killed run leaves
either a whole file or none. On resume a trial whose file exists with the same result-determining
settings (:data:`RESULT_SETTINGS`) is not run again; a file with other settings is an error (the
folder belongs to another configuration).
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any

from dexgrasp_agents.benchmark.results import TrialResult
from dexgrasp_agents.benchmark.schedule import TrialKey
from dexgrasp_env.errors import InvalidArgumentError

RESULT_SETTINGS = ("protocol", "physics", "seed", "point_cloud", "point_noise", "n_points",
                   "object_mass", "hand")
"""The settings a trial's outcome depends on (besides its key): resumed files must match them."""
RESULT_DEFAULTS = {"object_mass": "assumed", "hand": "allegro"}
"""The value of a setting that files written before it existed were run with."""


def safe(name: str) -> str:
    """A file-name-safe form of a planner label or object name (``module:Factory`` -> ``module_Factory``)."""
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)


def trial_path(root: Path, key: TrialKey) -> Path:
    """Where the trial ``key`` of the run in ``root`` is stored."""
    return root / "trials" / safe(key.planner) / safe(key.object) / key.file_name()


def write_json_atomic(path: Path, doc: Any) -> None:
    """Write ``doc`` as JSON to ``path`` via a temporary file in the same folder and a rename."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as fh:
            json.dump(doc, fh, allow_nan=False)
        os.chmod(tmp, 0o644)  # mkstemp creates 0600; the run folder is meant to be shared
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def save_trial(root: Path, key: TrialKey, result: TrialResult, settings: dict[str, Any]) -> Path:
    """Store one finished trial atomically; returns its path."""
    path = trial_path(root, key)
    write_json_atomic(path, {"settings": result_settings(settings), "result": result.to_dict()})
    return path


def result_settings(settings: dict[str, Any]) -> dict[str, Any]:
    """The entries of ``settings`` named in :data:`RESULT_SETTINGS`."""
    return {k: settings.get(k, RESULT_DEFAULTS.get(k)) for k in RESULT_SETTINGS}


def load_trial(root: Path, key: TrialKey, settings: dict[str, Any]) -> TrialResult | None:
    """The stored result of ``key``, or None when it was not written yet.

    Raises:
        InvalidArgumentError: the file was written under other settings, or is not a trial file.
    """
    path = trial_path(root, key)
    if not path.is_file():
        return None
    try:
        doc = json.loads(path.read_text())
        stored, result = doc["settings"], TrialResult.from_dict(doc["result"])
    except (json.JSONDecodeError, KeyError, TypeError) as err:
        raise InvalidArgumentError(f"{path} is not a benchmark trial file ({err}); delete it "
                                   "to run the trial again") from err
    wanted, stored = result_settings(settings), result_settings(stored)
    if stored != wanted:
        diff = {k: (stored.get(k), wanted[k]) for k in wanted if stored.get(k) != wanted[k]}
        raise InvalidArgumentError(
            f"{path} was written with other settings (stored, requested): {diff}; use another "
            "--out folder or the same settings to resume")
    return result


__all__ = ["RESULT_SETTINGS", "load_trial", "safe", "save_trial", "trial_path", "write_json_atomic"]
