"""Diversity (the paper's Fig. 4): distinct successful grasps on the upright sugar box.

Each successful trial's three contacts (thumb, index, middle) are taken in the object frame (the
plan's contacts, or its pad sites by forward kinematics where a plan carries none), through the
object pose the trial started from (``info["initial_object_pose"]``). Two grasps are the same
when every finger's contact lies within :data:`CLUSTER_RADIUS` of the other's: complete-linkage
clustering on the largest per-finger distance, cut at that radius, so every pair inside a
cluster is within it. The number of clusters is the number of distinct grasps; the first trial
of each cluster shows it in the image grid.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from dexgrasp_agents.benchmark.results import BenchmarkResult, TrialResult
from dexgrasp_env.hand import DEFAULT_HAND
from dexgrasp_env.hand.layout import GRASP_FINGERS
from dexgrasp_env.rotations import quat_to_mat

CLUSTER_RADIUS = 0.02
"""m: contacts closer than this (every finger) are the same grasp."""


def object_frame_contacts(t: TrialResult, hand: str = DEFAULT_HAND) -> np.ndarray | None:
    """(3, 3) contacts (m, object frame, rows thumb, index, middle), or None without a pose;
    ``hand``: the run's hand (its pad sites stand in for a plan without contacts)."""
    pose = (t.info or {}).get("initial_object_pose")
    if t.plan is None or pose is None:
        return None
    order = [list(t.plan["fingers"]).index(f) for f in GRASP_FINGERS]
    world = np.array([[np.nan if v is None else v for v in row] for row in t.plan["contacts"]],
                     float)[order]
    if not np.isfinite(world).all():
        world = _pad_sites(np.asarray(t.plan["q"], float), hand)
    pos, rot = np.asarray(pose[:3], float), quat_to_mat(np.asarray(pose[3:], float))
    return (world - pos) @ rot


def _pad_sites(q: np.ndarray, hand: str = DEFAULT_HAND) -> np.ndarray:
    from dexgrasp_dataset.caches import cached_kinematics

    kin = cached_kinematics(hand)
    return kin.fingertips(q[None])[0, list(kin.hand.grasp_finger_index)].detach().numpy().astype(float)


def cluster(contacts: Sequence[np.ndarray], radius: float = CLUSTER_RADIUS) -> np.ndarray:
    """Cluster labels (0, 1, ... in order of first appearance) of grasps given as (3, 3) arrays."""
    n = len(contacts)
    if n == 0:
        return np.zeros(0, int)
    if n == 1:
        return np.zeros(1, int)
    from scipy.cluster.hierarchy import fcluster, linkage
    from scipy.spatial.distance import squareform

    c = np.asarray(contacts, float)
    dist = np.linalg.norm(c[:, None] - c[None, :], axis=-1).max(axis=-1)
    raw = fcluster(linkage(squareform(dist, checks=False), "complete"), radius, "distance")
    first = {lab: i for i, lab in reversed(list(enumerate(raw)))}
    rank = {lab: r for r, lab in enumerate(sorted(first, key=first.get))}
    return np.array([rank[lab] for lab in raw], int)


def distinct_grasps(result: BenchmarkResult, planner: str, object_name: str
                    ) -> tuple[list[TrialResult], np.ndarray]:
    """The planner's successful trials on the object (with contacts) and their cluster labels."""
    trials = [t for t in result.select(planner, object_name) if t.success]
    hand = result.settings.get("hand", DEFAULT_HAND)
    kept = [(t, c) for t in trials if (c := object_frame_contacts(t, hand)) is not None]
    return [t for t, _ in kept], cluster([c for _, c in kept])


def write_grid(result: BenchmarkResult, planner: str, object_name: str, path: Path) -> dict:
    """PNG grid of one rendered trial per distinct grasp; returns the counts and the members."""
    trials, labels = distinct_grasps(result, planner, object_name)
    n = int(labels.max()) + 1 if labels.size else 0
    reps = [trials[int(np.flatnonzero(labels == k)[0])] for k in range(n)]
    shown = [t for t in reps if t.image and (result.out_dir / t.image).is_file()]
    summary = {"planner": planner, "object": object_name, "successes": len(trials),
               "distinct": n, "radius_m": CLUSTER_RADIUS, "image": None,
               "clusters": [[t.trial for t, lab in zip(trials, labels) if lab == k]
                            for k in range(n)]}
    if shown:
        _grid(shown, path, f"{planner} on {object_name}: {n} distinct grasps among "
                            f"{len(trials)} successes ({CLUSTER_RADIUS * 100:.0f} cm)")
        summary["image"] = path.name
    return summary


def _grid(trials: list[TrialResult], path: Path, title: str) -> None:
    import imageio.v3 as iio
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = min(5, len(trials))
    rows = -(-len(trials) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(2.6 * cols, 2.2 * rows + 0.4), dpi=110,
                             squeeze=False)
    for ax in axes.flat:
        ax.axis("off")
    for ax, t in zip(axes.flat, trials):
        ax.imshow(iio.imread(path.parent / t.image))
        ax.set_title(f"trial {t.trial}", fontsize=8)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


__all__ = ["CLUSTER_RADIUS", "cluster", "distinct_grasps", "object_frame_contacts", "write_grid"]
