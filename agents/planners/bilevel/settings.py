"""The bilevel planner's settings: the method (:class:`BilevelConfig`) apart from the study and
diagnostic knobs (:class:`BilevelStudy`), and :func:`planner_arguments`, which routes the flat
keywords ``make_planner("bilevel", **kwargs)`` takes to them.

The measurements behind each default: docs/planners.md, "The bilevel planner's defaults".
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from typing import Any

from dexgrasp_agents.planners.bilevel.config import RefineConfig
from dexgrasp_agents.planners.sampling import LatentBudget
from dexgrasp_env.errors import InvalidArgumentError, unknown_name
from dexgrasp_env.validation import check_positive

LOAD_ROW = ("off", "always")
"""The refinement's ``load`` row modes (:attr:`BilevelStudy.load_row`)."""


@dataclass(frozen=True)
class BilevelConfig:
    """The method: what a reported result of the bilevel planner is run with (SI units).

    Attributes:
        budget: latents per batch, latents and seconds at most (:class:`LatentBudget`).
        refine_config: the refinement's settings; None: ``planner_refine_config`` of the
            scene's certificate and hand (the planner stores the resolved one).
        seeds_per_latent: IK seeds refined per placement (best first).
        seed_max_residual: IK seeds farther than this (m) from their pad targets are not refined.
        capacity_goal: with the object's mass unknown, a certified plan whose simulated capacity
            reaches this (kg; None: the certificate's top payload level) ends the search; weaker
            certified plans are kept, and the strongest is returned once ``capacity_patience``
            (s) have passed since the first (or the budget ends). With a stated mass the first
            certified plan (it holds that mass) is returned. 3 s was chosen on the development
            set (docs/planners.md: 58/72 against 56/72 at 1 s).
        refine: False skips the bilevel refinement (each IK seed goes straight to the
            certificate; the resampling stays): the ablation ``make_planner("bilevel_unrefined")``.
        cvae_path: CVAE checkpoint (None: the shipped one).
        warm_up: plan once on a synthetic box before the first plan (untimed, discarded), so that
            compilation does not eat its budget (:mod:`~dexgrasp_agents.planners.warm_up`).
    """

    budget: LatentBudget = field(default_factory=LatentBudget)
    refine_config: RefineConfig | None = None
    seeds_per_latent: int = 2
    seed_max_residual: float = 0.01
    capacity_goal: float | None = None
    capacity_patience: float = 3.0
    refine: bool = True
    cvae_path: str | None = None
    warm_up: bool = True

    def __post_init__(self) -> None:
        if not isinstance(self.budget, LatentBudget):
            raise InvalidArgumentError(f"budget must be a LatentBudget, got {type(self.budget).__name__}")
        if self.refine_config is not None and not isinstance(self.refine_config, RefineConfig):
            raise InvalidArgumentError(f"refine_config must be a RefineConfig or None, got "
                                       f"{type(self.refine_config).__name__}")
        check_positive("seeds_per_latent", self.seeds_per_latent, integer=True)
        check_positive("seed_max_residual", self.seed_max_residual)
        if self.capacity_goal is not None:
            check_positive("capacity_goal", self.capacity_goal)
        check_positive("capacity_patience", self.capacity_patience, allow_zero=True)
        _check_bools(self, ("refine", "warm_up"))
        if self.cvae_path is not None and not isinstance(self.cvae_path, str):
            raise InvalidArgumentError(f"cvae_path must be a path string or None, got {self.cvae_path!r}")


