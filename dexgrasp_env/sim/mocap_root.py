"""A hand root welded to a mocap body, as DexGraspBench drives its hand (``dexgraspbench`` preset).

DexGraspBench gives the hand root a free joint and welds it to a mocap body (an equality with
solimp (0.9, 0.95, 0.001, 0.5, 2) and MuJoCo's default solref (0.02, 1)); its tests move the mocap
body, never the joints, so the hand follows every target jump through a soft, critically damped
constraint (time constant about 20 ms) instead of a stiff servo. Under the project's ``default``
preset the wrist is six position servos (20000 N/m, 500 N m / rad), which follow a 10 mm target
jump within a few milliseconds: that jerk is what threw objects in our mirror of its tabletop lift
(docs/protocols.md).

Here the six wrist joints (three slides, three hinges) play the free joint: their servos get zero
gain and bias, and they lose damping, armature and limits (``jnt_range`` stays in the model, so
targets are still clipped to it). The body ``palm`` is welded to the mocap body ``hand_mocap``
with the identity relative pose, so the mocap pose *is* the palm frame pose that a ``q`` asks for
(:func:`dexgrasp_env.hand.pose.palm_pose_from_q`); :class:`~dexgrasp_env.sim.physics.Physics`
moves it whenever the hand's targets or configuration are set.
"""

from __future__ import annotations

import mujoco

from dexgrasp_env.hand.layout import WRIST_JOINTS

HAND_MOCAP = "hand_mocap"
"""Name of the mocap body the palm is welded to."""
ROOT_WELD = "hand_root_weld"
"""Name of the weld equality between ``hand_mocap`` and the palm."""
PALM_BODY = "palm"
WELD_SOLREF = (0.02, 1.0)
WELD_SOLIMP = (0.9, 0.95, 0.001, 0.5, 2.0)
_IDENTITY_WELD = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
"""Weld data: anchor (3), relative position (3), relative quaternion (4), torque scale, and
MuJoCo's trailing flag (0)."""


def weld_hand_root(spec: mujoco.MjSpec, wrist_joints: tuple[str, ...] = WRIST_JOINTS) -> None:
    """Add ``hand_mocap`` and the weld of the palm to it, and make the wrist joints a passive
    free root (see the module docstring). ``spec`` must hold the hand (the six
    ``wrist_joints``, body ``palm``) and its wrist actuators."""
    spec.worldbody.add_body(name=HAND_MOCAP, mocap=True)
    spec.add_equality(name=ROOT_WELD, type=mujoco.mjtEq.mjEQ_WELD, objtype=mujoco.mjtObj.mjOBJ_BODY,
                      name1=HAND_MOCAP, name2=PALM_BODY, data=_IDENTITY_WELD,
                      solref=list(WELD_SOLREF), solimp=list(WELD_SOLIMP))
    wrist = set(wrist_joints)
    for name in wrist_joints:
        joint = spec.joint(name)
        joint.damping = [0.0, 0.0, 0.0]
        joint.armature = 0.0
        joint.limited = mujoco.mjtLimited.mjLIMITED_FALSE
    for act in spec.actuators:
        if act.target in wrist:
            act.gainprm[0] = 0.0
            act.biasprm[1] = 0.0
            act.biasprm[2] = 0.0


def hand_mocap_index(model: mujoco.MjModel) -> int:
    """Index into ``data.mocap_pos`` of ``hand_mocap``, or -1 when the hand has a servo wrist."""
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, HAND_MOCAP)
    return -1 if body < 0 else int(model.body_mocapid[body])


__all__ = ["HAND_MOCAP", "ROOT_WELD", "WELD_SOLIMP", "WELD_SOLREF", "hand_mocap_index",
           "weld_hand_root"]
