"""The training log: a CSV rewritten from the run's history every epoch (so a resumed run never
duplicates rows) and PNG curves of train and test loss (the paper's supplementary figure)."""

from __future__ import annotations

import csv
import os
from pathlib import Path


def write_csv(path: Path, history: list[dict]) -> None:
    if not history:
        return
    tmp = path.with_name(f".{path.name}.tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(history[0]))
        w.writeheader()
        w.writerows(history)
    os.replace(tmp, path)


def write_curves(path: Path, history: list[dict]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ep = [r["epoch"] + 1 for r in history]
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.8))
    ax[0].plot(ep, [r["train_loss"] for r in history], label="train")
    if history and history[0].get("test_loss") not in (None, ""):
        ax[0].plot(ep, [r["test_loss"] for r in history], label="test (held-out rest poses)")
    ax[0].set(xlabel="epoch", ylabel="loss = L1 (m) + alpha KL", yscale="log", title="CVAE loss")
    ax[0].legend()
    ax[1].plot(ep, [100 * r["train_point_error"] for r in history], label="train (sampled z)")
    if history and history[0].get("test_point_error") not in (None, ""):
        ax[1].plot(ep, [100 * r["test_point_error"] for r in history], label="test (z = mu)")
    ax[1].set(xlabel="epoch", ylabel="cm", title="mean contact-point reconstruction error")
    ax[1].legend()
    fig.tight_layout()
    tmp = path.with_name(f".{path.name}.tmp.png")
    fig.savefig(tmp, dpi=100)
    plt.close(fig)
    os.replace(tmp, path)


__all__ = ["write_csv", "write_curves"]
