"""The object catalog: procedural household objects, user meshes, YCB folders, rest poses.

``load_object(name)`` returns an :class:`ObjectAsset` (surface mesh, convex collision parts, mass,
inertia, evaluation pose) in the object frame (m, origin at the centre of mass);
``mjcf.add_object(spec, asset)`` puts it in a MuJoCo model; ``rest_poses(asset)`` gives its stable
poses on the table (simulated drops seeded by its name, the evaluation pose among them at
``eval_rest_index(asset)``): the one list the env and the dataset share; ``find_rest_poses`` is
the underlying drop search with an explicit seed.
"""

from dexgrasp_env.objects.asset import ObjectAsset
from dexgrasp_env.objects.catalog import SETS, list_objects
from dexgrasp_env.objects.loader import load_object
from dexgrasp_env.objects.eval_rest import eval_rest_index, rest_pose_seed, rest_poses
from dexgrasp_env.objects.rest import RestPose, find_rest_poses

__all__ = ["SETS", "ObjectAsset", "RestPose", "eval_rest_index", "find_rest_poses",
           "list_objects", "load_object", "rest_pose_seed", "rest_poses"]
