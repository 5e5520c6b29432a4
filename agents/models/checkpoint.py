"""CVAE checkpoints: one ``torch.save`` dict of plain values and tensors, read back with
``torch.load(weights_only=True)`` (no pickled code runs on load).

Keys: ``format`` ('dexgrasp-cvae'), ``format_version``, ``config`` (CVAEConfig.to_dict()),
``model`` (state dict), ``epoch`` (last finished epoch, 0-based), ``data_fingerprint``,
``metrics`` (the last epoch's row of the training log), ``history`` (all rows), ``train``
(training arguments), ``split`` (train and test (object, rest pose) keys), and, unless stripped
for shipping, ``optimizer`` (Adam state, for resuming).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import torch

from dexgrasp_agents.models.config import CVAEConfig
from dexgrasp_agents.models.cvae import FingertipCVAE
from dexgrasp_env.errors import AssetError, DexGraspError

FORMAT = "dexgrasp-cvae"
FORMAT_VERSION = 1
DEFAULT_CHECKPOINT = Path(__file__).parent / "checkpoints" / "cvae_default.pt"


class CheckpointMismatchError(DexGraspError, ValueError):
    """A checkpoint's format, config or data does not match what the caller expects."""


def save_checkpoint(path: str | Path, payload: dict[str, Any]) -> Path:
    """Write atomically (temporary file + ``os.replace``): a killed writer leaves the old file."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    torch.save({"format": FORMAT, "format_version": FORMAT_VERSION, **payload}, tmp)
    os.replace(tmp, path)
    return path


def read_checkpoint(path: str | Path) -> dict[str, Any]:
    """The checkpoint dict, loaded with ``weights_only=True``; checks the format tag/version."""
    path = Path(path)
    if not path.is_file():
        raise AssetError(f"CVAE checkpoint {str(path)!r} does not exist; expected a file written "
                         "by 'dexgrasp-train cvae' (default: the shipped cvae_default.pt)")
    ckpt = torch.load(path, map_location="cpu", weights_only=True)
    got = (ckpt.get("format"), ckpt.get("format_version")) if isinstance(ckpt, dict) else None
    if got != (FORMAT, FORMAT_VERSION):
        raise CheckpointMismatchError(
            f"{path} has format {got!r}; expected ({FORMAT!r}, {FORMAT_VERSION}) "
            "(a dexgrasp CVAE checkpoint of this version)")
    return ckpt


def check_config(ckpt: dict[str, Any], expected: CVAEConfig, where: str) -> CVAEConfig:
    """The checkpoint's config; CheckpointMismatchError listing every differing field."""
    stored = CVAEConfig.from_dict(ckpt["config"])
    diff = stored.differences(expected)
    if diff:
        raise CheckpointMismatchError(f"{where}: checkpoint config differs from the requested "
                                      f"one (checkpoint != requested): {'; '.join(diff)}")
    return stored


def export_checkpoint(src: str | Path, dst: str | Path) -> Path:
    """Copy a training checkpoint without its optimizer state (for shipping; resuming from the
    copy is not possible)."""
    ckpt = read_checkpoint(src)
    payload = {k: v for k, v in ckpt.items() if k not in ("format", "format_version", "optimizer")}
    return save_checkpoint(dst, payload)


def load_cvae(path: str | Path | None = None, *, config: CVAEConfig | None = None,
              device: str | torch.device = "cpu") -> FingertipCVAE:
    """The trained CVAE in eval mode (the shipped checkpoint when ``path`` is None).

    ``config``: if given, the checkpoint's config must equal it (else CheckpointMismatchError
    naming each differing field). The model's ``checkpoint_info`` holds epoch, metrics, split
    and data fingerprint.
    """
    path = DEFAULT_CHECKPOINT if path is None else Path(path)
    ckpt = read_checkpoint(path)
    cfg = check_config(ckpt, config, str(path)) if config else CVAEConfig.from_dict(ckpt["config"])
    model = FingertipCVAE(cfg)
    try:
        missing, unexpected = model.load_state_dict(ckpt["model"], strict=False)
    except RuntimeError as e:  # shape mismatches
        raise CheckpointMismatchError(f"{path}: weights do not fit its CVAEConfig {cfg}: "
                                      f"{str(e).splitlines()[-1].strip()}") from None
    if missing or unexpected:
        raise CheckpointMismatchError(f"{path}: weights do not fit its CVAEConfig {cfg}: missing "
                                      f"{sorted(missing)}, unexpected {sorted(unexpected)}")
    model.checkpoint_info = {k: ckpt.get(k) for k in ("epoch", "metrics", "split",
                                                      "data_fingerprint", "train")}
    return model.to(device).eval()


__all__ = ["DEFAULT_CHECKPOINT", "FORMAT", "FORMAT_VERSION", "CheckpointMismatchError",
           "check_config", "export_checkpoint", "load_cvae", "read_checkpoint", "save_checkpoint"]