@dataclass(frozen=True)
class BilevelStudy:
    """Study and diagnostic knobs: how the search is scheduled and what it keeps for a study;
    the defaults are the method's.

    Attributes:
        keep_rejected: how many rejected plans ``attempt`` keeps (a failed refinement kept is
            certified, and returned if the certificate holds).
        execute_rejected: ``plan`` returns the first rejected plan (by the refinement or by the
            certificate) instead of a certified one (the paper's Table 3).
        quick_sqp_iters: SQP iterations of the quick first refinement pass after its LM pass
            (0: the LM pass alone; the final pass then starts from the IK seeds).
        quick_share: fraction of ``budget.max_seconds`` after which no new batch of latents
            starts and the full SQP pass begins (>= 1: every latent gets its quick pass first).
        load_row: ``"always"`` refines every seed with the ``load`` row at the certificate's
            analytic load cases (``LoadCases.from_certifier``: the design payload); ``"off"``
            (default) never (the simulated capacity decides, docs/planners.md).
        probes: after each batch the quick pass certified nothing of, the full SQP on this many
            seeds left infeasible so far, nearest to feasible first (0: none before the end).
    """

    keep_rejected: int = 0
    execute_rejected: bool = False
    quick_sqp_iters: int = 0
    quick_share: float = 0.5
    load_row: str = "off"
    probes: int = 0

    def __post_init__(self) -> None:
        check_positive("keep_rejected", self.keep_rejected, integer=True, allow_zero=True)
        _check_bools(self, ("execute_rejected",))
        check_positive("quick_sqp_iters", self.quick_sqp_iters, integer=True, allow_zero=True)
        check_positive("quick_share", self.quick_share)
        if self.load_row not in LOAD_ROW:
            raise unknown_name("load_row", self.load_row, LOAD_ROW)
        check_positive("probes", self.probes, integer=True, allow_zero=True)

    @property
    def kept(self) -> int:
        """Rejected plans to keep: ``keep_rejected``, at least one with ``execute_rejected``."""
        return max(int(self.keep_rejected), int(self.execute_rejected))


CONFIG_FIELDS = tuple(f.name for f in fields(BilevelConfig))
STUDY_FIELDS = tuple(f.name for f in fields(BilevelStudy))
PASSED = ("options", "config", "study", "timer")
"""``BilevelPlanner``'s own keywords, passed through by :func:`planner_arguments`."""


def planner_arguments(kwargs: Mapping[str, Any], scene_fields: tuple[str, ...]) -> dict[str, Any]:
    """``BilevelPlanner`` keywords from flat ones (``make_planner("bilevel", probes=1, ...)``):
    each :class:`BilevelConfig` field goes into ``config`` and each :class:`BilevelStudy` field
    into ``study`` (replacing the fields of a ``config`` / ``study`` given too), the
    ``scene_fields`` (``SceneOptions``'s) stay scene keywords, and ``options``, ``config``,
    ``study`` and ``timer`` pass as they are.

    Raises:
        InvalidArgumentError: a name that is none of these (the message lists the valid ones),
            or a value a dataclass refuses.
    """
    valid = (*PASSED, *CONFIG_FIELDS, *STUDY_FIELDS, *scene_fields)
    unknown = [k for k in kwargs if k not in valid]
    if unknown:
        raise InvalidArgumentError(f"unknown bilevel planner keyword {unknown[0]!r}; valid keywords: "
                                   f"{', '.join(valid)}")
    out = {k: v for k, v in kwargs.items() if k in PASSED or k in scene_fields}
    for key, cls, names in (("config", BilevelConfig, CONFIG_FIELDS), ("study", BilevelStudy, STUDY_FIELDS)):
        flat = {k: v for k, v in kwargs.items() if k in names}
        if flat:
            base = out.get(key) or cls()
            if not isinstance(base, cls):
                raise InvalidArgumentError(f"{key} must be a {cls.__name__}, got {type(base).__name__}")
            out[key] = replace(base, **flat)
    return out


def _check_bools(obj: Any, names: tuple[str, ...]) -> None:
    for name in names:
        if not isinstance(getattr(obj, name), bool):
            raise InvalidArgumentError(f"{name} must be True or False, got {getattr(obj, name)!r}")


__all__ = ["CONFIG_FIELDS", "LOAD_ROW", "STUDY_FIELDS", "BilevelConfig", "BilevelStudy",
           "planner_arguments"]
