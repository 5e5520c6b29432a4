"""DistributedDataParallel set-up from ``torchrun``'s environment (RANK, WORLD_SIZE, ...).

Every rank reads the same seeded global batch and trains on its contiguous share, so a run on W
processes follows the one-process run with the same global batch (up to float summation order
in the gradient all-reduce)."""

from __future__ import annotations

import os
from dataclasses import dataclass

import torch
import torch.distributed as dist

from dexgrasp_env.errors import InvalidArgumentError


@dataclass(frozen=True)
class DistInfo:
    rank: int = 0
    world: int = 1
    local_rank: int = 0

    @property
    def main(self) -> bool:
        return self.rank == 0

    def share(self, x: torch.Tensor) -> torch.Tensor:
        """This rank's contiguous share of a global batch tensor (B must divide by world)."""
        n = x.shape[0] // self.world
        return x[self.rank * n:(self.rank + 1) * n]

    def mean(self, values: torch.Tensor) -> torch.Tensor:
        """Average a tensor over ranks (identity in one process)."""
        if self.world > 1:
            values = values.clone()
            dist.all_reduce(values)
            values /= self.world
        return values

    def barrier(self) -> None:
        if self.world > 1:
            dist.barrier()


def init_distributed(device: torch.device, batch_size: int) -> DistInfo:
    """Join the process group when launched by torchrun (gloo on CPU, nccl on CUDA)."""
    world = int(os.environ.get("WORLD_SIZE", "1"))
    if world == 1:
        return DistInfo()
    if batch_size % world:
        raise InvalidArgumentError(f"--batch-size {batch_size} is the global batch and must be "
                                   f"divisible by the {world} processes")
    if not dist.is_initialized():
        dist.init_process_group("nccl" if device.type == "cuda" else "gloo")
    return DistInfo(dist.get_rank(), world, int(os.environ.get("LOCAL_RANK", "0")))


def shutdown(info: DistInfo) -> None:
    if info.world > 1 and dist.is_initialized():
        dist.destroy_process_group()


__all__ = ["DistInfo", "init_distributed", "shutdown"]
