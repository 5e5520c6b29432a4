"""``TrainConfig``: the training run's arguments (stored in its checkpoints)."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

from dexgrasp_env.errors import InvalidArgumentError

RESULT_FIELDS = ("epochs", "batch_size", "lr", "lr_final", "seed", "jitter", "max_translation",
                 "test_per_object", "min_poses", "camera_clouds")


@dataclass(frozen=True)
class TrainConfig:
    """Arguments of ``dexgrasp-train cvae`` (SI units).

    Attributes:
        data: dataset folder; out: run folder (checkpoints, log, curves).
        epochs: passes over the training shards; batch_size: global batch (all processes).
        lr: Adam learning rate, cosine-decayed per epoch to ``lr_final``.
        seed: seeds init, split, shuffling, augmentation, FPS starts, jitter and eps.
        jitter: std (m) of Gaussian noise added to training clouds.
        max_translation: augmentation shift range (m, +-, in x and y).
        test_per_object, min_poses: the split (see :func:`split_keys`).
        camera_clouds: draw each training row's cloud among its pose's dataset cloud and its
            stored camera clouds (``dexgrasp-dataset add-camera-clouds``), the row's contacts
            moved to the drawn cloud's object pose (``DatasetReader.batches(camera_clouds=True)``);
            the held-out poses are then also scored on their camera clouds (``test_camera_*``).
        device: 'auto' | 'cpu' | 'cuda'; threads: torch CPU threads per process.
        progress: show a tqdm bar.
    """

    data: str
    out: str
    epochs: int = 100
    batch_size: int = 64
    lr: float = 1e-3
    lr_final: float = 1e-4
    seed: int = 0
    jitter: float = 0.002
    max_translation: float = 0.1
    test_per_object: int = 1
    min_poses: int = 3
    camera_clouds: bool = False
    device: str = "auto"
    threads: int | None = None
    progress: bool = True

    def __post_init__(self) -> None:
        if self.epochs < 1 or self.batch_size < 1:
            raise InvalidArgumentError(f"epochs and batch_size must be >= 1, got "
                                       f"{self.epochs}, {self.batch_size}")
        if not (self.lr > 0 and self.lr_final > 0):
            raise InvalidArgumentError(f"lr and lr_final must be > 0, got {self.lr}, {self.lr_final}")
        if self.device not in ("auto", "cpu", "cuda"):
            raise InvalidArgumentError(f"device must be one of auto, cpu, cuda; got {self.device!r}")

    def result_args(self) -> dict[str, Any]:
        """The fields that change the trained weights (checked on resume)."""
        d = asdict(self)
        return {k: d[k] for k in RESULT_FIELDS}

    @classmethod
    def default_of(cls, name: str) -> Any:
        """The default of field ``name``: what a checkpoint written before the field existed
        ran with."""
        return cls.__dataclass_fields__[name].default


__all__ = ["TrainConfig"]
