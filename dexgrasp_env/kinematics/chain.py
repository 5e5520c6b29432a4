"""Build the hand as a pytorch-kinematics chain from the same MJCF the simulator uses.

pytorch-kinematics (0.10) reads MJCF through MuJoCo; with mujoco 4 its joint-type table is keyed by
enum members that ``joint.type[0]`` (an ``np.int32``) no longer hashes to, so the first build fails
with ``KeyError: np.int32(3)``. :func:`_ensure_pk_joint_type_map` re-keys that table by ``int``
once, right before a chain is built (and never again once it is keyed by ``int``).

Other limits of that parser, checked here so that a model which would give wrong kinematics fails
loudly instead: joints on the root body are ignored (we root the chain at ``wrist_mount``, which
has none), bodies with several joints and free joints are rejected, and a joint with a ``pos``
offset gives wrong FK (every joint of the hand must sit at its body's origin).
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytorch_kinematics as pk
import torch

from dexgrasp_env.errors import AssetError, DexGraspError, unknown_name
from dexgrasp_env.hand import HAND_SOURCES, JOINT_NAMES, builtin_hand_xml_path, hand_spec

ROOT_BODY = "wrist_mount"
"""The chain's root: the fixed body carrying the 6-DoF wrist (world frame, no joint of its own)."""


def _ensure_pk_joint_type_map() -> None:
    """Re-key ``pk.mjcf.JOINT_TYPE_MAP`` by plain ``int`` (idempotent; see module docstring)."""
    table = pk.mjcf.JOINT_TYPE_MAP
    if all(type(k) is int for k in table):
        return
    pk.mjcf.JOINT_TYPE_MAP = {int(k): v for k, v in table.items()}


def _hand_xml(source: str) -> tuple[str, dict[str, bytes] | None]:
    """MJCF text (and its in-memory assets) of the hand on its wrist for ``source``."""
    if source == "builtin":
        return builtin_hand_xml_path().read_text(), None
    if source != "menagerie":
        raise unknown_name("hand source", source, HAND_SOURCES)
    try:
        spec = hand_spec("menagerie")
        spec.compile()
        return spec.to_xml(), dict(spec.assets) or None
    except (ImportError, DexGraspError, ValueError, OSError) as exc:  # optional, downloads at run time
        raise AssetError(
            f"hand source 'menagerie' is unavailable ({type(exc).__name__}: {exc}); install the "
            "optional extra (pip install 'dexgrasp[menagerie]') with network access on first use, "
            "or use source='builtin'"
        ) from exc


def _check_model(model: mujoco.MjModel, source: str) -> None:
    """Reject models that pytorch-kinematics would mis-read (see module docstring)."""
    names = tuple(model.joint(i).name for i in range(model.njnt))
    if names != JOINT_NAMES:
        raise AssetError(f"hand source {source!r} has joints {names}; expected {JOINT_NAMES}")
    offset = np.abs(model.jnt_pos).max(axis=1)
    if np.any(offset > 0.0):
        bad = [names[i] for i in np.flatnonzero(offset > 0.0)]
        raise AssetError(f"joints {bad} of hand source {source!r} have a pos offset; expected 0")
    if model.body(ROOT_BODY).jntnum[0] != 0 or np.any(model.body_jntnum > 1):
        raise AssetError(f"hand source {source!r}: root {ROOT_BODY!r} must have no joint and "
                         "every other body at most one")


def build_hand_chain(
    source: str = "builtin", *, dtype: torch.dtype = torch.float64, device: str | torch.device = "cpu"
) -> tuple[pk.Chain, mujoco.MjModel]:
    """The hand as a ``pk.Chain`` rooted at ``wrist_mount`` (world frame), joints in ``q`` order,
    and the compiled ``MjModel`` it was read from (for body and site names).

    Frames are the MJCF bodies from the root down plus their sites (``ff_pad`` ... ``th_pad``,
    ``palm_center``). Raises :class:`AssetError` if the model cannot be read faithfully.
    """
    xml, assets = _hand_xml(source)
    model = mujoco.MjModel.from_xml_string(xml, assets) if assets else mujoco.MjModel.from_xml_string(xml)
    _check_model(model, source)
    _ensure_pk_joint_type_map()
    chain = pk.build_chain_from_mjcf(xml, body=ROOT_BODY, assets=assets).to(dtype=dtype, device=device)
    got = tuple(chain.get_joint_parameter_names())
    if got != JOINT_NAMES:
        raise AssetError(f"pytorch-kinematics read joints {got}; expected {JOINT_NAMES}")
    return chain, model


__all__ = ["ROOT_BODY", "build_hand_chain"]
