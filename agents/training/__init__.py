"""Training: ``dexgrasp-train cvae`` (seeded, resumable, DDP under torchrun)."""

from dexgrasp_agents.training.config import TrainConfig
from dexgrasp_agents.training.split import shard_key, split_keys, split_shards

__all__ = ["TrainConfig", "shard_key", "split_keys", "split_shards"]
