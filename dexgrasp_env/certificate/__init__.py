"""The grasp certificate: whether a plan will hold when the simulator executes it.

:class:`Certifier` checks a plan against an object model at a pose with MuJoCo's own collision
geometry (each pad geom's penetration and contact point, every other geom's clearance), the exact
wrench test at the real contacts, a load QP that finds the smallest squeeze carrying the object's
weight (and optionally DexGraspBench's six pushes) inside the friction pyramids and the finger
actuators' torque range, and a sweep of the executor's approach path. Thresholds live in
:class:`CertificateConfig`; the result is a :class:`dexgrasp_env.Certificate`.
"""

from dexgrasp_env.certificate.certify import Certifier, critical_mu
from dexgrasp_env.certificate.config import (CAPACITY_SEARCHES, LOAD_CASES, CertificateConfig,
                                             current_parameters, current_terms)
from dexgrasp_env.certificate.load import LoadSolution, solve_load
from dexgrasp_env.certificate.probe import PadContact, ProbeResult, SceneProbe

__all__ = ["CAPACITY_SEARCHES", "LOAD_CASES", "CertificateConfig", "Certifier", "LoadSolution",
           "PadContact", "ProbeResult", "SceneProbe", "critical_mu", "current_parameters",
           "current_terms", "solve_load"]
