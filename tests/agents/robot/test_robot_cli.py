"""``dexgrasp-plan`` end to end on the simulated robot: the hardcoded planner lifts the sugar
box, also from a cloud with 2 mm point noise and the table in it; a missing ``real`` extra and
an unreachable robot fail with named, bounded errors."""

from __future__ import annotations

import subprocess
import sys
import time
import types

import numpy as np
import pytest
from conftest import decisions

from dexgrasp_agents.deploy.cli import main
from dexgrasp_agents.robot.config import FrankaAllegroConfig, RobotConfig
from dexgrasp_agents.robot.errors import MissingExtraError, RobotConnectionError
from dexgrasp_agents.robot.factory import make_robot, sim_robot


@pytest.mark.parametrize("noise", [0.0, 0.002])
def test_sim_robot_lifts_the_sugar_box(tmp_path, noise):
    code = main(["--robot", "sim", "--object", "sugar_box", "--planner", "hardcoded",
                 "--point-noise", str(noise), "--out", str(tmp_path)])
    assert code == 0
    events = decisions(tmp_path)
    names = [e["event"] for e in events]
    assert names[:4] == ["start", "observation", "segmentation", "object_model"]
    assert next(e for e in events if e["event"] == "sim_validation")["passed"]
    executed = events[-1]
    assert executed["event"] == "executed" and executed["outcome"]["is_success"]
    assert executed["outcome"]["lift_height"] > 0.8 * executed["outcome"]["wrist_rise"] > 0.15
    assert (tmp_path / "observed_object.obj").is_file()


def test_the_sim_cloud_holds_table_points_and_the_object_on_its_surface():
    robot = sim_robot("sugar_box", RobotConfig(), seed=0, point_noise=0.0)
    with robot:
        cloud = robot.get_observation()["point_cloud"]
        pos, quat = robot.physics.object_pose()
        asset = robot.env.asset
    robot.env.close()
    table = np.abs(cloud[:, 2]) < 1e-3
    assert table.mean() > 0.5  # most of the view is table: segmentation has work to do
    from dexgrasp_env.rotations import quat_to_mat

    local = (cloud[cloud[:, 2] > 0.01] - pos) @ quat_to_mat(quat)  # into the object frame
    dist = np.abs(asset.mesh.nearest.signed_distance(local[::10]))
    assert len(local) > 1000 and np.median(dist) < 1e-3 and dist.max() < 5e-3


def _hide_real_modules(monkeypatch):
    for name in ("franky", "roslibpy", "pyrealsense2"):
        monkeypatch.setitem(sys.modules, name, None)  # import raises ImportError


def test_missing_real_extra_gives_one_line_naming_it(monkeypatch, capsys, tmp_path):
    _hide_real_modules(monkeypatch)
    code = main(["--robot", "franka_allegro", "--planner", "hardcoded", "--out", str(tmp_path)])
    err = capsys.readouterr().err.strip()
    assert code == 2 and len(err.splitlines()) == 1  # a setup error: bad input (docs/cli.md)
    assert "'real' extra" in err and 'pip install -e ".[real]"' in err
    with pytest.raises(MissingExtraError, match="franky"):
        make_robot("franka_allegro", RobotConfig())


def test_missing_real_extra_from_a_fresh_process(tmp_path):
    code = ("import sys; [sys.modules.__setitem__(m, None) for m in "
            "('franky', 'roslibpy', 'pyrealsense2')]; from dexgrasp_agents.deploy.cli import main;"
            f" sys.exit(main(['--robot', 'franka_allegro', '--planner', 'hardcoded', '--out', "
            f"{str(tmp_path)!r}]))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 2 and proc.stderr.strip().count("\n") == 0
    assert "'real' extra" in proc.stderr


def _fake_real_modules(monkeypatch, hang_s: float):
    """franky whose Robot() blocks ``hang_s`` (an unreachable FCI); roslibpy / pyrealsense2
    placeholders (never reached)."""
    franky = types.ModuleType("franky")
    franky.Robot = lambda host: time.sleep(hang_s)
    monkeypatch.setitem(sys.modules, "franky", franky)
    monkeypatch.setitem(sys.modules, "roslibpy", types.ModuleType("roslibpy"))
    monkeypatch.setitem(sys.modules, "pyrealsense2", types.ModuleType("pyrealsense2"))


def test_unreachable_robot_fails_with_a_connection_error_within_the_timeout(monkeypatch,
                                                                           tmp_path):
    _fake_real_modules(monkeypatch, hang_s=30.0)
    calib = tmp_path / "cameras.json"
    calib.write_text('{"frame": "base", "cameras": [{"name": "c0", "serial": "1", '
                     '"T_base_camera": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}]}')
    cfg = FrankaAllegroConfig(calibration=str(calib), t_flange_palm=np.eye(4).tolist(),
                              connect_timeout=0.5)
    robot = make_robot("franka_allegro", RobotConfig(franka_allegro=cfg))
    start = time.monotonic()
    with pytest.raises(RobotConnectionError, match=r"Franka arm at 172\.16\.0\.2.*0\.5 s"):
        robot.connect()
    assert time.monotonic() - start < 1.5
    assert not robot.is_connected
