"""Process-level behaviour users see: a clean exit, and rendering defaults that respect the platform."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

EPISODE = textwrap.dedent("""
    import gymnasium as gym
    import numpy as np
    import dexgrasp_env
    from dexgrasp_agents import HardcodedPlanner
    env = gym.make("DexGrasp-v0", object_name="gelatin_box", render_mode="rgb_array",
                   point_cloud_mode="cameras", n_points=256)
    obs, _ = env.reset(seed=0)
    env.step(HardcodedPlanner().plan(obs, np.random.default_rng(0)).action())
    env.render()
    print("episode done")
""")  # no env.close(): interpreter shutdown must still be clean


def _run(code: str, env: dict[str, str]) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                          timeout=300)


def test_an_episode_leaves_stderr_free_of_shutdown_tracebacks():
    out = _run(EPISODE, dict(os.environ))
    assert out.returncode == 0, out.stderr
    assert "episode done" in out.stdout
    assert "Exception ignored" not in out.stderr and "Traceback" not in out.stderr, out.stderr


def test_mujoco_gl_is_defaulted_only_when_unset_and_headless():
    code = "import os, dexgrasp_env; print(os.environ.get('MUJOCO_GL'))"
    base = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "DISPLAY", "WAYLAND_DISPLAY")}
    expected = "egl" if sys.platform.startswith("linux") else "None"
    assert _run(code, base).stdout.strip() == expected
    assert _run(code, {**base, "MUJOCO_GL": "osmesa"}).stdout.strip() == "osmesa"
    assert _run(code, {**base, "DISPLAY": ":0"}).stdout.strip() == "None"
