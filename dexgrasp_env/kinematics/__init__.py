"""The hand as a pytorch-kinematics chain built from the simulator's MJCF: batched FK of the pad
sites and body frames, pad Jacobians, and batched IK with joint limits (world frame, SI units)."""

from dexgrasp_env.kinematics.hand import HandKinematics
from dexgrasp_env.kinematics.ik import IKResult

__all__ = ["HandKinematics", "IKResult"]
