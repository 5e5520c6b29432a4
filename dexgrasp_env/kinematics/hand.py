"""``HandKinematics``: batched FK, pad Jacobians and IK of a hand (:class:`HandSpec`) on its 6-DoF wrist."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pytorch_kinematics as pk
import torch

from dexgrasp_env.errors import AssetError, unknown_name
from dexgrasp_env.hand import HandSpec, resolve_hand
from dexgrasp_env.kinematics.chain import build_hand_chain
from dexgrasp_env.kinematics.checks import as_q
from dexgrasp_env.kinematics.ik import IKResult, solve_ik
from dexgrasp_env.kinematics.tree import FrameTree


class HandKinematics:
    """Kinematics of the hand model the simulator uses (world frame, z up; SI units).

    Built from the MJCF by pytorch-kinematics (joint axes, frame offsets, limits), then evaluated by
    :class:`FrameTree`, a batched torch FK over that chain's data (tested against pytorch-kinematics
    and MuJoCo). ``q`` is (B, nq) or (nq,) in the hand's ``joint_names`` order (nq = 22 for the
    Allegro and the LEAP hand); outputs are always batched; pads are in the hand's finger order.
    Everything is differentiable in ``q`` (autograd).

    Args:
        dtype: torch dtype of all outputs (float64 recommended for tests and IK).
        device: torch device.
        source: the hand: a registered name (``"allegro"`` (default, alias ``"builtin"``),
            ``"leap"``, the optional ``"menagerie"``, which raises
            :class:`~dexgrasp_env.errors.AssetError` when it cannot be fetched) or a
            :class:`HandSpec`. ``hand`` is the same argument by its other name.

    Attributes:
        hand: the :class:`HandSpec`; source: its registered name.
    """

    def __init__(self, *, dtype: torch.dtype = torch.float64, device: str | torch.device = "cpu",
                 source: str | HandSpec | None = None, hand: str | HandSpec | None = None) -> None:
        self.hand: HandSpec = resolve_hand(hand if hand is not None else source)
        self.dtype, self.device, self.source = dtype, torch.device(device), self.hand.name
        self.chain: pk.Chain
        self.chain, model = build_hand_chain(self.hand, dtype=dtype, device=self.device)
        self.joint_names: tuple[str, ...] = tuple(self.chain.get_joint_parameter_names())
        if self.joint_names != self.hand.joint_names:
            raise AssetError(f"chain joints {self.joint_names} differ from the hand's {self.hand.joint_names}")
        self.tree = FrameTree.from_chain(self.chain, self.hand.root_body)
        low, high = self.chain.get_joint_limits()
        self.lower = torch.tensor(low, dtype=dtype, device=self.device)  # (nq,) m or rad
        self.upper = torch.tensor(high, dtype=dtype, device=self.device)  # (nq,)
        self.body_names: tuple[str, ...] = tuple(
            model.body(i).name for i in range(model.nbody) if model.body(i).name in self.tree.names)
        self._bodies = torch.tensor([self.tree.index(b) for b in self.body_names], device=self.device)
        self._pads = torch.tensor([self.tree.index(s) for s in self.hand.pad_sites], device=self.device)
        self._pad_dir_local = torch.tensor(_pad_directions(model, self.hand), dtype=dtype,
                                           device=self.device)[..., None]

    def _q(self, q: torch.Tensor | np.ndarray) -> torch.Tensor:
        return as_q(q, self.dtype, self.device, self.hand.nq)

    def fingertips(self, q: torch.Tensor | np.ndarray) -> torch.Tensor:
        """World positions (B, F, 3) (m) of the pad sites, the hand's finger order (Allegro and
        LEAP: ff_pad, mf_pad, rf_pad, th_pad)."""
        world = self.tree.forward(self._q(q))
        return world[self._pads, :, :3, 3].transpose(0, 1)

    def fingertip_jacobians(self, q: torch.Tensor | np.ndarray) -> torch.Tensor:
        """d pad position / d q: (B, 4, 3, 22) (m per m for the slides, m per rad for hinges)."""
        return self.fingertips_and_jacobians(q)[1]

    def fingertips_and_jacobians(self, q: torch.Tensor | np.ndarray) -> tuple[torch.Tensor, torch.Tensor]:
        """Pad positions (B, 4, 3) and their Jacobians (B, 4, 3, 22) from one FK pass."""
        world = self.tree.forward(self._q(q))
        return world[self._pads, :, :3, 3].transpose(0, 1), self.tree.point_jacobian(world, self._pads)

    def pad_normals(self, q: torch.Tensor | np.ndarray) -> torch.Tensor:
        """Outward unit normals (B, 4, 3) of the pad surfaces at the pad sites (world frame).

        The pad site sits on the tip capsule's hemisphere; its normal points from the hemisphere
        centre through the site. At a proper fingertip contact it is opposite the object's
        outward surface normal.
        """
        world = self.tree.forward(self._q(q))
        return self._pad_normals(world)

    def _pad_normals(self, world: torch.Tensor) -> torch.Tensor:
        rot = world[self._pads, :, :3, :3].transpose(0, 1)  # (B, 4, 3, 3)
        return (rot @ self._pad_dir_local)[..., 0]  # (B, 4, 3)

    def pads_and_normal_points(self, q: torch.Tensor, lever: float) -> tuple[torch.Tensor, ...]:
        """Pads (B, 4, 3), their Jacobians (B, 4, 3, 22), the points ``pad + lever * normal``
        (B, 4, 3) and their Jacobians (B, 4, 3, 22), all from one FK pass (``lever`` in m)."""
        world = self.tree.forward(self._q(q))
        pads = world[self._pads, :, :3, 3].transpose(0, 1)
        ahead = pads + lever * self._pad_normals(world)
        return (pads, self.tree.point_jacobian(world, self._pads), ahead,
                self.tree.point_jacobian(world, self._pads, ahead))

    def frame_positions(self, q: torch.Tensor | np.ndarray, names: Sequence[str]) -> torch.Tensor:
        """World positions (B, k, 3) (m) of the named chain frames (bodies or sites, e.g.
        ``"palm_center"``).

        Raises:
            UnknownNameError: a name that is not a frame of the chain (lists the valid names).
        """
        for name in names:
            if name not in self.tree.names:
                raise unknown_name("kinematic frame", name, self.tree.names)
        world = self.tree.forward(self._q(q))
        rows = [self.tree.index(n) for n in names]
        return world[rows, :, :3, 3].transpose(0, 1)

    def link_frames(self, q: torch.Tensor | np.ndarray) -> dict[str, torch.Tensor]:
        """Body name -> world transform (B, 4, 4) (rotation, translation in m) of every hand body."""
        world = self.tree.forward(self._q(q))
        return {name: world[i] for name, i in zip(self.body_names, self._bodies.tolist())}

    def clamp(self, q: torch.Tensor) -> torch.Tensor:
        """``q`` (..., 22) clamped into the joint limits."""
        return torch.minimum(torch.maximum(q, self.lower), self.upper)

    def solve_ik(self, targets: torch.Tensor | np.ndarray, fingers: Sequence[str] = ("th", "ff", "mf"),
                 q0: torch.Tensor | np.ndarray | None = None, *, max_iters: int = 100, tol: float = 1e-3,
                 damping: float = 1e-3, fixed_wrist: bool = False, rest_weight: float = 1e-4,
                 normals: torch.Tensor | np.ndarray | None = None, normal_weight: float = 0.1) -> IKResult:
        """Joint values that put the pads of ``fingers`` at ``targets`` (optionally turning the
        pads against the object ``normals``); see :func:`dexgrasp_env.kinematics.ik.solve_ik`."""
        return solve_ik(self, targets, fingers, q0, max_iters=max_iters, tol=tol, damping=damping,
                        fixed_wrist=fixed_wrist, rest_weight=rest_weight, normals=normals,
                        normal_weight=normal_weight)


def _pad_directions(model, hand: HandSpec) -> np.ndarray:
    """(F, 3) unit pad normals in each pad site's frame: from the tip capsule's hemisphere
    centre (the capsule end nearest the site) through the site."""
    import mujoco

    out = []
    for site_name, geom_name in zip(hand.pad_sites, hand.tip_geoms):
        site, geom = model.site(site_name), model.geom(geom_name)
        if model.site_bodyid[site.id] != model.geom_bodyid[geom.id]:
            raise AssetError(f"pad site {site_name!r} and geom {geom_name!r} are on different bodies")
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, geom.quat)
        axis = rot.reshape(3, 3)[:, 2]
        half = float(geom.size[1])
        ends = geom.pos + np.array([[1.0], [-1.0]]) * half * axis
        centre = ends[np.argmin(np.linalg.norm(ends - site.pos, axis=1))]
        d = site.pos - centre
        srot = np.empty(9)
        mujoco.mju_quat2Mat(srot, site.quat)
        out.append(srot.reshape(3, 3).T @ (d / np.linalg.norm(d)))
    return np.stack(out)


__all__ = ["HandKinematics"]
