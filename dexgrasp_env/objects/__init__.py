"""The object catalog: procedural household objects, user meshes, YCB folders, rest poses.

``load_object(name)`` returns an :class:`ObjectAsset` (surface mesh, convex collision parts, mass,
inertia, evaluation pose) in the object frame (m, origin at the centre of mass);
``mjcf.add_object(spec, asset)`` puts it in a MuJoCo model; ``find_rest_poses(asset)`` finds its
stable poses on the table by simulated drops.
"""

from dexgrasp_env.objects.asset import ObjectAsset
from dexgrasp_env.objects.catalog import SETS, list_objects
from dexgrasp_env.objects.loader import load_object
from dexgrasp_env.objects.rest import RestPose, find_rest_poses

__all__ = ["SETS", "ObjectAsset", "RestPose", "find_rest_poses", "list_objects", "load_object"]
