"""Render docs/img/sugar_box_hardcoded.png, the README's picture (MUJOCO_GL=egl for headless).

Three frames of one DexGrasp-v0 episode (sugar box, seed 0, the hardcoded tripod), all from the
env's own renderer: the object as observed after ``reset`` (``env.render()``), the grasp formed
(the recorded ``env.render()`` frame at the end of the settle phase) and the lift (the camera aimed
at the object, ``render_object_view``). Run: ``python docs/img/render_readme_image.py``.
"""

from pathlib import Path

import gymnasium as gym
import imageio.v2 as imageio
import numpy as np

import dexgrasp_env  # noqa: F401  (registers DexGrasp-v0)
from dexgrasp_agents import HardcodedPlanner

OUT = Path(__file__).resolve().parent / "sugar_box_hardcoded.png"

env = gym.make("DexGrasp-v0", object_name="sugar_box", protocol="lift", render_mode="rgb_array",
               render_size=(480, 360), record_video=True)
obs, info = env.reset(seed=0)
observed = env.render()
plan = HardcodedPlanner().plan(obs, np.random.default_rng(0))
obs, reward, terminated, truncated, info = env.step(plan.action())
frames, times = env.unwrapped.frames, info["phase_times"]
formed_at = sum(times[k] for k in ("approach", "close", "squeeze", "settle")) / sum(times.values())
formed = frames[min(len(frames) - 1, round(formed_at * len(frames)))]
lifted = env.unwrapped.render_object_view()
env.close()
print(info["is_success"], round(info["lift_height"], 3))
imageio.imwrite(OUT, np.concatenate([observed, formed, lifted], axis=1))
print(OUT)
