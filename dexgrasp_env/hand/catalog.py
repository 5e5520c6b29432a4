"""The shipped hands, in the process-wide registry :data:`HANDS` (``dexgrasp_env.list_hands()``).

Built-in: ``allegro`` (alias ``builtin``, the former default name, as old dataset metadata says)
and ``menagerie`` (the same Allegro from MuJoCo Menagerie; optional, downloads on first use).
Every other hand is a folder under ``assets/hand/`` holding its MJCF and a ``hand.json``
(:mod:`dexgrasp_env.hand.folder`); adding a hand is adding its folder and one line to
:data:`HAND_FOLDERS`.

``get_hand("leap")`` builds a spec once and returns it; ``resolve_hand`` accepts a name or a spec,
so every API that takes ``hand=`` takes either. ``HANDS.registered(spec)`` adds a hand inside a
``with`` block only. Registration is per process: a spawned worker knows the shipped hands (and
those its own imports register), not one registered inside a ``with`` block of its parent.
"""

from __future__ import annotations

import importlib.resources
from functools import partial
from pathlib import Path

from dexgrasp_env.hand.allegro import allegro_spec, menagerie_spec
from dexgrasp_env.hand.folder import load_hand_folder
from dexgrasp_env.hand.registry import DEFAULT_HAND, HandRegistry
from dexgrasp_env.hand.spec import HandSpec

HAND_FOLDERS: dict[str, str] = {
    "leap": "leap_right",
    "leap_stall": "leap_right:stall",
}
"""hand name -> its folder under ``assets/hand/`` (``hand.json`` and the MJCF), or
``"folder:variant"`` for one of the folder's documented variants (:mod:`dexgrasp_env.hand.folder`)."""


def hand_folder(folder: str) -> Path:
    """Path of a shipped hand folder ``assets/hand/<folder>``."""
    return Path(str(importlib.resources.files("dexgrasp_env.assets") / "hand" / folder))


def _shipped() -> HandRegistry:
    registry = HandRegistry()
    registry.register(DEFAULT_HAND, allegro_spec, aliases=("builtin",))
    registry.register("menagerie", menagerie_spec)
    for name, entry in HAND_FOLDERS.items():
        folder, _, variant = entry.partition(":")
        registry.register(name, partial(load_hand_folder, hand_folder(folder), name, variant or None))
    return registry


HANDS = _shipped()
"""The process-wide registry of hands."""


def list_hands() -> tuple[str, ...]:
    """Names of the registered hands (``dexgrasp_env.list_hands()``; aliases not listed)."""
    return HANDS.names()


def get_hand(name: str = DEFAULT_HAND) -> HandSpec:
    """The registered hand ``name`` (e.g. ``"allegro"``, ``"leap"``; alias ``"builtin"``).

    Raises:
        UnknownNameError: an unknown name (the message lists the valid ones).
    """
    return HANDS.get(name)


def resolve_hand(hand: str | HandSpec | None) -> HandSpec:
    """``hand`` as a spec: a spec as given, a name looked up, None the default hand."""
    if isinstance(hand, HandSpec):
        return hand
    return get_hand(DEFAULT_HAND if hand is None else hand)


def hand_name(hand: str | HandSpec | None) -> str:
    """The registered name of a hand given by name (aliases resolved), spec or None."""
    return resolve_hand(hand).name


__all__ = ["HANDS", "HAND_FOLDERS", "get_hand", "hand_folder", "hand_name", "list_hands", "resolve_hand"]
