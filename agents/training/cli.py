"""``dexgrasp-train``: train models on a dataset folder.

    dexgrasp-train cvae --data data/grasps --out runs/cvae --epochs 300
    dexgrasp-train export-cvae runs/cvae/best.pt agents/models/checkpoints/cvae_default.pt
    torchrun --nproc_per_node 2 -m dexgrasp_agents.training.cli cvae --data ... --out ...

Rerunning the same command resumes from RUN/last.pt.
"""

from __future__ import annotations

import argparse
import sys

from dexgrasp_agents.models.config import PRESETS, preset
from dexgrasp_agents.training.config import TrainConfig
from dexgrasp_env.cli import ArgumentParser, add_no_progress, run_command
from dexgrasp_env.errors import EXIT_DONE


def build_parser() -> ArgumentParser:
    """The command-line interface (``--help``; docs/cli.md)."""
    p = ArgumentParser(prog="dexgrasp-train", description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="model", required=True, metavar="COMMAND",
                           help="what to train or export (dexgrasp-train COMMAND --help: its flags)")
    c = sub.add_parser("cvae", help="the PointNet++ fingertip-placement CVAE",
                       description="Train the PointNet++ fingertip-placement CVAE (rerun to resume).")
    d, m = TrainConfig(data="", out=""), preset("small")
    c.add_argument("--data", required=True, help="dataset folder (dexgrasp-dataset generate)")
    c.add_argument("--out", required=True, help="run folder; rerun to resume")
    c.add_argument("--epochs", type=int, default=d.epochs, help="passes over the training shards")
    c.add_argument("--batch-size", type=int, default=d.batch_size,
                   help="global batch (all processes together)")
    c.add_argument("--lr", type=float, default=d.lr,
                   help="Adam learning rate, cosine-decayed per epoch to --lr-final")
    c.add_argument("--lr-final", type=float, default=d.lr_final,
                   help="learning rate of the last epoch (at most --lr)")
    c.add_argument("--latent-dim", type=int, default=None,
                   help=f"size of the latent z; default: the preset's ({m.latent_dim} for small)")
    c.add_argument("--alpha", type=float, default=None,
                   help=f"weight of the KL term; default: the preset's ({m.alpha:g} for small)")
    c.add_argument("--points", type=int, default=None,
                   help="points per input cloud (farthest-point resampled); default: the "
                        f"preset's ({m.num_points} for small)")
    c.add_argument("--preset", default="small", choices=sorted(PRESETS),
                   help="network size (dexgrasp_agents.models.config.PRESETS)")
    c.add_argument("--device", default="auto", choices=("auto", "cpu", "cuda"),
                   help="auto: cuda when available, else cpu")
    c.add_argument("--seed", type=int, default=d.seed,
                   help="seeds init, split, shuffling, augmentation, FPS starts, jitter and eps")
    c.add_argument("--jitter", type=float, default=d.jitter,
                   help="std (m) of Gaussian noise added to training clouds")
    c.add_argument("--test-per-object", type=int, default=d.test_per_object,
                   help="seeded rest poses held out per object (objects with 3 or more) for the test split")
    c.add_argument("--use-camera-clouds", action="store_true",
                   help="draw each row's cloud among its pose's dataset cloud and its stored "
                        "camera clouds (dexgrasp-dataset add-camera-clouds), contacts moved along")
    c.add_argument("--threads", type=int, default=None,
                   help="torch CPU threads per process; default: min(2, CPU count) / processes")
    add_no_progress(c)
    e = sub.add_parser("export-cvae", help="copy a checkpoint without optimizer state (to ship)",
                       description="Copy a checkpoint without its optimizer state (to ship).")
    e.add_argument("src", help="e.g. RUN/best.pt")
    e.add_argument("dst", help="e.g. agents/models/checkpoints/cvae_default.pt")
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit status (docs/cli.md): 0 done, 2 bad input or bad data (a
    flag, the dataset folder, a checkpoint file)."""
    def command() -> int:
        a = build_parser().parse_args(argv)
        return _export(a.src, a.dst) if a.model == "export-cvae" else _train(a)

    return run_command("dexgrasp-train", command)


def _train(a: argparse.Namespace) -> int:
    from dexgrasp_agents.training.loop import train

    overrides = {k: v for k, v in (("latent_dim", a.latent_dim), ("alpha", a.alpha),
                                   ("num_points", a.points)) if v is not None}
    cfg = preset(a.preset, **overrides)
    tc = TrainConfig(data=a.data, out=a.out, epochs=a.epochs, batch_size=a.batch_size,
                     lr=a.lr, lr_final=min(a.lr_final, a.lr), seed=a.seed, jitter=a.jitter,
                     test_per_object=a.test_per_object, camera_clouds=a.use_camera_clouds,
                     device=a.device, threads=a.threads, progress=not a.no_progress)
    row = train(cfg, tc)
    print("final:", {k: (round(v, 5) if isinstance(v, float) else v) for k, v in row.items()})
    print(f"run: {tc.out} (last.pt, best.pt, log.csv, curves.png)")
    return EXIT_DONE


def _export(src: str, dst: str) -> int:
    from dexgrasp_agents.models.checkpoint import export_checkpoint, read_checkpoint

    out = export_checkpoint(src, dst)
    ck = read_checkpoint(out)
    print(f"wrote {out} ({out.stat().st_size / 1e6:.2f} MB, epoch {ck['epoch']})")
    return EXIT_DONE


if __name__ == "__main__":
    sys.exit(main())
