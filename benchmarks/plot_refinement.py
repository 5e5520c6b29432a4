"""The paper's Fig. 2c-d: predicted contacts and normals before the refinement, certified after.

``plot_before_after(plan, cloud, name, path)`` draws the observed cloud (grey), and in two panels
the projected CVAE contacts with their model normals (before, ``plan.metadata``) and the certified
plan's contacts with the normals there (after), each with the pairwise normal dot products in the
title (all positive: no force closure possible, as in the paper's example). Used by
``bench_planner.py --figure``.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

FINGERS = ("thumb", "index", "middle")
COLOURS = ("tab:red", "tab:blue", "tab:green")


def _panel(ax, cloud: np.ndarray, points: np.ndarray, normals: np.ndarray, title: str) -> None:
    ax.scatter(*cloud.T, s=1, c="0.6", alpha=0.4)
    for p, n, c, f in zip(points, normals, COLOURS, FINGERS):
        ax.scatter(*p, s=40, c=c, label=f)
        ax.quiver(*p, *(0.03 * n), color=c, linewidth=2)
    dots = [float(normals[i] @ normals[j]) for i, j in ((0, 1), (0, 2), (1, 2))]
    ax.set_title(f"{title}\nn.n: {', '.join(f'{d:+.2f}' for d in dots)}", fontsize=9)
    lo, hi = cloud.min(0), cloud.max(0)
    c, r = (lo + hi) / 2, (hi - lo).max() / 2 + 0.03
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(max(c[2] - r, -0.01), c[2] + r)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def plot_before_after(plan, cloud: np.ndarray, name: str, path: str) -> None:
    """Write the two-panel PNG of a certified bilevel ``plan`` on ``cloud`` (N, 3) to ``path``."""
    meta = plan.metadata
    before = np.asarray(meta["projected_contacts"]), np.asarray(meta["projected_normals"])
    fig = plt.figure(figsize=(10, 5))
    for i, (pts, nrm, title) in enumerate(((*before, "before: CVAE contacts (projected)"),
                                           (plan.contacts, plan.normals,
                                            f"after: certified (residual {plan.certificate.residual:.1e})"))):
        ax = fig.add_subplot(1, 2, i + 1, projection="3d")
        _panel(ax, np.asarray(cloud), np.asarray(pts), np.asarray(nrm), title)
        ax.view_init(elev=25, azim=-60)
    fig.axes[0].legend(loc="upper left", fontsize=8)
    fig.suptitle(f"{name}: bilevel refinement ({meta.get('model_source', '?')} model)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


__all__ = ["plot_before_after"]
