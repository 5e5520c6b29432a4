"""The upper level's constraint rows ``g(q) >= 0`` and their exact Jacobians, batched over q.

Rows, in this order (geometric rows in millimetres, i.e. metres x ``GEOM_SCALE``):

1. ``band`` (6): ``D(pad_i) - d_min`` and ``d_max - D(pad_i)`` for the three grasping pads (pad
   sites, fingers th, ff, mf), D the object's signed distance;
2. ``object`` (K): ``D(c_k) - r_k - clearance`` for every hand sphere (see
   :mod:`dexgrasp_agents.planners.bilevel.collision`), except the grasping pads' tip capsules,
   which get ``D(c_k) - r_k - d_min`` (no point of a pad deeper than the band);
3. ``table`` (K): ``z(c_k) - r_k - table_height - clearance`` for every sphere;
4. ``self`` (P): ``|c_i - c_j| - r_i - r_j - self_clearance`` for sphere pairs on different fingers (and the palm
   against the fingers beyond their bases), no hand self-penetration;
5. ``wrench`` (1): ``WRENCH_SCALE (sqrt(tol) - sqrt(J))``, J (N^2) the lower level at the pads'
   contact points (closest surface points) with the surface normals there, both following q. The
   row is ``J <= tol`` written on the residual wrench's norm (N, in mN): the same feasible set, but
   its gradient does not vanish as J -> 0 the way J's does (where J < ``J_ZERO``, round-off of
   J = 0, the gradient is 0: the configuration is inside the set where J = 0).

6. ``load`` (1, only with ``RowSettings.load``): ``LOAD_SCALE (C - load_target)``, C the load
   capacity (:mod:`~dexgrasp_agents.planners.bilevel.load_level`: the largest scale of the
   certificate's load cases the squeeze carries inside the pyramids and the finger torque
   limits) at the same contacts, with the pad Jacobians ``J_i`` (d point / d q of the contact
   point fixed to the fingertip) following q. ``dC/dq`` adds to ``dC/dpoints``,
   ``dC/dnormals`` (through the contacts) the second-order term ``dC/dJ . dJ/dq`` (torch
   autograd of the frame tree's point Jacobian).

Jacobians: FK point Jacobians, the surface's closest-point and normal Jacobians
(:class:`~dexgrasp_agents.planners.bilevel.surface.SurfaceQuery`) and ``dJ/d(c, n)`` of the lower
level, composed by the chain rule. Joint limits are bounds, not rows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from dexgrasp_env.hand import HandSpec, resolve_hand
from dexgrasp_env.kinematics import HandKinematics
from dexgrasp_agents.planners.bilevel.collision import (HandSpheres, cross_pairs, hand_spheres,
                                                        point_jacobians)
from dexgrasp_agents.planners.bilevel.load_level import LoadCases, load_capacity
from dexgrasp_agents.planners.bilevel.lower_level import lower_level
from dexgrasp_agents.planners.bilevel.surface import MeshSurface

GEOM_SCALE = 1000.0  # geometric rows in mm: metres would make them 1000x too small for SQP
WRENCH_SCALE = 1000.0  # the wrench row in mN
LOAD_SCALE = 100.0  # the load row in percent of the load cases
J_ZERO = 1e-16  # N^2: J below this is round-off of J = 0 (residual < 1e-8 N): gradient 0


@dataclass(frozen=True)
class RowSettings:
    """What the rows need from :class:`~dexgrasp_agents.planners.bilevel.refine.RefineConfig`."""

    band: tuple[float, float]
    clearance: float
    tol: float
    pyramid_mu: float
    f_min: float
    lower_level: str
    table_height: float
    wrench: bool = True  # False: the wrench row is the constant 1 (the geometric phase)
    contact: str = "pad_geom"  # where the lower level's contacts are: see RefineConfig.contact
    self_clearance: float = 0.0  # margin (m) of the self rows: see RefineConfig.self_clearance
    load: LoadCases | None = None  # the load row's cases (None: no load row)
    load_target: float = 1.0  # the load row asks C >= this


@dataclass(frozen=True)
class Rows:
    """The rows at B configurations.

    Attributes:
        g: (B, m) values (>= 0 where feasible). jac: (B, m, 22) dg/dq (None when not asked).
        pad_distance: (B, 3) pads' signed distances (m). clearance: (B,) smallest ``D - r`` of
            the non-pad spheres to the object and of all spheres to the table (m).
        j: (B,) lower-level residual (N^2). points, normals: (B, 3, 3) contacts and normals.
        load: (B,) load capacity C (NaN without a load row, or in the geometric phase).
    """

    g: np.ndarray
    jac: np.ndarray | None
    pad_distance: np.ndarray
    clearance: np.ndarray
    j: np.ndarray
    points: np.ndarray
    normals: np.ndarray
    load: np.ndarray


def tip_frames(spheres: HandSpheres, hand: HandSpec | None = None) -> np.ndarray:
    """(3,) FrameTree index of the grasping pads' tip bodies (th, ff, mf) of ``hand`` (default:
    the default hand): the frame of each pad capsule's spheres (-1 where a capsule has no sphere
    or spheres on several frames)."""
    hand = resolve_hand(hand)
    out = []
    for i in hand.grasp_finger_index:
        frames = np.unique(spheres.frames[np.array([g == hand.tip_geoms[i] for g in spheres.geom])])
        out.append(frames[0] if len(frames) == 1 else -1)
    return np.array(out, np.int64)


class RowModel:
    """Evaluates :class:`Rows` for one surface, hand and setting."""

    def __init__(self, surface: MeshSurface, kinematics: HandKinematics, settings: RowSettings,
                 spheres: HandSpheres | None = None, pairs: np.ndarray | None = None) -> None:
        self.surface, self.kin, self.settings = surface, kinematics, settings
        self.spheres = hand_spheres(kinematics) if spheres is None else spheres
        self.pairs = cross_pairs(self.spheres) if pairs is None else np.asarray(pairs, np.int64)
        hand = kinematics.hand
        pads = [kinematics.tree.index(hand.pad_sites[i]) for i in hand.grasp_finger_index]
        self._pads = np.asarray(pads, dtype=np.int64)
        tips = [hand.tip_geoms[i] for i in hand.grasp_finger_index]  # pad capsules, th, ff, mf
        self._tip_spheres = [np.flatnonzero(np.array([g == t for g in self.spheres.geom]))
                             for t in tips]
        self._tip_frames = tip_frames(self.spheres, hand)
        self.n_rows = (6 + 2 * len(self.spheres.radius) + len(self.pairs) + 1
                       + int(settings.load is not None))

    def with_spheres(self, spheres: HandSpheres, pairs: np.ndarray) -> RowModel:
        """The same rows over another sphere set and self pairs (P, 2) indexing it."""
        return RowModel(self.surface, self.kin, self.settings, spheres, pairs)

    def gaps(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """At (B, 22) q: (B, K) each sphere's smaller gap (m) to the object and the table, and
        (B, P) the self pairs' gaps (m)."""
        qt = torch.as_tensor(np.atleast_2d(q), dtype=self.kin.dtype, device=self.kin.device)
        with torch.no_grad():
            world = self.kin.tree.forward(qt).cpu().numpy().astype(np.float64)
        c = self.spheres.centres(world)
        d = self.surface.signed_distance(c.reshape(-1, 3)).reshape(c.shape[:2])
        r, (i, j) = self.spheres.radius, self.pairs.T
        pair = np.linalg.norm(c[:, i] - c[:, j], axis=-1) - r[i] - r[j]
        return np.minimum(d, c[..., 2] - self.settings.table_height) - r, pair

    def slices(self) -> dict[str, slice]:
        """Row ranges by name: band, object, table, self, wrench, load (empty without one)."""
        k, p = len(self.spheres.radius), len(self.pairs)
        end = 7 + 2 * k + p
        return {"band": slice(0, 6), "object": slice(6, 6 + k), "table": slice(6 + k, 6 + 2 * k),
                "self": slice(6 + 2 * k, 6 + 2 * k + p), "wrench": slice(end - 1, end),
                "load": slice(end, self.n_rows)}

    def __call__(self, q: np.ndarray, jacobian: bool = True) -> Rows:
        """Rows at (B, 22) configurations (``jac`` None unless ``jacobian``)."""
        s, sph = self.settings, self.spheres
        qt = torch.as_tensor(np.atleast_2d(q), dtype=self.kin.dtype, device=self.kin.device)
        with torch.no_grad():
            world = self.kin.tree.forward(qt).cpu().numpy().astype(np.float64)
        pads = world[self._pads, :, :3, 3].transpose(1, 0, 2)  # (B, 3, 3)
        centres = sph.centres(world)  # (B, K, 3)
        jp = point_jacobians(self.kin.tree, world, self._pads, pads)  # (B, 3, 3, 22)
        jc = point_jacobians(self.kin.tree, world, sph.frames, centres)  # (B, K, 3, 22)
        b, k = centres.shape[:2]
        pq = self.surface.query(pads.reshape(-1, 3))
        cq = self.surface.query(centres.reshape(-1, 3))
        lo, hi = s.band
        d_pad = pq.distance.reshape(b, 3)
        n_pad = pq.normals.reshape(b, 3, 3)
        grad_pad = np.einsum("bix,bixq->biq", n_pad, jp)  # dD(pad)/dq
        offset = np.where(sph.pad, lo, s.clearance) + sph.radius
        d_obj = cq.distance.reshape(b, k) - offset
        grad_obj = np.einsum("bkx,bkxq->bkq", cq.normals.reshape(b, k, 3), jc)
        d_tab = centres[..., 2] - sph.radius - s.table_height - s.clearance
        i, j = self.pairs.T
        diff = centres[:, i] - centres[:, j]  # (B, P, 3)
        dist = np.maximum(np.linalg.norm(diff, axis=-1), 1e-12)
        d_self = dist - sph.radius[i] - sph.radius[j] - s.self_clearance
        points, normals, dcdp, dndp, jcon = self._contacts(pq, cq, d_obj, jp, jc, b, k)
        ll = lower_level(points, normals, s.pyramid_mu, s.f_min, s.lower_level)
        dj_dp = (np.einsum("bix,bixy->biy", ll.d_points, dcdp)
                 + np.einsum("bix,bixy->biy", ll.d_normals, dndp))
        dj_dq = np.einsum("biy,biyq->bq", dj_dp, jcon)
        zero = (ll.j < J_ZERO) | (not s.wrench)
        root = np.sqrt(np.where(zero, 0.0, ll.j))
        d_root = np.where(zero[:, None], 0.0, dj_dq / (2.0 * np.where(zero, 1.0, root)[:, None]))
        g = np.concatenate([GEOM_SCALE * (d_pad - lo), GEOM_SCALE * (hi - d_pad),
                            GEOM_SCALE * d_obj, GEOM_SCALE * d_tab, GEOM_SCALE * d_self,
                            (WRENCH_SCALE * (np.sqrt(s.tol) - root) if s.wrench
                             else np.ones(b))[:, None]], axis=1)
        jac = None
        if jacobian:
            grad_self = np.einsum("bpx,bpxq->bpq", diff / dist[..., None], jc[:, i] - jc[:, j])
            jac = np.concatenate([GEOM_SCALE * grad_pad, -GEOM_SCALE * grad_pad,
                                  GEOM_SCALE * grad_obj, GEOM_SCALE * jc[:, :, 2, :],
                                  GEOM_SCALE * grad_self, -WRENCH_SCALE * d_root[:, None]], axis=1)
        cap = np.full(b, np.nan)
        if s.load is not None:
            cap, g_load, jac_load = self._load_row(qt, world, points, normals, dcdp, dndp, jcon,
                                                   jacobian)
            g = np.concatenate([g, g_load[:, None]], axis=1)
            if jacobian:
                jac = np.concatenate([jac, jac_load[:, None]], axis=1)
        clear_obj = np.where(sph.pad, np.inf, d_obj + s.clearance).min(axis=1)
        clearance = np.minimum(clear_obj, (d_tab + s.clearance).min(axis=1))
        return Rows(g, jac, d_pad, clearance, ll.j, points, normals, cap)

    def _load_row(self, qt: torch.Tensor, world: np.ndarray, points: np.ndarray, normals: np.ndarray,
                  dcdp: np.ndarray, dndp: np.ndarray, jcon: np.ndarray, jacobian: bool):
        """(C (B,), the row (B,), its Jacobian (B, 22) or None). In the geometric phase
        (``wrench`` False) the row is the constant 1, as the wrench row."""
        s, b = self.settings, len(points)
        if not s.wrench:
            return np.full(b, np.nan), np.ones(b), np.zeros((b, qt.shape[1]))
        frames = self._pads if s.contact == "site" or np.any(self._tip_frames < 0) else self._tip_frames
        pad_jac = point_jacobians(self.kin.tree, world, frames, points)  # (B, 3, 3, 22)
        val = load_capacity(points, normals, pad_jac, s.load)
        row = LOAD_SCALE * (val.c - s.load_target)
        if not jacobian:
            return val.c, row, None
        # dJ/dq at the contact points held fixed (second-order FK), by autograd of the tree
        q_leaf = qt.detach().clone().requires_grad_(True)
        p_leaf = torch.as_tensor(points, dtype=qt.dtype).requires_grad_(True)
        jt = self.kin.tree.point_jacobian(self.kin.tree.forward(q_leaf),
                                          torch.as_tensor(frames), p_leaf)
        dq, dp = torch.autograd.grad((jt * torch.as_tensor(val.d_jacobians, dtype=qt.dtype)).sum(),
                                     (q_leaf, p_leaf))
        d_points = val.d_points + dp.numpy()  # C depends on the points directly and through J
        d_con = (np.einsum("bix,bixy->biy", d_points, dcdp)
                 + np.einsum("bix,bixy->biy", val.d_normals, dndp))
        grad = dq.numpy() + np.einsum("biy,biyq->bq", d_con, jcon)
        return val.c, row, LOAD_SCALE * grad

    def _contacts(self, pq, cq, d_obj: np.ndarray, jp: np.ndarray, jc: np.ndarray, b: int, k: int):
        """The lower level's contacts (B, 3, 3), normals (B, 3, 3), d contact / d point and
        d normal / d point (B, 3, 3, 3) and the Jacobians (B, 3, 3, 22) of the points queried.
        ``"site"``: the pad sites' closest surface points. ``"pad_geom"``: per pad, MuJoCo's
        contact point (the certificate's ``wrench`` and ``load`` contact) of its tip capsule's
        deepest sphere (the smallest ``D - r``): midway between the sphere's closest surface
        point and its deepest point, with the surface normal there. The site is 4-9 mm from it;
        the surface point alone, half the depth (1.6-3.4 mm) off, left refined tripods at the
        closure friction needing 5-15% more friction at MuJoCo's points."""
        shape = (b, 3, 3, 3)
        if self.settings.contact == "site" or any(len(t) == 0 for t in self._tip_spheres):
            return (pq.closest.reshape(b, 3, 3), pq.normals.reshape(b, 3, 3),
                    pq.d_closest.reshape(shape), pq.d_normals.reshape(shape), jp)
        sel = np.stack([t[np.argmin(d_obj[:, t], axis=1)] for t in self._tip_spheres], axis=1)
        flat = (np.arange(b)[:, None] * k + sel).ravel()  # rows of cq (B * K points)
        n, dn = cq.normals[flat], cq.d_normals[flat]
        half = 0.5 * (self.spheres.radius[sel.ravel()] - cq.distance[flat])  # half the depth
        # MuJoCo's contact point: midway between the surface point and the capsule's deepest
        # point, i.e. the closest point moved half the penetration inward along the normal.
        points = cq.closest[flat] - half[:, None] * n
        d_points = (cq.d_closest[flat] + 0.5 * n[:, :, None] * n[:, None, :]
                    - half[:, None, None] * dn)
        rows = np.arange(b)[:, None]
        return (points.reshape(b, 3, 3), n.reshape(b, 3, 3), d_points.reshape(shape),
                dn.reshape(shape), jc[rows, sel])


__all__ = ["GEOM_SCALE", "LOAD_SCALE", "WRENCH_SCALE", "RowModel", "RowSettings", "Rows", "tip_frames"]
