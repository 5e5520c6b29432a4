"""``dexgrasp-dataset``: generate, inspect and export the grasp dataset.

    dexgrasp-dataset generate --objects training --rest-poses 4 --points 256 --workers 2 \
        --seed 0 --out data/grasps
    dexgrasp-dataset check data/grasps            # broken or missing shards (exit 2)
    dexgrasp-dataset stats data/grasps            # counts + data/grasps/stats.png
    dexgrasp-dataset export-dexgraspbench data/grasps data/dexgraspbench
    dexgrasp-dataset validate data/grasps --protocol lift --out data/grasps-lift.parquet
    dexgrasp-dataset add-camera-clouds data/grasps --camera-clouds 8   # env-style clouds
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.run.pool import BACKENDS
from dexgrasp_env.cli import (ArgumentParser, add_no_progress, hand_choices, object_set_choices,
                              protocol_choices, run_command)
from dexgrasp_env.errors import EXIT_BAD_INPUT, EXIT_DONE


def build_parser() -> ArgumentParser:
    """The command-line interface (``--help``; docs/cli.md)."""
    from dexgrasp_env.sim.presets import PHYSICS_PRESETS

    p = ArgumentParser(prog="dexgrasp-dataset", description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND",
                           help="what to do (dexgrasp-dataset COMMAND --help: its flags)")
    g = sub.add_parser("generate", help="generate (or resume) a dataset folder",
                       description="Generate (or resume) a dataset folder.")
    d = GenerateConfig()
    g.add_argument("--objects", default="sugar_box",
                   help="comma-separated catalog names, ycb:<name>, mesh paths, or object sets "
                        f"({', '.join(object_set_choices())})")
    g.add_argument("--rest-poses", type=int, default=d.rest_poses,
                   help="rest poses per object (the most frequent of the drop simulation)")
    g.add_argument("--points", type=int, default=d.points,
                   help="points per object cloud: Poisson-disk candidate contacts per rest pose "
                        "(before table removal)")
    g.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1),
                   help="worker processes (results do not depend on it)")
    g.add_argument("--seed", type=int, default=d.seed,
                   help="run seed; each task's streams derive from (seed, object, pose)")
    g.add_argument("--out", default="data/grasps", help="dataset folder (created; a rerun resumes)")
    g.add_argument("--max-grasps-per-pose", type=int, default=None,
                   help="cap on records per rest pose (a seeded subsample); default: all")
    g.add_argument("--parts-per-pose", type=int, default=d.parts_per_pose, metavar="P",
                   help="run each rest pose as P tasks merged into its shard, so that every "
                        "worker stays busy to the end (the records depend on P, not on --workers)")
    g.add_argument("--max-ik-attempts", type=_attempts, default=d.max_ik_attempts, metavar="N",
                   help="per-task budget of IK attempts (one assignment from one wrist seed); "
                        "'none': no budget (a task then ends at its cap or its candidates)")
    g.add_argument("--max-payload-kg", type=_payload, default=GenerateConfig.max_payload_kg,
                   metavar="KG", help="records are certified to hold the object's true mass, at "
                                      "most this many kg (x the certificate's margin); 'none': "
                                      "always the true mass")
    g.add_argument("--mu", type=float, default=d.mu,
                   help="friction coefficient of the wrench-closure test and the force QP")
    g.add_argument("--hand", default=d.hand, choices=hand_choices(),
                   help="the hand of the records (the registry's, dexgrasp_env.list_hands(); "
                        "builtin is allegro's former name); its pad band, IK depth and squeeze "
                        "bounds come with it")
    g.add_argument("--no-certify", action="store_true",
                   help="keep every kinematically feasible record (the paper's dataset) instead "
                        "of only those whose grasp certificate holds")
    g.add_argument("--no-certificates", action="store_true",
                   help="with --no-certify: do not compute each record's certificate either "
                        "(kinematic records only, no simulation; certificate columns NaN)")
    g.add_argument("--camera-clouds", type=int, default=0, metavar="K",
                   help="also store K fused 4-camera clouds per rest pose, rendered as "
                        "DexGrasp-v0 observes under seeded yaws and shifts "
                        "(clouds-<object>-<pose>.parquet); 0: none")
    g.add_argument("--backend", choices=BACKENDS, default="process",
                   help="worker pool: process (multiprocessing) or ray")
    g.add_argument("--address", default=None, metavar="HOST:PORT",
                   help="with --backend ray: the Ray cluster's head (as 'ray start --head' "
                        "prints it); default: RAY_ADDRESS, else a local Ray instance")
    add_no_progress(g)
    c = sub.add_parser("add-camera-clouds",
                       help="add K camera clouds per rest pose to an existing dataset folder "
                            "(its grasps are not touched; resumable)",
                       description="Add K camera clouds per rest pose to an existing dataset "
                                   "folder (its grasps are not touched; resumable).")
    c.add_argument("dir", help="dataset folder")
    c.add_argument("--camera-clouds", type=int, required=True, metavar="K",
                   help="camera clouds per rest pose (>= 1)")
    c.add_argument("--workers", type=int, default=1,
                   help="worker processes (results do not depend on it)")
    c.add_argument("--backend", choices=BACKENDS, default="process",
                   help="worker pool: process (multiprocessing) or ray")
    add_no_progress(c)
    s = sub.add_parser("stats", help="print record counts and write a summary PNG",
                       description="Print record counts and write a summary PNG.")
    s.add_argument("dir", help="dataset folder")
    s.add_argument("--png", default=None, help="figure path; default: <dir>/stats.png")
    s.add_argument("--no-render", action="store_true",
                   help="skip the rendered example grasps in the figure")
    u = sub.add_parser("subset", help="write a seeded subset of a dataset's records as a new "
                                      "dataset (data-size ablations, a random split of records)",
                       description="Write a seeded subset of a dataset's records as a new dataset "
                                   "folder (and, with --rest, the other records as another).")
    u.add_argument("dir", help="source dataset folder")
    u.add_argument("out", help="the subset's folder (new)")
    size = u.add_mutually_exclusive_group(required=True)
    size.add_argument("--records", type=int, default=None,
                      help="keep this many records in all, every shard in proportion (one of "
                           "--records / --fraction is required; no default)")
    size.add_argument("--fraction", type=float, default=None,
                      help="keep this fraction (0, 1] of every shard's records (no default: "
                           "one of the two)")
    u.add_argument("--rest", default=None, help="also write the records not kept to this "
                                                "folder; default: they are not written")
    u.add_argument("--seed", type=int, default=0, help="the selection's seed")
    e = sub.add_parser("export-dexgraspbench", help="write DexGraspBench per-grasp .npy files",
                       description="Write DexGraspBench per-grasp .npy files.")
    e.add_argument("dir", help="dataset folder")
    e.add_argument("out", help="folder of the DexGraspBench grasp files")
    e.add_argument("--objects-dir", default=None,
                   help="where the object folders go; default: OUT's sibling <OUT>_objects")
    e.add_argument("--squeeze-force", type=float, default=4.0,
                   help="mean normal force (N) of the squeeze target")
    e.add_argument("--pregrasp", choices=("record", "computed"), default="computed",
                   help="computed: opened only as far as needed for DexGraspBench's motion "
                        "(wrist and fingers together); record: each record's pregrasp_q "
                        "(certified for our two-stage approach) where its straight path is clear")
    k = sub.add_parser("check", help="check every shard against meta/manifest.json (footer, row "
                       "count, content hash), that no shard is missing and every object replays "
                       "as generated; exit 2 if not",
                       description="Check every shard against meta/manifest.json; exit 2 if one "
                                   "is broken or missing.")
    k.add_argument("dir", help="dataset folder")
    v = sub.add_parser("validate", help="replay every record in DexGrasp-v0 at its rest pose",
                       description="Replay every record in DexGrasp-v0 at its rest pose.")
    v.add_argument("dir", help="dataset folder")
    v.add_argument("--protocol", default="lift", choices=protocol_choices(),
                   help="evaluation protocol (docs/protocols.md)")
    v.add_argument("--physics", default=None, choices=PHYSICS_PRESETS,
                   help="physics preset (docs/physics.md); default: the dataset's own "
                        "(meta/info.json)")
    v.add_argument("--replay", choices=("record", "exported"), default=None,
                   help="each record as stored, or as export-dexgraspbench writes it (contact "
                        "pose, computed pre-grasp, 4 N squeeze); default: exported under "
                        "--physics dexgraspbench (comparable with its evaluator), else record")
    v.add_argument("--workers", type=int, default=1,
                   help="worker processes (results do not depend on it)")
    v.add_argument("--out", required=True, help="output Parquet file, one row per record")
    add_no_progress(v)
    return p


def _validate(a: argparse.Namespace) -> int:
    from dexgrasp_dataset.io.models import replay_settings
    from dexgrasp_dataset.run.validate import validate

    t = validate(a.dir, a.out, protocol=a.protocol, physics=a.physics, workers=a.workers,
                 progress=not a.no_progress, replay=a.replay)
    ok = t.column("is_success").to_pylist() if t.num_rows else []
    cert = t.column("certified").to_pylist() if t.num_rows else []
    div = sum(bool(d) for d in t.column("diverged").to_pylist()) if "diverged" in t.column_names else 0
    n_cert = sum(cert)
    physics = a.physics or replay_settings(a.dir)["physics"]
    objects = t.column("object").to_pylist() if t.num_rows else []
    for name in sorted(set(objects)):  # the per-object summary
        rows = [k for k, o in enumerate(objects) if o == name]
        held = [k for k in rows if cert[k]]
        print(f"  {name:<24} {sum(ok[k] for k in rows):>5}/{len(rows):<5} succeeded; certified "
              f"{sum(ok[k] for k in held)}/{len(held)}")
    print(f"{a.protocol} ({physics}): {sum(ok)}/{len(ok)} records succeeded; certified "
          f"{sum(o for o, c in zip(ok, cert) if c)}/{n_cert}; diverged {div}; wrote {a.out}")
    return 0


def _check(a: argparse.Namespace) -> int:
    from dexgrasp_dataset.run.check import check_dataset

    report = check_dataset(a.dir)
    stream = sys.stdout if report.intact else sys.stderr
    for line in report.lines():
        print(line, file=stream)
    return EXIT_DONE if report.intact else EXIT_BAD_INPUT


def _attempts(text: str) -> int | None:
    """``--max-ik-attempts``: an integer >= 1, or ``none``."""
    if text.strip().lower() == "none":
        return None
    if not text.strip().isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"expected an attempt count >= 1 or 'none', got {text!r}")
    return int(text)


def _payload(text: str) -> float | None:
    """``--max-payload-kg``: kg > 0, or ``none``."""
    if text.strip().lower() == "none":
        return None
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not value > 0:
        raise argparse.ArgumentTypeError(f"expected a payload > 0 kg or 'none', got {text!r}")
    return value


def _generate(a: argparse.Namespace) -> int:
    from dexgrasp_dataset.run.generation import generate

    cfg = GenerateConfig(rest_poses=a.rest_poses, points=a.points, seed=a.seed, mu=a.mu, hand=a.hand,
                         max_grasps_per_pose=a.max_grasps_per_pose, certify=not a.no_certify,
                         certificates=not a.no_certificates, max_payload_kg=a.max_payload_kg,
                         max_ik_attempts=a.max_ik_attempts, parts_per_pose=a.parts_per_pose,
                         camera_clouds=a.camera_clouds)
    s = generate(a.objects, a.out, cfg, workers=a.workers, backend=a.backend, address=a.address,
                 progress=not a.no_progress)
    for name, why in sorted(s.repaired.items()):
        print(f"regenerated broken shard {name}: {why}", file=sys.stderr)
    print(f"wrote {len(s.written)} shards ({s.records} grasps), skipped {len(s.skipped)} finished "
          f"shards, in {s.seconds:.1f} s")
    if a.camera_clouds:
        print(f"camera clouds: wrote {len(s.clouds_written)} files, skipped "
              f"{len(s.clouds_skipped)} finished ({a.camera_clouds} per rest pose)")
    print(f"dataset: {Path(a.out).resolve()}  (meta/info.json, shard-*.parquet)")
    if s.written or s.skipped:
        from dexgrasp_dataset.run.coverage import format_coverage, pose_coverage

        print(format_coverage(pose_coverage(a.out)))
    for f in s.failures:
        print(f"FAILED {f['object']} pose {f['pose_index']}: {f['error'].strip().splitlines()[-1]}",
              file=sys.stderr)
    return 1 if s.failures else 0


def _add_clouds(a: argparse.Namespace) -> int:
    from dexgrasp_dataset.run.camera_clouds import add_camera_clouds

    s = add_camera_clouds(a.dir, a.camera_clouds, workers=a.workers, backend=a.backend,
                          progress=not a.no_progress)
    print(f"camera clouds: wrote {len(s.written)} files, skipped {len(s.skipped)} finished "
          f"({a.camera_clouds} per rest pose), in {s.seconds:.1f} s")
    for f in s.failures:
        print(f"FAILED {f['object']} pose {f['pose_index']}: {f['error'].strip().splitlines()[-1]}",
              file=sys.stderr)
    return 1 if s.failures else 0


def _stats(a: argparse.Namespace) -> int:
    from dexgrasp_dataset.run.coverage import format_coverage, pose_coverage
    from dexgrasp_dataset.run.stats import counts, failures_text, format_counts, stats_png

    print(format_counts(counts(a.dir)))
    print(format_coverage(pose_coverage(a.dir)))
    fails = failures_text(a.dir)
    if fails:
        print(fails)
    png = stats_png(a.dir, a.png or Path(a.dir) / "stats.png", render=not a.no_render)
    print(f"figure: {Path(png).resolve()}")
    return 0


def _subset(a: argparse.Namespace) -> int:
    from dexgrasp_dataset.run.subset import subset

    s = subset(a.dir, a.out, records=a.records, fraction=a.fraction, rest=a.rest, seed=a.seed)
    print(f"kept {sum(s.kept.values())} records in {Path(s.out).resolve()}"
          + (f"; the other {sum(s.rest.values())} in {Path(s.rest_out).resolve()}" if s.rest_out else ""))
    return 0


def _export(a: argparse.Namespace) -> int:
    from dexgrasp_dataset.io.export import export_dexgraspbench

    s = export_dexgraspbench(a.dir, a.out, objects_dir=a.objects_dir, squeeze_force=a.squeeze_force,
                             use_record_pregrasp=a.pregrasp == "record")
    print(s.report())
    print(f"wrote {s.files} DexGraspBench grasp files under {Path(a.out).resolve()}")
    return 0


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``dexgrasp-dataset`` console script; returns the exit status
    (docs/cli.md: 0 done, 1 ran and failed (a task failed), 2 bad input or bad data)."""
    commands = {"generate": _generate, "stats": _stats, "export-dexgraspbench": _export,
                "validate": _validate, "add-camera-clouds": _add_clouds, "check": _check,
                "subset": _subset}

    def command() -> int:
        a = build_parser().parse_args(argv)
        return commands[a.command](a)

    return run_command("dexgrasp-dataset", command)


if __name__ == "__main__":
    sys.exit(main())
