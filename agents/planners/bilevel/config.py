"""``RefineConfig`` and ``RefineResult``: the settings and the outcome of the bilevel refinement."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from dexgrasp_env.certificate.config import CertificateConfig
from dexgrasp_env.errors import InvalidArgumentError, unknown_name
from dexgrasp_env.hand import HandSpec, resolve_hand
from dexgrasp_env.hand.layout import PAD_BAND
from dexgrasp_env.validation import check_positive
from dexgrasp_agents.planners.bilevel.load_level import LoadCases
from dexgrasp_agents.planners.bilevel.lower_level import LOWER_LEVELS

SOLVERS = ("slsqp", "snopt")
CONTACTS = ("pad_geom", "site")


@dataclass(frozen=True)
class RefineConfig:
    """Settings of :func:`dexgrasp_agents.planners.bilevel.refine.refine` (SI units).

    Attributes:
        band: [d_min, d_max] (m) of each grasping pad site's signed distance to the object
            (negative inside): the hand's pad band (default the Allegro's ``PAD_BAND``, 3.2-6.8 mm
            deep), the compliant pad band the certificate checks, negated, as
            ``pad_penetration``.
        clearance: margin (m) every other hand sphere keeps from the object, and every sphere
            (pads included) from the table. The spheres round the hand's boxes at their edges
            (see :mod:`~dexgrasp_agents.planners.bilevel.collision`); 1 mm by default.
        self_clearance: margin (m) every pair of spheres on different fingers keeps (the
            ``self`` rows). 0 by default; the spheres miss up to ``(sqrt(2) - 1) r`` (4 mm on the
            finger links) at each box edge, so two links meeting edge to edge can overlap by up
            to 8 mm in MuJoCo while their spheres are clear (the bilevel planner uses 5 mm: one
            edge's miss and 1 mm; the certificate catches the rarer edge-to-edge overlaps).
        inner_margin: the solver enforces the band shrunk by this much on both sides and the
            clearance grown by it (m), so that a solution is strictly inside what ``success``
            checks (round-off, the certificate's own geometry).
        tol: J(q) <= tol (N^2) is the wrench condition (J = 0 has no interior and stalls SQP).
        pyramid_mu: friction pyramid coefficient of the lower level (default the certificate's
            ``CertificateConfig.pyramid_mu``, 0.38; the planner's: ``closure_margin`` x it).
        f_min: the lower level's minimum normal force (N), the internal-force QP's as
            ``GenerateConfig.f_min``; J scales with f_min^2.
        max_iter: solver iteration limit.
        solver: ``"slsqp"`` (scipy, default) or ``"snopt"`` (pydrake; the optional extra
            ``snopt``: ``pip install drake``).
        lower_level: ``"envelope"`` (daqp + envelope theorem, default) or ``"cvxpylayers"``.
        objective_weight: weight of the light objective ``|x - x0|^2 / 2`` (x: q with the wrist
            translation in decimetres), which picks a solution near the seed.
        feasibility_tol: slack (m; N^2 for J relative to tol) accepted when judging ``success``.
        lm_iters: iterations of the batched Levenberg-Marquardt pass of ``refine_batch``.
        prune_reach: the solver keeps the rows of the spheres within this gap (m) of the object
            or the table at the seeds (and all pad spheres), and the self-collision pairs within
            a third of it; None keeps all (about 37,000 self pairs: slow). The result is judged
            on every row, and a solve whose answer breaks a pruned row is rerun once with the
            rows near that answer added.
        contact: where the lower level (and ``RefineResult.points``) puts each pad's contact:
            ``"pad_geom"`` (default), MuJoCo's contact point of the pad capsule's deepest sphere
            (midway between its closest surface point and its deepest point), where the
            certificate's ``wrench`` and ``load`` checks put the contact; ``"site"``, the pad site's closest surface point (4-9 mm away on the
            capsule).
        load: the certificate's load cases (:class:`~dexgrasp_agents.planners.bilevel.
            load_level.LoadCases`, e.g. ``LoadCases.from_certifier``): with them the refinement
            adds the ``load`` row, load capacity C(q) >= 1 + ``load_margin`` (the squeeze must
            carry every load case inside the pyramids and the finger torque limits, as the
            certificate's ``load`` check asks); None (default): no load row.
        load_margin: the fraction of the loads the ``load`` row asks for beyond them (the
            refinement's contacts are within 0.5 mm of MuJoCo's, not on them).
    """

    band: tuple[float, float] = PAD_BAND
    clearance: float = 0.001
    self_clearance: float = 0.0
    inner_margin: float = 1e-4
    tol: float = 1e-6
    pyramid_mu: float = field(default_factory=lambda: CertificateConfig().pyramid_mu)
    f_min: float = 1.0
    max_iter: int = 100
    solver: str = "slsqp"
    lower_level: str = "envelope"
    objective_weight: float = 1e-3
    feasibility_tol: float = 1e-5
    lm_iters: int = 40
    prune_reach: float | None = 0.03
    contact: str = "pad_geom"
    load: LoadCases | None = None
    load_margin: float = 0.0

    def __post_init__(self) -> None:
        lo, hi = self.band
        if not lo < hi:
            raise InvalidArgumentError(f"band must be (d_min, d_max) with d_min < d_max m, got {self.band}")
        if hi - lo <= 2 * self.inner_margin:
            raise InvalidArgumentError(f"inner_margin {self.inner_margin} m leaves no band inside {self.band}")
        for name in ("tol", "pyramid_mu", "f_min"):
            check_positive(name, getattr(self, name))
        for name in ("clearance", "self_clearance", "inner_margin", "objective_weight", "feasibility_tol",
                     "load_margin"):
            check_positive(name, getattr(self, name), allow_zero=True)
        check_positive("max_iter", self.max_iter, integer=True)
        check_positive("lm_iters", self.lm_iters, integer=True, allow_zero=True)
        if self.prune_reach is not None:
            check_positive("prune_reach", self.prune_reach)
        if self.load is not None and not isinstance(self.load, LoadCases):
            raise InvalidArgumentError(f"load must be LoadCases or None, got {type(self.load).__name__}")
        if self.contact not in CONTACTS:
            raise unknown_name("refinement contact", self.contact, CONTACTS)
        if self.solver not in SOLVERS:
            raise unknown_name("refinement solver", self.solver, SOLVERS)
        if self.lower_level not in LOWER_LEVELS:
            raise unknown_name("lower level", self.lower_level, LOWER_LEVELS)


@dataclass(frozen=True)
class RefineResult:
    """Outcome of one refinement (world frame, SI units).

    Attributes:
        q: (22,) refined configuration (within the joint limits).
        success: every constraint holds at ``q`` (band, clearance, J <= tol; within
            ``feasibility_tol``), judged on the full sphere set.
        residual: J(q), N^2. signed_distances: (3,) pad sites' signed distances (m), fingers th,
            ff, mf. min_clearance: smallest sphere clearance (m) of the non-pad spheres from the
            object and of all spheres from the table (negative = penetration).
        iterations: solver iterations (LM iterations for a seed the LM pass solved).
        seconds: wall time of this refinement. message: what the solver said, and why it failed.
        points: (3, 3) contact points (``contact="pad_geom"``: MuJoCo's pad contact points, half
            the pad's depth inside the surface; ``"site"``: the pad sites' closest surface
            points). normals: (3, 3)
            outward unit surface normals there.
        violation: the largest violation of the untightened rows at ``q`` (row units: mm for the
            geometric rows, mN of residual wrench for the wrench row; 0 when they all hold):
            how far a failed refinement ended from feasible.
        load: the load capacity C at ``q`` (fraction of the load cases carried; NaN without
            ``RefineConfig.load``).
    """

    q: np.ndarray
    success: bool
    residual: float
    signed_distances: np.ndarray
    min_clearance: float
    iterations: int
    seconds: float
    message: str
    points: np.ndarray
    normals: np.ndarray
    violation: float = 0.0
    load: float = float("nan")


def planner_refine_config(certificate: CertificateConfig,
                          hand: str | HandSpec | None = None) -> RefineConfig:
    """The bilevel planner's refinement settings for ``certificate``'s thresholds: the lower
    level asks for equilibrium at the friction the certificate's ``wrench`` check grants
    (``closure_margin x pyramid_mu``), 3 mm clearance, 5 mm between fingers, a quarter more than the
    load cases, 40 SQP iterations and 10 LM iterations (docs/planners.md, "The bilevel planner's
    defaults"); the pad band is ``hand``'s (default: the default hand's)."""
    return RefineConfig(band=tuple(resolve_hand(hand).pad_band), max_iter=40, lm_iters=10,
                        clearance=0.003, self_clearance=0.005,
                        pyramid_mu=certificate.closure_margin * certificate.pyramid_mu,
                        load_margin=0.25)


__all__ = ["CONTACTS", "SOLVERS", "RefineConfig", "RefineResult", "planner_refine_config"]
