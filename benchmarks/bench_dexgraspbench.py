"""Our mirrors of DexGraspBench's tests against its own evaluator's verdicts, record by record.

    dexgrasp-dataset export-dexgraspbench DATA EXPORT
    # DexGraspBench (its own venv, docs/certificate.md): python src/main.py hand=allegro
    #   task=eval setting=fc exp_name=NAME grasp_dir=EXPORT ... -> output/NAME_allegro/evaluation
    python benchmarks/bench_dexgraspbench.py DATA --fc FC_EVAL_DIR [--tabletop TT_EVAL_DIR]

Replays every record of ``DATA`` with ``dexgrasp_dataset.run.validate`` under
``physics="dexgraspbench"`` (``six_direction`` against ``--fc``, ``tabletop`` against
``--tabletop``), each as the export writes it (``replay="exported"``), and compares the verdicts
with the ``succ_flag`` of each grasp's result file in the evaluator's ``evaluation`` folder
(``<object>/<object>-<pose:02d>-<row:05d>.npy``, one pickled dict per grasp). Prints the pass
rates, the agreement and every disagreement with the evaluator's displacement. Reads the result
files only; nothing of DexGraspBench is imported.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import numpy as np

from dexgrasp_dataset.run.validate import validate


def their_verdicts(eval_dir: Path) -> dict[tuple[str, int, int], tuple[bool, float, float]]:
    """``(object, pose, row) -> (succ_flag, delta_pos m, delta_angle deg)`` of an evaluation folder."""
    out = {}
    for path in sorted(Path(eval_dir).glob("*/*.npy")):
        result = np.load(path, allow_pickle=True).item()
        name, pose, row = path.stem.rsplit("-", 2)
        out[(name, int(pose), int(row))] = (bool(result["succ_flag"]), float(result["delta_pos"]),
                                            float(result["delta_angle"]))
    if not out:
        raise SystemExit(f"{eval_dir}: no <object>/<object>-<pose>-<row>.npy result files")
    return out


def compare(data: Path, eval_dir: Path, protocol: str, workers: int) -> None:
    theirs = their_verdicts(eval_dir)
    with tempfile.TemporaryDirectory() as tmp:
        rows = validate(data, Path(tmp) / "v.parquet", protocol=protocol, physics="dexgraspbench",
                        replay="exported", workers=workers, progress=False).to_pylist()
    ours = {(r["object"], r["rest_pose_index"], r["row"]): bool(r["is_success"]) for r in rows}
    missing = sorted(set(theirs) - set(ours))
    if missing:
        raise SystemExit(f"{len(missing)} evaluated grasps are not records of {data}: {missing[:3]}")
    keys = sorted(theirs)
    agree = [k for k in keys if ours[k] == theirs[k][0]]
    print(f"{protocol}: DexGraspBench passed {sum(theirs[k][0] for k in keys)}/{len(keys)}, "
          f"ours {sum(ours[k] for k in keys)}/{len(keys)}; agree on {len(agree)}/{len(keys)} "
          f"({100.0 * len(agree) / len(keys):.1f}%)")
    for k in keys:
        if ours[k] != theirs[k][0]:
            ok, moved, turned = theirs[k]
            print(f"  {k[0]}-{k[1]:02d}-{k[2]:05d}: DexGraspBench {'pass' if ok else 'fail'} "
                  f"({1000 * moved:.1f} mm, {turned:.1f} deg), ours {'pass' if ours[k] else 'fail'}")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("data", type=Path, help="the dataset the export was written from")
    p.add_argument("--fc", type=Path, help="DexGraspBench's evaluation folder, setting=fc")
    p.add_argument("--tabletop", type=Path, help="its evaluation folder, setting=tabletop")
    p.add_argument("--workers", type=int, default=2)
    args = p.parse_args()
    if not (args.fc or args.tabletop):
        p.error("give --fc and/or --tabletop")
    for protocol, folder in (("six_direction", args.fc), ("tabletop", args.tabletop)):
        if folder:
            compare(args.data, folder, protocol, args.workers)


if __name__ == "__main__":
    main()
