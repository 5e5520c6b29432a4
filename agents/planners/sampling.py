"""Rejection sampling over CVAE latents, batched, within a budget of latents and wall time.

The paper samples latents one at a time until the first grasp that passes ("CVAE-based methods"
in its supplement); here ``latents_per_batch`` latents share one CVAE pass, one batched IK and
one batched refinement, which costs far less than ``latents_per_batch`` separate rounds.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, replace

import numpy as np

from dexgrasp_agents.planners.proposals import Proposals, propose, torch_generator
from dexgrasp_agents.planners.screening import PlacementScreen
from dexgrasp_env.errors import InfeasibleError
from dexgrasp_env.validation import check_positive


@dataclass(frozen=True)
class LatentBudget:
    """Limits of the rejection sampling.

    Attributes:
        latents_per_batch: latents sampled (and solved) together.
        max_latents: latents tried at most. max_seconds: wall time (s) after which no new batch
            starts.

    The defaults (8, 128, 30 s) were chosen on the development set (docs/planners.md, the
    ``budget`` row; docs/history.md, "The budget limits and refinement iterations re-checked").
    """

    latents_per_batch: int = 8
    max_latents: int = 128
    max_seconds: float = 30.0

    def __post_init__(self) -> None:
        check_positive("latents_per_batch", self.latents_per_batch, integer=True)
        check_positive("max_latents", self.max_latents, integer=True)
        check_positive("max_seconds", self.max_seconds)


def latent_batches(cvae, cloud: np.ndarray, surface, budget: LatentBudget, rng: np.random.Generator,
                   clock, screen: PlacementScreen | None = None) -> Iterator[Proposals]:
    """Batches of projected proposals until the budget is spent (``clock`` times the ``cvae``
    stage and tells the elapsed time).

    With a ``screen`` (a scene's ``PlanningScene.screen``; None: unscreened), each
    sampled batch is screened (stages ``screen`` and ``ik``) and only its passed placements are
    yielded, best first; a batch the screen rejects entirely is not yielded, and
    ``Proposals.sampled`` counts the latents drawn since the previous yielded batch (so the sum
    over the yielded batches is every latent drawn but those of trailing rejected batches).
    ``budget.max_latents`` counts drawn latents."""
    generator = torch_generator(rng)
    tried = drawn = 0  # drawn: since the last yielded batch
    while tried < budget.max_latents and clock.elapsed() < budget.max_seconds:
        n = min(budget.latents_per_batch, budget.max_latents - tried)
        with clock("cvae"):
            batch = propose(cvae, cloud, surface, n, generator)
        tried += n
        drawn += n
        if screen is not None:
            batch = screen.select(batch, clock)
            if len(batch) == 0:
                continue
        yield replace(batch, sampled=drawn)
        drawn = 0


def exhausted(planner: str, latents: int, seeds: int, seconds: float, budget: LatentBudget,
              reasons: dict[str, int]) -> InfeasibleError:
    """The error a planner raises when no latent within ``budget`` gave a plan."""
    why = ", ".join(f"{k}: {v}" for k, v in sorted(reasons.items())) or "none recorded"
    return InfeasibleError(
        f"{planner}: no plan within the budget ({latents} latents of max_latents="
        f"{budget.max_latents}, {seeds} IK seeds, {seconds:.2f} s of max_seconds="
        f"{budget.max_seconds}); rejections: {why}", rejections=reasons)


__all__ = ["LatentBudget", "exhausted", "latent_batches"]
