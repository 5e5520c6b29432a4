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

from dexgrasp_env.errors import AssetError, DexGraspError
from dexgrasp_env.hand import HandSpec, resolve_hand

ROOT_BODY = "wrist_mount"
"""The default chain root (a hand's :attr:`HandSpec.root_body`): the fixed body carrying the
6-DoF wrist (world frame, no joint of its own)."""


def _ensure_pk_joint_type_map() -> None:
    """Re-key ``pk.mjcf.JOINT_TYPE_MAP`` by plain ``int`` (idempotent; see module docstring)."""
    table = pk.mjcf.JOINT_TYPE_MAP
    if all(type(k) is int for k in table):
        return
    pk.mjcf.JOINT_TYPE_MAP = {int(k): v for k, v in table.items()}


def _hand_xml(hand: HandSpec) -> tuple[str, dict[str, bytes] | None]:
    """MJCF text (and its in-memory assets) of the hand on its wrist."""
    try:
        return hand.mjcf_xml()
    except (ImportError, DexGraspError, ValueError, OSError) as exc:  # e.g. menagerie, downloaded
        raise AssetError(
            f"hand source {hand.name!r} is unavailable ({type(exc).__name__}: {exc}); for "
            "'menagerie' install the optional extra (pip install 'dexgrasp[menagerie]') with "
            "network access on first use, or use source='allegro' (alias 'builtin')"
        ) from exc


def _check_model(model: mujoco.MjModel, hand: HandSpec) -> None:
    """Reject models that pytorch-kinematics would mis-read (see module docstring)."""
    source, root = hand.name, hand.root_body
    names = tuple(model.joint(i).name for i in range(model.njnt))
    if names != hand.joint_names:
        raise AssetError(f"hand source {source!r} has joints {names}; expected {hand.joint_names}")
    offset = np.abs(model.jnt_pos).max(axis=1)
    if np.any(offset > 0.0):
        bad = [names[i] for i in np.flatnonzero(offset > 0.0)]
        raise AssetError(f"joints {bad} of hand source {source!r} have a pos offset; expected 0")
    if model.body(root).jntnum[0] != 0 or np.any(model.body_jntnum > 1):
        raise AssetError(f"hand source {source!r}: root {root!r} must have no joint and "
                         "every other body at most one")


def build_hand_chain(
    source: str | HandSpec | None = None, *, dtype: torch.dtype = torch.float64,
    device: str | torch.device = "cpu"
) -> tuple[pk.Chain, mujoco.MjModel]:
    """The hand ``source`` (a registered name or a spec; None: the default hand) as a
    ``pk.Chain`` rooted at its ``root_body`` (world frame), joints in ``q`` order, and the
    compiled ``MjModel`` it was read from (for body and site names).

    Frames are the MJCF bodies from the root down plus their sites (``ff_pad`` ... ``th_pad``,
    ``palm_center``). Raises :class:`AssetError` if the model cannot be read faithfully,
    :class:`~dexgrasp_env.errors.UnknownNameError` for an unknown hand.
    """
    hand = resolve_hand(source)
    xml, assets = _hand_xml(hand)
    model = mujoco.MjModel.from_xml_string(xml, assets) if assets else mujoco.MjModel.from_xml_string(xml)
    _check_model(model, hand)
    _ensure_pk_joint_type_map()
    chain = pk.build_chain_from_mjcf(xml, body=hand.root_body, assets=assets).to(dtype=dtype, device=device)
    got = tuple(chain.get_joint_parameter_names())
    if got != hand.joint_names:
        raise AssetError(f"pytorch-kinematics read joints {got}; expected {hand.joint_names}")
    return chain, model


__all__ = ["ROOT_BODY", "build_hand_chain"]
