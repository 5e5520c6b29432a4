"""Golden episodes: ``env.step`` info and the executed target sequence, per protocol and preset.

Three fixed plans on the sugar box, stored in ``fixtures/golden_episodes.json`` with the values
they gave when recorded, so that a restructuring of the executor can be checked against them:

- ``hardcoded_seed0`` / ``hardcoded_seed1``: the hardcoded baseline's plan for ``reset(seed=s)``
  (no forces: the default squeeze; the default pre-grasp);
- ``record``: a certified record of the generator (planned forces, so the grip scale acts, and
  its own pre-grasp), placed with ``reset(options={"object_pose": rest_pose})``.

Each is run under every protocol and physics preset. ``info`` is compared term by term (floats
to 1e-6); the executed targets are read after every control period (a frame callback with
``callback_every=1`` on :func:`~dexgrasp_env.execution.execute_plan`) and compared by digest.

Run ``python tests/env/golden_episodes.py --write`` to record the fixture again (only for a
change that is meant to change these numbers; say why in the commit).
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path
from typing import Any

import numpy as np

from dexgrasp_env.env import DexGraspEnv
from dexgrasp_env.execution import execute_plan

FIXTURE = Path(__file__).with_name("fixtures") / "golden_episodes.json"
PROTOCOL_NAMES = ("lift", "six_direction", "tabletop")
PRESET_NAMES = ("default", "dexgraspbench")
ATOL = 1e-6


def jsonable(value: Any) -> Any:
    """``value`` with numpy arrays, scalars and tuples turned into JSON types."""
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [jsonable(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value)
    return value


def target_digest(rows: list[tuple[str, np.ndarray]]) -> dict[str, Any]:
    """Digest of an executed target sequence [(phase, targets (22,))]: the sha256 of every
    phase name and target rounded to 1e-9, and per phase the tick count and the last target."""
    h = hashlib.sha256()
    phases: dict[str, dict[str, Any]] = {}
    for phase, target in rows:
        h.update(phase.encode())
        h.update(np.round(np.asarray(target, float), 9).tobytes())
        entry = phases.setdefault(phase, {"ticks": 0})
        entry["ticks"] += 1
        entry["last"] = [round(float(x), 6) for x in target]
    return {"sha256": h.hexdigest(), "ticks": len(rows), "phases": phases}


def _reset(env: DexGraspEnv, plan: dict) -> None:
    if plan.get("object_pose") is not None:
        env.reset(seed=plan["seed"], options={"object_pose": np.asarray(plan["object_pose"])})
    else:
        env.reset(seed=plan["seed"])


def _action(plan: dict) -> dict[str, np.ndarray]:
    action = {"q": np.asarray(plan["q"], np.float32),
              "contact_forces": np.asarray(plan["contact_forces"], np.float32)}
    if plan.get("pregrasp_q") is not None:
        action["pregrasp_q"] = np.asarray(plan["pregrasp_q"], np.float32)
    return action


def run_case(plan: dict, protocol: str, physics: str) -> dict[str, Any]:
    """The info of ``env.step`` and the digest of the executed targets for one case."""
    env = DexGraspEnv("sugar_box", protocol=protocol, physics=physics,
                      point_cloud_mode="surface", n_points=64)
    try:
        _reset(env, plan)
        info = env.step(_action(plan))[4]
        _reset(env, plan)
        rows: list[tuple[str, np.ndarray]] = []
        action = _action(plan)
        again = execute_plan(env.physics, action["q"].astype(float),
                             action["contact_forces"].astype(float), protocol=protocol,
                             config=env.config.execution_config,
                             frame_callback=lambda ph, name: rows.append((name, ph.hand_ctrl())),
                             callback_every=1,
                             pregrasp=None if "pregrasp_q" not in action
                             else action["pregrasp_q"].astype(float))
    finally:
        env.close()
    assert again["is_success"] == info["is_success"]
    return {"info": jsonable(info), "targets": target_digest(rows)}


def differences(got: Any, want: Any, path: str = "") -> list[str]:
    """Where ``got`` differs from ``want`` (floats beyond :data:`ATOL`), as readable lines."""
    if isinstance(want, dict):
        if not isinstance(got, dict) or sorted(got) != sorted(want):
            keys = sorted(got) if isinstance(got, dict) else type(got).__name__
            return [f"{path}: keys {keys} != {sorted(want)}"]
        return [d for k in want for d in differences(got[k], want[k], f"{path}.{k}")]
    if isinstance(want, list):
        if not isinstance(got, list) or len(got) != len(want):
            return [f"{path}: {got!r} != {want!r}"]
        return [d for i, (g, w) in enumerate(zip(got, want)) for d in
                differences(g, w, f"{path}[{i}]")]
    if isinstance(want, float) and not isinstance(got, bool) and isinstance(got, (int, float)):
        same = (np.isnan(want) and np.isnan(got)) or abs(got - want) <= ATOL
        return [] if same else [f"{path}: {got!r} != {want!r}"]
    return [] if got == want else [f"{path}: {got!r} != {want!r}"]


def record_plans() -> dict[str, dict]:
    """The three fixed plans (see the module docstring), computed afresh."""
    from dexgrasp_agents.planners import HardcodedPlanner
    import pyarrow.parquet as pq
    import tempfile

    from dexgrasp_dataset.config import GenerateConfig
    from dexgrasp_dataset.io.shards import list_shards
    from dexgrasp_dataset.run.generation import generate

    plans: dict[str, dict] = {}
    env = DexGraspEnv("sugar_box", point_cloud_mode="surface", n_points=1024)
    for seed in (0, 1):
        obs, _ = env.reset(seed=seed)
        plan = HardcodedPlanner().plan(obs, np.random.default_rng(seed))
        action = plan.action()
        plans[f"hardcoded_seed{seed}"] = {"seed": seed, "object_pose": None,
                                          "q": jsonable(action["q"]),
                                          "contact_forces": jsonable(action["contact_forces"]),
                                          "pregrasp_q": None}
    env.close()
    with tempfile.TemporaryDirectory() as tmp:
        cfg = GenerateConfig(rest_poses=1, points=48, max_grasps_per_pose=2, seed=0)
        generate("sugar_box", Path(tmp) / "g", cfg, workers=1, progress=False)
        rows = pq.read_table(list_shards(Path(tmp) / "g")[0]).to_pylist()
    row = next(r for r in rows if r["certified"])
    plans["record"] = {"seed": 0, "object_pose": row["rest_pose"], "q": row["q"],
                       "contact_forces": jsonable(np.reshape(row["forces"], (3, 3))),
                       "pregrasp_q": row["pregrasp_q"]}
    return plans


def all_cases(plans: dict[str, dict]) -> dict[str, dict]:
    """``{"plan/protocol/physics": run_case(...)}`` for every plan, protocol and preset."""
    return {f"{name}/{protocol}/{physics}": run_case(plan, protocol, physics)
            for name, plan in plans.items() for protocol in PROTOCOL_NAMES
            for physics in PRESET_NAMES}


def dump(fixture: dict[str, dict]) -> str:
    """The fixture as JSON text, one line per plan and per case."""
    parts = []
    for section, entries in fixture.items():
        lines = ",\n".join(f"  {json.dumps(k)}: {json.dumps(v)}" for k, v in entries.items())
        parts.append(f" {json.dumps(section)}: {{\n{lines}\n }}")
    return "{\n" + ",\n".join(parts) + "\n}\n"


def load() -> dict:
    """The stored fixture: ``{"plans": ..., "cases": ...}``."""
    return json.loads(FIXTURE.read_text())


if __name__ == "__main__":
    if "--write" not in sys.argv:
        raise SystemExit("usage: python tests/env/golden_episodes.py --write")
    plans = load()["plans"] if FIXTURE.exists() and "--new-plans" not in sys.argv else \
        record_plans()
    FIXTURE.parent.mkdir(exist_ok=True)
    FIXTURE.write_text(dump({"plans": plans, "cases": all_cases(plans)}))
    print(f"wrote {FIXTURE}")
