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
from dexgrasp_env.cli import run_command
from dexgrasp_env.errors import EXIT_DONE


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="dexgrasp-train", description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="model", required=True)
    c = sub.add_parser("cvae", help="the PointNet++ fingertip-placement CVAE")
    d = TrainConfig(data="", out="")
    c.add_argument("--data", required=True, help="dataset folder (dexgrasp-dataset generate)")
    c.add_argument("--out", required=True, help="run folder; rerun to resume")
    c.add_argument("--epochs", type=int, default=d.epochs)
    c.add_argument("--batch-size", type=int, default=d.batch_size, help="global batch")
    c.add_argument("--lr", type=float, default=d.lr)
    c.add_argument("--lr-final", type=float, default=d.lr_final)
    c.add_argument("--latent-dim", type=int, default=None, help="default: the preset's (4)")
    c.add_argument("--alpha", type=float, default=None, help="KL weight; default 1e-3")
    c.add_argument("--num-points", type=int, default=None, help="default: the preset's (128)")
    c.add_argument("--preset", default="small", choices=sorted(PRESETS))
    c.add_argument("--device", default="auto", choices=("auto", "cpu", "cuda"))
    c.add_argument("--seed", type=int, default=d.seed)
    c.add_argument("--jitter", type=float, default=d.jitter, help="cloud noise std, m")
    c.add_argument("--test-per-object", type=int, default=d.test_per_object)
    c.add_argument("--camera-clouds", action="store_true",
                   help="draw each row's cloud among its pose's dataset cloud and its stored "
                        "camera clouds (dexgrasp-dataset add-camera-clouds), contacts moved along")
    c.add_argument("--threads", type=int, default=None, help="torch threads per process")
    c.add_argument("--no-progress", action="store_true")
    e = sub.add_parser("export-cvae", help="copy a checkpoint without optimizer state (to ship)")
    e.add_argument("src", help="e.g. RUN/best.pt")
    e.add_argument("dst", help="e.g. agents/models/checkpoints/cvae_default.pt")
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit status (docs/cli.md): 0 done, 2 bad input or bad data (a
    flag, the dataset folder, a checkpoint file)."""
    a = _parser().parse_args(argv)
    if a.model == "export-cvae":
        return run_command("dexgrasp-train", lambda: _export(a.src, a.dst))
    return run_command("dexgrasp-train", lambda: _train(a))


def _train(a: argparse.Namespace) -> int:
    from dexgrasp_agents.training.loop import train

    overrides = {k: v for k, v in (("latent_dim", a.latent_dim), ("alpha", a.alpha),
                                   ("num_points", a.num_points)) if v is not None}
    cfg = preset(a.preset, **overrides)
    tc = TrainConfig(data=a.data, out=a.out, epochs=a.epochs, batch_size=a.batch_size,
                     lr=a.lr, lr_final=min(a.lr_final, a.lr), seed=a.seed, jitter=a.jitter,
                     test_per_object=a.test_per_object, camera_clouds=a.camera_clouds,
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
