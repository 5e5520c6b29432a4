"""Bad input to the kinematics API raises project errors naming the value and the choices."""

from __future__ import annotations

import pytest
import torch

from dexgrasp_env.errors import AssetError, InvalidArgumentError, UnknownNameError
from dexgrasp_env.kinematics import HandKinematics


def test_wrong_shape_q(kin):
    with pytest.raises(InvalidArgumentError, match=r"q must have shape \(B, 22\) or \(22\), got \(3, 21\)"):
        kin.fingertips(torch.zeros(3, 21))
    with pytest.raises(InvalidArgumentError, match=r"got \(2, 3, 22\)"):
        kin.link_frames(torch.zeros(2, 3, 22))


def test_nan_q(kin):
    q = torch.zeros(2, 22)
    q[1, 7] = float("nan")
    with pytest.raises(InvalidArgumentError, match="q must be finite"):
        kin.fingertip_jacobians(q)


def test_unknown_finger(kin):
    with pytest.raises(UnknownNameError, match=r"unknown finger 'pinky'; valid choices: ff, mf, rf, th"):
        kin.solve_ik(torch.zeros(1, 2, 3), fingers=("th", "pinky"))


def test_bad_ik_arguments(kin):
    with pytest.raises(InvalidArgumentError, match=r"targets must have shape \(B, 3, 3\)"):
        kin.solve_ik(torch.zeros(4, 2, 3))
    with pytest.raises(InvalidArgumentError, match=r"fingers must not repeat, got \['th', 'th'\]"):
        kin.solve_ik(torch.zeros(1, 2, 3), fingers=("th", "th"))
    with pytest.raises(InvalidArgumentError, match="fingers must be a sequence of finger names"):
        kin.solve_ik(torch.zeros(1, 1, 3), fingers="th")
    with pytest.raises(InvalidArgumentError, match=r"q0 has batch 3, expected 1 or 2"):
        kin.solve_ik(torch.zeros(2, 3, 3), q0=torch.zeros(3, 22))
    with pytest.raises(InvalidArgumentError, match=r"tol must be finite and > 0, got -1"):
        kin.solve_ik(torch.zeros(1, 3, 3), tol=-1)
    with pytest.raises(InvalidArgumentError, match="targets must be finite"):
        kin.solve_ik(torch.full((1, 3, 3), float("inf")))


def test_unknown_source():
    with pytest.raises(UnknownNameError, match=r"unknown hand 'shadow'; valid choices: allegro, builtin, .*menagerie"):
        HandKinematics(source="shadow")


def test_unavailable_menagerie_is_a_clear_asset_error(monkeypatch):
    """The optional model downloads at run time; simulate its absence instead of using the network."""

    def missing():
        raise ImportError("No module named 'mujoco_menagerie'")

    monkeypatch.setattr("dexgrasp_env.hand.menagerie.menagerie_hand_spec", missing)
    with pytest.raises(AssetError, match=r"hand source 'menagerie' is unavailable \(ImportError: .*source='allegro'"):
        HandKinematics(source="menagerie")
