"""Write rendered frames as a video: MP4 (H.264 via ``imageio-ffmpeg``) or, without it, a GIF."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import imageio.v3 as iio
import numpy as np

from dexgrasp_env.errors import InvalidArgumentError


def _has_ffmpeg() -> bool:
    try:
        import imageio_ffmpeg  # noqa: F401
    except ImportError:
        return False
    return True


def write_video(
    frames: Sequence[np.ndarray], path: str | Path, fps: float = 30.0
) -> Path:
    """Write ``frames`` (each (H, W, 3) uint8 RGB) to ``path``; returns the path written.

    ``.mp4`` needs the ``imageio-ffmpeg`` package; without it (or for a ``.gif`` path) a GIF is
    written next to it with the suffix ``.gif``.

    Raises:
        InvalidArgumentError: no frames, frames of different shapes, or ``fps <= 0``.
    """
    if len(frames) == 0:
        raise InvalidArgumentError(
            "no frames to write (record_video=True and run a step first)"
        )
    if fps <= 0:
        raise InvalidArgumentError(f"fps must be > 0, got {fps}")
    stack = np.stack([np.asarray(f, dtype=np.uint8) for f in frames])
    if stack.ndim != 4 or stack.shape[-1] != 3:
        raise InvalidArgumentError(
            f"frames must be (H, W, 3) RGB, got {stack.shape[1:]}"
        )
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix.lower() == ".mp4" and _has_ffmpeg():
        # H.264 needs even sizes; yuv420p keeps the file playable everywhere.
        h, w = stack.shape[1] // 2 * 2, stack.shape[2] // 2 * 2
        iio.imwrite(
            path,
            stack[:, :h, :w],
            plugin="FFMPEG",
            fps=fps,
            codec="libx264",
            pixelformat="yuv420p",
            macro_block_size=1,
        )
        return path
    path = path.with_suffix(".gif")
    iio.imwrite(path, stack, duration=1000.0 / fps, loop=0)
    return path


__all__ = ["write_video"]
