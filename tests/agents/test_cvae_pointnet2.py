"""PointNet++ index operations against brute-force references, and their rigid invariance."""

from __future__ import annotations

import math

import numpy as np
import torch

from cvae_testdata import box_cloud
from dexgrasp_agents.models.pointnet2 import (PointNet2, _fps_torch, ball_query,
                                              farthest_point_sample, gather)


def _fps_reference(p: np.ndarray, m: int, start: int) -> list[int]:
    chosen = [start]
    d = np.linalg.norm(p - p[start], axis=1)
    for _ in range(m - 1):
        nxt = int(np.argmax(d))
        chosen.append(nxt)
        d = np.minimum(d, np.linalg.norm(p - p[nxt], axis=1))
    return chosen


def test_fps_matches_reference_and_starts_at_start() -> None:
    cloud = torch.stack([box_cloud(100, 0), box_cloud(100, 1)]).double()
    idx = farthest_point_sample(cloud, 20, torch.tensor([5, 17]))
    for b, s in enumerate((5, 17)):
        assert idx[b].tolist() == _fps_reference(cloud[b].numpy(), 20, s)
    assert len(set(idx[0].tolist())) == 20
    # the torch loop (used on CUDA) gives the same indices as the CPU NumPy loop
    assert torch.equal(_fps_torch(cloud, 20, torch.tensor([5, 17])), idx)
    assert torch.equal(_fps_torch(box_cloud(300)[None], 50, torch.tensor([0])),
                       farthest_point_sample(box_cloud(300)[None], 50))


def test_ball_query_matches_reference() -> None:
    xyz = box_cloud(80, 2).unsqueeze(0)
    centres = xyz[:, :10]
    idx = ball_query(xyz, centres, 0.03, 6)[0]
    d = torch.cdist(centres[0], xyz[0])
    for i in range(10):
        inside = torch.nonzero(d[i] <= 0.03).flatten().tolist()
        want = inside[:6] + [inside[0]] * max(0, 6 - len(inside))
        assert idx[i].tolist() == want


def test_ball_query_with_no_neighbour_takes_the_nearest() -> None:
    xyz = torch.tensor([[[0.0, 0, 0], [1.0, 0, 0], [2.0, 0, 0]]])
    idx = ball_query(xyz, torch.tensor([[[1.9, 0.0, 0.0]]]), 0.01, 4)
    assert idx.tolist() == [[[2, 2, 2, 2]]]


def test_indices_and_features_are_invariant_under_translation_and_yaw() -> None:
    torch.manual_seed(0)
    net = PointNet2(0, ((32, 0.04, 8, (8, 16)), (8, 0.08, 8, (16, 16))), (16, 32)).double()
    cloud = box_cloud(64).double().unsqueeze(0)
    c, s = math.cos(0.7), math.sin(0.7)
    rot = torch.tensor([[c, -s, 0], [s, c, 0], [0, 0, 1.0]], dtype=torch.float64)
    moved = cloud @ rot.T + torch.tensor([0.3, -0.2, 0.0], dtype=torch.float64)
    a, b = net.indices(cloud), net.indices(moved)
    for (ca, na), (cb, nb) in zip(a, b):
        assert torch.equal(ca, cb) and torch.equal(na, nb)
    # translation only changes nothing after centring (features use offsets to centres)
    shifted = cloud + 0.5
    centred = lambda x: x - x.mean(1, keepdim=True)  # noqa: E731
    torch.testing.assert_close(net(centred(cloud)), net(centred(shifted)))
    assert gather(cloud, a[0][0]).shape == (1, 32, 3)
