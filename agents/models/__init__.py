"""Learned models: the PointNet++ fingertip-placement CVAE (``load_cvae`` loads the shipped one)."""

from dexgrasp_agents.models.checkpoint import CheckpointMismatchError, load_cvae
from dexgrasp_agents.models.config import CVAEConfig, preset
from dexgrasp_agents.models.cvae import CVAESamples, FingertipCVAE

__all__ = ["CVAEConfig", "CVAESamples", "CheckpointMismatchError", "FingertipCVAE", "load_cvae",
           "preset"]
