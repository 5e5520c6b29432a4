"""The CVAE's sampling API: shapes, world frame, equivariance, determinism; the KL term."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from cvae_testdata import TEST_CFG, box_cloud
from dexgrasp_agents.models.config import CVAEConfig, preset
from dexgrasp_agents.models.cvae import FingertipCVAE, kl_normal, resample
from dexgrasp_agents.models.frames import object_frame, to_local, to_world
from dexgrasp_env.errors import InvalidArgumentError, UnknownNameError


def _model(**kw) -> FingertipCVAE:
    torch.manual_seed(0)
    return FingertipCVAE(preset("test", **kw)).double().eval()


def _yaw(angle: float) -> torch.Tensor:
    c, s = math.cos(angle), math.sin(angle)
    return torch.tensor([[c, -s, 0], [s, c, 0], [0, 0, 1.0]], dtype=torch.float64)


def test_sample_shapes_single_and_batched() -> None:
    m = _model()
    s = m.sample(box_cloud(300).double(), 7, generator=torch.Generator().manual_seed(0))
    assert s.points.shape == (7, 3, 3) and s.latents.shape == (7, TEST_CFG.latent_dim)
    sb = m.sample(torch.stack([box_cloud(50), box_cloud(50, 1)]).double(), 5)
    assert sb.points.shape == (2, 5, 3, 3) and sb.latents.shape == (2, 5, TEST_CFG.latent_dim)
    assert m.sample(box_cloud(1024).numpy(), 2).points.shape == (2, 3, 3)  # numpy in


def test_latents_are_the_ones_decoded() -> None:
    m = _model()
    cloud = box_cloud(200).double()
    s = m.sample(cloud, 4, generator=torch.Generator().manual_seed(3))
    local, origin, rot = m.frame(resample(cloud[None], TEST_CFG.num_points))
    feat = m.cloud_feature(local).expand(4, -1)
    pts = to_world(m.decode(feat, s.latents).reshape(1, 12, 3), origin, rot).reshape(4, 3, 3)
    torch.testing.assert_close(pts, s.points)


def test_same_generator_same_samples_other_seed_differs() -> None:
    m = _model()
    cloud = box_cloud(200).double()
    a = m.sample(cloud, 8, generator=torch.Generator().manual_seed(1))
    b = m.sample(cloud, 8, generator=torch.Generator().manual_seed(1))
    c = m.sample(cloud, 8, generator=torch.Generator().manual_seed(2))
    assert torch.equal(a.points, b.points) and torch.equal(a.latents, b.latents)
    assert not torch.allclose(a.points, c.points)


def test_samples_move_with_the_cloud_under_translation_and_yaw() -> None:
    """Yaw is canonicalised: a cloud moved by yaw R and shift t gives samples moved likewise."""
    m = _model()
    cloud = box_cloud(200).double()
    rot, shift = _yaw(1.1), torch.tensor([0.2, -0.3, 0.0], dtype=torch.float64)
    a = m.sample(cloud, 6, generator=torch.Generator().manual_seed(0))
    b = m.sample(cloud @ rot.T + shift, 6, generator=torch.Generator().manual_seed(0))
    torch.testing.assert_close(b.points, a.points @ rot.T + shift, atol=1e-9, rtol=0)
    # vertical is not canonicalised: a lifted cloud gives lifted samples too (centroid frame)
    up = torch.tensor([0.0, 0.0, 0.05], dtype=torch.float64)
    c = m.sample(cloud + up, 6, generator=torch.Generator().manual_seed(0))
    torch.testing.assert_close(c.points, a.points + up, atol=1e-9, rtol=0)


def test_without_yaw_canonicalisation_the_frame_is_the_centroid() -> None:
    cloud = box_cloud(100).double()[None]
    origin, rot = object_frame(cloud, canonical_yaw=False)
    torch.testing.assert_close(origin, cloud.mean(1))
    assert torch.equal(rot[0], torch.eye(3, dtype=torch.float64))
    origin, rot = object_frame(cloud, canonical_yaw=True)
    assert torch.allclose(rot[0].T @ rot[0], torch.eye(3, dtype=torch.float64))
    assert rot[0, 2, 2] == 1.0  # z stays up
    local = to_local(cloud, origin, rot)
    torch.testing.assert_close(to_world(local, origin, rot), cloud)
    cov = local[0, :, :2].T @ local[0, :, :2]
    assert cov[0, 0] >= cov[1, 1] and abs(cov[0, 1]) < 1e-9  # x = principal axis


def test_resample_any_size() -> None:
    big = box_cloud(1024)[None]
    small = box_cloud(10)[None]
    assert resample(big, 32).shape == (1, 32, 3)
    r = resample(small, 32)
    assert r.shape == (1, 32, 3) and len(torch.unique(r[0], dim=0)) == 10


def test_bad_inputs_raise_named_errors() -> None:
    m = _model()
    with pytest.raises(InvalidArgumentError, match=r"shape \(N, 3\).*got \(5, 2\)"):
        m.sample(torch.zeros(5, 2), 3)
    with pytest.raises(InvalidArgumentError, match="n must be >= 1"):
        m.sample(box_cloud(50), 0)
    bad = box_cloud(50).double()
    bad[3, 1] = float("nan")
    with pytest.raises(InvalidArgumentError, match="NaN"):
        m.sample(bad, 2)
    with pytest.raises(InvalidArgumentError, match="centres must satisfy"):
        CVAEConfig(num_points=16, centres=(32, 8))
    with pytest.raises(UnknownNameError, match="valid choices: small, test, tiny"):
        preset("huge")


def test_kl_matches_closed_form_value_and_gradient() -> None:
    g = torch.Generator().manual_seed(0)
    mu = torch.randn(5, 3, generator=g, dtype=torch.float64, requires_grad=True)
    logvar = torch.randn(5, 3, generator=g, dtype=torch.float64, requires_grad=True)
    kl = kl_normal(mu, logvar)
    var = logvar.detach().exp()
    closed = 0.5 * (mu.detach() ** 2 + var - 1 - logvar.detach()).sum(-1)
    torch.testing.assert_close(kl.detach(), closed)
    ref = torch.distributions.kl_divergence(
        torch.distributions.Normal(mu.detach(), var.sqrt()), torch.distributions.Normal(0.0, 1.0))
    torch.testing.assert_close(kl.detach(), ref.sum(-1))
    kl.sum().backward()
    torch.testing.assert_close(mu.grad, mu.detach())  # d/dmu = mu
    torch.testing.assert_close(logvar.grad, 0.5 * (var - 1))  # d/dlogvar = (e^lv - 1) / 2
    assert torch.autograd.gradcheck(kl_normal, (mu.detach().requires_grad_(),
                                                logvar.detach().requires_grad_()))
    assert float(kl_normal(torch.zeros(1, 4), torch.zeros(1, 4))) == 0.0


def test_loss_is_l1_plus_alpha_kl() -> None:
    m = _model(alpha=0.5)
    local = resample(box_cloud(100).double()[None], TEST_CFG.num_points).repeat(4, 1, 1)
    local = local - local.mean(1, keepdim=True)
    contacts = local[:, :3].clone()
    eps = torch.zeros(4, TEST_CFG.latent_dim, dtype=torch.float64)
    out = m.loss(local, contacts, eps)
    pred, mu, logvar = m(local, contacts, eps)
    torch.testing.assert_close(out["rec"], (pred - contacts).abs().sum((1, 2)).mean())
    torch.testing.assert_close(out["loss"], out["rec"] + 0.5 * kl_normal(mu, logvar).mean())
    assert np.isfinite(out["point_error"].item())
