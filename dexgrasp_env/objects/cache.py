"""On-disk cache for slow, deterministic results (convex decompositions, rest poses).

Entries are keyed by a SHA-256 of the input content and the parameters, stored under
``cache_dir`` (argument) or ``$DEXGRASP_CACHE_DIR`` or ``~/.cache/dexgrasp``, and written
atomically (temporary file + ``os.replace``) so concurrent workers never read half a file.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np


def cache_root(cache_dir: str | os.PathLike[str] | None = None) -> Path:
    """The cache folder: ``cache_dir``, else ``$DEXGRASP_CACHE_DIR``, else ``~/.cache/dexgrasp``."""
    if cache_dir is not None:
        return Path(cache_dir)
    env = os.environ.get("DEXGRASP_CACHE_DIR")
    return Path(env) if env else Path.home() / ".cache" / "dexgrasp"


def content_key(*items: Any) -> str:
    """Hex SHA-256 over arrays (their dtype, shape and bytes) and JSON-able parameters."""
    digest = hashlib.sha256()
    for item in items:
        if isinstance(item, np.ndarray):
            arr = np.ascontiguousarray(item)
            digest.update(f"{arr.dtype}{arr.shape}".encode())
            digest.update(arr.tobytes())
        else:
            digest.update(json.dumps(item, sort_keys=True, default=str).encode())
    return digest.hexdigest()


def atomic_write(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file in the same folder and os.replace."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def save_arrays(path: Path, arrays: dict[str, np.ndarray]) -> None:
    """Store named arrays as one .npz file, atomically."""
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    atomic_write(path, buffer.getvalue())


def load_arrays(path: Path) -> dict[str, np.ndarray] | None:
    """The arrays stored at ``path``, None when absent or unreadable (a broken entry is a miss)."""
    try:
        with np.load(path) as data:
            return {key: data[key] for key in data.files}
    except (OSError, ValueError, EOFError):
        return None
