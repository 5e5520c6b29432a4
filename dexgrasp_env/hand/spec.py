"""``HandSpec``: a multi-fingered hand on the project's 6-DoF wrist, as data.

Everything the scene, the kinematics, the executor, the certificate, the dataset generator and the
planners need to know about a hand that its MJCF does not say by itself: which joints are the
wrist and which each finger's (in ``q`` order), the three grasping fingers in placement order
(thumb, index, middle) with their pad sites and pad geoms, the poses (open, parked, the idle
fingers' clear pose), the compliant pad band, the force bounds its servos can deliver, and reach
numbers. Servo gains and torque limits are read from the compiled model (the MJCF is their one
source); :attr:`HandSpec.servo` only records them for documentation and checks.

The wrist convention is shared by every hand (:mod:`dexgrasp_env.hand.pose`): ``q[0:3]`` the
palm-frame origin (m, world), ``q[3:6]`` yaw, pitch, roll (rad), then the finger joints.

Hands are registered by name (:mod:`dexgrasp_env.hand.registry`); a hand folder with a
``hand.json`` and its MJCF becomes a spec with :func:`dexgrasp_env.hand.folder.load_hand_folder`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from dexgrasp_env.errors import InvalidArgumentError

N_WRIST = 6
"""The wrist every hand is mounted on: 3 slides (m) then 3 nested hinges z, y, x (rad)."""


@dataclass(frozen=True)
class ServoSpec:
    """The finger servos' nominal numbers (the MJCF's actuators are the truth; SI units).

    Attributes:
        kp: position gain (N m / rad). torque_limit: force range used (N m, symmetric).
        stall_torque: the motor's stall torque (N m; NaN when unknown): a documented stronger
            variant, never used unless a hand variant asks for it.
    """

    kp: float
    torque_limit: float
    stall_torque: float = float("nan")


@dataclass(frozen=True)
class HandSpec:
    """One hand (SI units; joint poses in rad; finger order = model order).

    Attributes:
        name: the registry name (``"allegro"``, ``"leap"``, ...).
        mjcf: the hand-on-wrist MJCF file (root body ``root_body``, no joint on it); None when
            ``builder`` makes the model (e.g. a downloaded one).
        builder: optional factory of a fresh ``MjSpec`` (overrides ``mjcf`` for the simulator;
            e.g. a servo variant of the file's model, or a downloaded model without a file).
        wrist_joints: the six wrist joint names, first in ``q``.
        fingers: finger prefixes in model order (e.g. ``ff, mf, rf, th``).
        finger_joints: per finger (``fingers`` order), its joint names in ``q`` order.
        grasp_fingers: the three grasping fingers in placement order (thumb, index, middle).
        pad_sites, tip_geoms: per finger (``fingers`` order), the pad contact site and the pad
            collision geom (on the same body).
        contact_geoms: per finger, the geoms whose object contact counts as that finger's.
        flexion: per finger, indices (into its own joints) of the joints that flex it (closing
            the hand: positive); the wrist seeds scale these to open or close a posture.
        open_fingers: all finger joints (rad, ``q[6:]`` order) of the open hand (pre-grasps).
        park_fingers: finger joints of the parked hand; park_wrist: its wrist position (m, world).
        idle_fingers: per non-grasping finger, its joints' fixed pose that keeps it clear.
        pad_band: [d_min, d_max] (m, signed distance of a pad site, negative inside): a pad site
            on the surface it presses (the certificate's ``pad_penetration`` is this band
            negated).
        pad_depth: IK target depth (m, positive inside) of a pad site below its contact, along
            the inward normal (``-pad_depth`` inside ``pad_band``).
        ik_tol: accepted pad-to-target distance (m) of the grasp IK (within the band's reach).
        squeeze_force: (squeeze_min, squeeze_max) normal force bounds (N) of a commanded
            squeeze that the servos can deliver at the fingertips (the certificate's).
        max_finger_gap, max_thumb_reach: largest index-middle and thumb-finger contact
            distances (m) worth trying.
        servo: the finger servos' nominal numbers.
        root_body, palm_body, palm_center_site: MJCF names.
        source: where the data came from (a folder, or ``"builtin"``), for messages.
    """

    name: str
    mjcf: Path | None
    wrist_joints: tuple[str, ...]
    fingers: tuple[str, ...]
    finger_joints: tuple[tuple[str, ...], ...]
    grasp_fingers: tuple[str, str, str]
    pad_sites: tuple[str, ...]
    tip_geoms: tuple[str, ...]
    contact_geoms: tuple[tuple[str, ...], ...]
    flexion: tuple[tuple[int, ...], ...]
    open_fingers: tuple[float, ...]
    park_fingers: tuple[float, ...]
    idle_fingers: tuple[tuple[str, tuple[float, ...]], ...]
    pad_band: tuple[float, float]
    pad_depth: float
    squeeze_force: tuple[float, float]
    max_finger_gap: float
    max_thumb_reach: float
    servo: ServoSpec
    ik_tol: float = 1e-3
    park_wrist: tuple[float, float, float] = (0.0, 0.0, 0.6)
    root_body: str = "wrist_mount"
    palm_body: str = "palm"
    palm_center_site: str = "palm_center"
    builder: Callable[[], mujoco.MjSpec] | None = field(default=None, compare=False)
    source: str = "builtin"

    def __post_init__(self) -> None:
        n = len(self.fingers)
        if len(self.wrist_joints) != N_WRIST:
            raise InvalidArgumentError(f"hand {self.name!r}: {N_WRIST} wrist joints expected, got {self.wrist_joints}")
        for label, value in (("finger_joints", self.finger_joints), ("pad_sites", self.pad_sites),
                             ("tip_geoms", self.tip_geoms), ("contact_geoms", self.contact_geoms),
                             ("flexion", self.flexion)):
            if len(value) != n:
                raise InvalidArgumentError(f"hand {self.name!r}: {label} needs one entry per finger "
                                           f"{self.fingers}, got {len(value)}")
        if len(self.grasp_fingers) != 3 or not set(self.grasp_fingers) <= set(self.fingers):
            raise InvalidArgumentError(f"hand {self.name!r}: grasp_fingers must be 3 of {self.fingers} "
                                       f"(thumb, index, middle), got {self.grasp_fingers}")
        nf = self.nq - N_WRIST
        for label, pose in (("open_fingers", self.open_fingers), ("park_fingers", self.park_fingers)):
            if len(pose) != nf:
                raise InvalidArgumentError(f"hand {self.name!r}: {label} needs {nf} values, got {len(pose)}")
        idle = dict(self.idle_fingers)
        if set(idle) != set(self.fingers) - set(self.grasp_fingers):
            raise InvalidArgumentError(f"hand {self.name!r}: idle_fingers must pose exactly the "
                                       f"non-grasping fingers, got {sorted(idle)}")
        for f, pose in idle.items():
            if len(pose) != len(self.finger_joints[self.fingers.index(f)]):
                raise InvalidArgumentError(f"hand {self.name!r}: idle pose of {f!r} has {len(pose)} values")
        lo, hi = self.pad_band
        if not lo < -self.pad_depth < hi <= 0:
            raise InvalidArgumentError(f"hand {self.name!r}: pad_band {self.pad_band} m must bracket "
                                       f"-pad_depth = {-self.pad_depth} m")
        if not 0 < self.squeeze_force[0] < self.squeeze_force[1]:
            raise InvalidArgumentError(f"hand {self.name!r}: squeeze_force must be (squeeze_min, squeeze_max) "
                                       f"with 0 < squeeze_min < squeeze_max N, "
                                       f"got {self.squeeze_force}")

    # --- the q layout -------------------------------------------------------------------------
    @property
    def joint_names(self) -> tuple[str, ...]:
        """Every joint in ``q`` order: the wrist, then each finger's."""
        return self.wrist_joints + tuple(j for joints in self.finger_joints for j in joints)

    @property
    def nq(self) -> int:
        """Length of ``q``."""
        return N_WRIST + sum(len(j) for j in self.finger_joints)

    @property
    def finger_slices(self) -> dict[str, slice]:
        """finger -> its slice of ``q``."""
        out, start = {}, N_WRIST
        for f, joints in zip(self.fingers, self.finger_joints):
            out[f] = slice(start, start + len(joints))
            start += len(joints)
        return out

    def finger_columns(self, finger: str) -> np.ndarray:
        """Indices (k,) of ``finger``'s joints in ``q``."""
        s = self.finger_slices[finger]
        return np.arange(s.start, s.stop)

    @property
    def grasp_finger_index(self) -> tuple[int, int, int]:
        """Indices of the grasping fingers (placement order) into ``fingers`` (pad rows)."""
        return tuple(self.fingers.index(f) for f in self.grasp_fingers)  # type: ignore[return-value]

    @property
    def idle(self) -> dict[str, np.ndarray]:
        """non-grasping finger -> its clear pose (rad)."""
        return {f: np.array(p, float) for f, p in self.idle_fingers}

    def open_q_fingers(self) -> np.ndarray:
        """(nq - 6,) the open hand's finger joints (rad)."""
        return np.array(self.open_fingers, float)

    def with_idle(self, q: np.ndarray) -> np.ndarray:
        """A copy of ``q`` (..., nq) with every idle finger at its clear pose."""
        out = np.array(q, float, copy=True)
        for f, pose in self.idle.items():
            out[..., self.finger_slices[f]] = pose
        return out

    # --- the model ----------------------------------------------------------------------------
    def mjspec(self) -> mujoco.MjSpec:
        """A fresh, editable ``MjSpec`` of the hand on its wrist (root body ``root_body``)."""
        if self.builder is not None:
            return self.builder()
        if self.mjcf is None:
            raise InvalidArgumentError(f"hand {self.name!r} has neither an MJCF nor a builder")
        return mujoco.MjSpec.from_file(str(self.mjcf))

    def mjcf_xml(self) -> tuple[str, dict[str, bytes] | None]:
        """The MJCF text of the hand (and in-memory assets) for parsers that read XML
        (pytorch-kinematics): the file itself when there is one (a ``builder`` of such a hand
        may change its servos, never its kinematics), else the built spec's XML."""
        if self.mjcf is not None:
            return Path(self.mjcf).read_text(), None
        spec = self.mjspec()
        spec.compile()
        return spec.to_xml(), dict(spec.assets) or None


__all__ = ["N_WRIST", "HandSpec", "ServoSpec"]
