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


ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# The console scripts (pyproject's [project.scripts]) and the benchmark scripts that render.
ENTRY_POINTS = ["dexgrasp_agents.benchmark.cli", "dexgrasp_dataset.run.cli", "dexgrasp_agents.deploy.cli",
                "dexgrasp_agents.training.cli"]
SCRIPTS = ["bench_certificate", "certificate_probes", "bench_cvae", "bench_env", "bench_perception", "bench_planner",
           "bench_planner_rate"]
GL_AT_MUJOCO_IMPORT = textwrap.dedent("""
    import importlib.abc, os, runpy, sys
    seen = []
    class Watch(importlib.abc.MetaPathFinder):
        def find_spec(self, name, path=None, target=None):
            if name == "mujoco" and not seen:
                seen.append(os.environ.get("MUJOCO_GL"))
    sys.meta_path.insert(0, Watch())
    target, sys.argv = sys.argv[1], [sys.argv[1], "--help"]
    try:
        if target.endswith(".py"):  # as `python script.py` does: its folder first on the path
            sys.path.insert(0, os.path.dirname(os.path.abspath(target)))
            runpy.run_path(target, run_name="__main__")
        else:
            runpy.run_module(target, run_name="__main__")
    except SystemExit:
        pass
    print("MUJOCO_GL at mujoco import:", seen[0] if seen else "not imported", file=sys.stderr)
""")


def test_no_tool_sets_mujoco_gl_of_its_own():
    """Only ``dexgrasp_env/__init__.py`` decides MUJOCO_GL (EGL on a headless Linux, nothing on
    macOS / Windows or with a display); every script imports dexgrasp_env before mujoco, so
    mujoco loads with that choice. Each target runs with ``--help`` (which also checks it runs)."""
    base = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "DISPLAY", "WAYLAND_DISPLAY")}
    expected = "egl" if sys.platform.startswith("linux") else "None"
    targets = ENTRY_POINTS + [os.path.join(ROOT, "benchmarks", f"{s}.py") for s in SCRIPTS]
    for target in targets:
        out = subprocess.run([sys.executable, "-c", GL_AT_MUJOCO_IMPORT, target], capture_output=True,
                             text=True, env=base, timeout=300, cwd=ROOT)
        assert "usage:" in out.stdout, (target, out.stderr[-2000:])
        gl = out.stderr.strip().splitlines()[-1].split(": ", 1)[1]
        assert gl in (expected, "not imported"), (target, gl)


def test_only_dexgrasp_env_sets_mujoco_gl():
    """No module of the packages or the benchmarks sets MUJOCO_GL (a tool that did would bypass
    the platform-aware default, e.g. force EGL on macOS, where MuJoCo rejects it)."""
    import re

    setting = re.compile(r"""(environ\[["']MUJOCO_GL["']\]\s*=|setdefault\(\s*["']MUJOCO_GL|["']MUJOCO_GL["']\s*:)""")
    offenders = []
    for folder in ("dexgrasp_env", "dataset", "agents", "benchmarks"):
        for dirpath, _, files in os.walk(os.path.join(ROOT, folder)):
            for name in files:
                path = os.path.join(dirpath, name)
                if name.endswith(".py") and os.path.relpath(path, ROOT) != os.path.join("dexgrasp_env", "__init__.py"):
                    with open(path) as f:
                        if setting.search(f.read()):
                            offenders.append(os.path.relpath(path, ROOT))
    assert not offenders, offenders
