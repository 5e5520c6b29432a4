"""Grasp mechanics: friction pyramids, exact wrench-closure feasibility, the contact-force QP,
the paper's force/torque ratios, signed distance, and the differentiable lower level.

Conventions: SI units; ``f_i`` is the force the hand applies to the object; normals point out of
the object; a contact's normal force is ``-f_i . n_i``; pyramid ``|f_i . t_ij| <= mu (-f_i . n_i)``.
"""

from dexgrasp_env.grasp.feasibility import is_wrench_feasible
from dexgrasp_env.grasp.forces import ContactForces, solve_contact_forces, wrench_objective
from dexgrasp_env.grasp.lower_level import (EnvelopeQP, WrenchResidual,
                                            wrench_residual_envelope)
from dexgrasp_env.grasp.mesh_distance import MeshDistance
from dexgrasp_env.grasp.metrics import force_ratio, torque_ratio
from dexgrasp_env.grasp.residual_q import residual_of_q
from dexgrasp_env.grasp.sdf import signed_distance
from dexgrasp_env.grasp.tangents import friction_tangents
from dexgrasp_env.grasp.triplets import feasible_triplets

__all__ = [
    "ContactForces",
    "EnvelopeQP",
    "MeshDistance",
    "WrenchResidual",
    "feasible_triplets",
    "force_ratio",
    "friction_tangents",
    "is_wrench_feasible",
    "residual_of_q",
    "signed_distance",
    "solve_contact_forces",
    "torque_ratio",
    "wrench_objective",
    "wrench_residual_envelope",
]
