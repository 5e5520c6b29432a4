"""The paper's bilevel refinement core (Sec. 3.3, Eqs. 4-6): the object surface with exact
closest points and normal Jacobians, the hand's collision spheres, the lower-level wrench QP with
gradients in contact points and normals (envelope theorem or cvxpylayers), the load capacity of
the certificate's load cases with its gradients (envelope theorem), and the upper-level
solvers (SLSQP, SNOPT, a batched Levenberg-Marquardt warm start)."""

from dexgrasp_agents.planners.bilevel.collision import HandSpheres, hand_spheres
from dexgrasp_agents.planners.bilevel.config import SOLVERS, RefineConfig, RefineResult
from dexgrasp_agents.planners.bilevel.load_level import LoadCases, LoadValue, load_capacity
from dexgrasp_agents.planners.bilevel.lower_level import LOWER_LEVELS, LowerLevelValue, lower_level
from dexgrasp_agents.planners.bilevel.refine import refine, refine_batch
from dexgrasp_agents.planners.bilevel.surface import MeshSurface, SurfaceQuery

__all__ = ["LOWER_LEVELS", "SOLVERS", "HandSpheres", "LoadCases", "LoadValue", "LowerLevelValue",
           "MeshSurface", "RefineConfig", "RefineResult", "SurfaceQuery", "hand_spheres",
           "load_capacity", "lower_level", "refine", "refine_batch"]
