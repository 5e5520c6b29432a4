"""The Gymnasium environment ``DexGrasp-v0`` (:class:`DexGraspEnv`) and its pieces: validated
configuration, object placement, spaces, episode helpers."""

from dexgrasp_env.env.environment import DexGraspEnv

__all__ = ["DexGraspEnv"]
