"""``validate``: replay every stored record in ``DexGrasp-v0`` at its own rest pose.

Each record runs as one episode: ``reset(options={"object_pose": rest_pose})`` places the object
exactly where the record was planned, and ``step`` executes the record's ``q``, forces and (when the
dataset stores one) its certified pre-grasp under the chosen protocol and physics preset (under
``physics="dexgraspbench"`` by default the grasp ``export-dexgraspbench`` writes for it instead,
:mod:`~dexgrasp_dataset.run.replay_action`). The
scene is the one the records were generated in, read from the dataset's metadata
(:mod:`dexgrasp_dataset.io.models`): its hand, its physics preset (unless another is asked
for), each object with the mass the generator simulated (a mesh file must still exist with the
same bytes); a dataset that cannot be replayed so, or a shard that disagrees with the manifest,
is refused with a :class:`~dexgrasp_env.errors.DatasetError` naming it. One
output row per record: ``object``, ``rest_pose_index``, ``row`` (the record's index in its shard),
``certified``, the stored certificate's scalar terms (:func:`certificate_terms`: ``failed``,
``capacity_kg``, ``push_capacity_kg`` ...) and every scalar ``info`` term (``is_success``, ``diverged``, ``lift_height`` ...;
nested terms as JSON text). Shards are the unit of work, so any worker count gives the same rows.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
from tqdm import tqdm

from dexgrasp_dataset.io.manifest import require_intact
from dexgrasp_dataset.io.schema import CERTIFICATE_COLUMNS
from dexgrasp_dataset.io.models import ReplayObject, replay_objects, replay_settings
from dexgrasp_dataset.io.shards import atomic_write_bytes, list_shards
from dexgrasp_dataset.run.pool import make_pool
from dexgrasp_dataset.run.replay_action import action_source
from dexgrasp_env.errors import DatasetError, InvalidArgumentError, unknown_name
from dexgrasp_env.execution import get_protocol
from dexgrasp_env.hand import DEFAULT_HAND
from dexgrasp_env.sim.presets import PHYSICS_PRESETS


def _scalar(value: Any) -> Any:
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, float, np.integer, np.floating, str)) or value is None:
        return value.item() if isinstance(value, np.generic) else value
    return json.dumps(value, default=lambda v: np.asarray(v).tolist())


def certificate_terms(columns: dict[str, list], k: int) -> dict[str, Any]:
    """Record ``k``'s stored certificate as scalar row terms: every scalar certificate column
    (``failed``, ``capacity_kg``, ``push_capacity_kg``, ``required_kg``, ``critical_mu`` ...) under
    its own name, and the pads' largest support gap and offset (m); absent columns are left out
    (datasets before schema 3), so replayed outcome and certificate sit side by side."""
    out: dict[str, Any] = {}
    for name, (_, width) in CERTIFICATE_COLUMNS.items():
        if name in columns and width is None and name != "certified":
            value = columns[name][k]
            out[name] = value if isinstance(value, (str, bool)) or value is None else float(value)
    for name in ("support_gaps", "pad_offsets"):
        if name in columns and columns[name][k] is not None:
            out[f"{name.removesuffix('s')}_max"] = float(np.max(columns[name][k]))
    return out


def replay_shard(shard: str, obj: ReplayObject, protocol: str, physics: str,
                 hand: str = DEFAULT_HAND, replay: str = "record",
                 scene: dict[str, Any] | None = None) -> list[dict[str, Any]]:
    """Rows of :mod:`this module <dexgrasp_dataset.run.validate>` for one shard file of ``obj``;
    ``replay``: each record as stored or as exported
    (:mod:`~dexgrasp_dataset.run.replay_action`; ``scene``: the dataset's hand, physics and mesh
    density, for ``"exported"``)."""
    import gymnasium as gym

    import dexgrasp_env  # noqa: F401 - registers DexGrasp-v0

    t = pq.read_table(shard).to_pydict()
    actions = action_source(replay, obj.spec, scene or {})
    env = gym.make("DexGrasp-v0", protocol=protocol, physics=physics, hand=hand,
                   point_cloud_mode="surface", n_points=64, **obj.env_kwargs())
    rows = []
    try:
        for k in range(len(t["q"])):
            env.reset(seed=k, options={"object_pose": np.asarray(t["rest_pose"][k], float)})
            info = env.step(actions(t, k))[4]
            row = {"object": t["object"][k], "rest_pose_index": int(t["rest_pose_index"][k]),
                   "row": k, "certified": bool(t.get("certified", [False] * (k + 1))[k])}
            row.update(certificate_terms(t, k))
            row.update({key: _scalar(v) for key, v in info.items() if key not in row})
            rows.append(row)
    finally:
        env.close()
    return rows


def _task(args: tuple) -> list[dict[str, Any]]:
    return replay_shard(*args)


def validate(dataset_dir: str | Path, out: str | Path, *, protocol: str = "lift",
             physics: str | None = None, workers: int = 1, progress: bool = True,
             replay: str | None = None) -> pa.Table:
    """Replay every record of ``dataset_dir``; writes and returns the table (see module docstring).

    Args:
        protocol: a registered protocol (:func:`dexgrasp_env.list_protocols`; one registered
            at run time is known to ``workers=1``, and to worker processes only if they import
            the module that registers it).
        physics: the replay's physics preset; None = the dataset's own (``meta/info.json``).
        replay: ``"record"`` (each record as stored) or ``"exported"`` (as
            ``export-dexgraspbench`` writes it); None = ``"exported"`` under
            ``physics="dexgraspbench"`` (so the verdicts compare with DexGraspBench's own on the
            export), else ``"record"``.

    Raises:
        UnknownNameError: an unregistered protocol or an unknown physics preset (before any
            replay).
        InvalidArgumentError: the folder holds no shards.
        DatasetError: a corrupt ``meta/info.json``, a shard that disagrees with the manifest, or
            an object that cannot be replayed as it was generated.
    """
    get_protocol(protocol)
    if physics is not None and physics not in PHYSICS_PRESETS:
        raise unknown_name("physics preset", physics, PHYSICS_PRESETS)
    root = Path(dataset_dir)
    shards = list_shards(root)
    if not shards:
        raise InvalidArgumentError(f"no shard-*.parquet in {root}; expected a dataset folder")
    scene = replay_settings(root)
    require_intact(root, shards)
    models = replay_objects(root)
    objects = {s: pq.read_table(s, columns=["object"]).column(0) for s in shards}
    physics = physics or scene["physics"]
    replay = replay or ("exported" if physics == "dexgraspbench" else "record")
    jobs = [(str(s), _model(models, col[0].as_py(), s), protocol, physics, scene["hand"], replay,
             scene) for s, col in objects.items() if len(col)]  # a task may keep no record
    pool = make_pool("process", workers)
    rows: list[dict[str, Any]] = []
    try:
        for part in tqdm(pool.imap_unordered(_task, jobs), total=len(jobs), desc="replay",
                         unit="shard", disable=not progress):
            rows.extend(part)
    finally:
        pool.close()
        pool.join()
    rows.sort(key=lambda r: (r["object"], r["rest_pose_index"], r["row"]))
    table = pa.Table.from_pylist(rows)
    sink = pa.BufferOutputStream()
    pq.write_table(table, sink)
    atomic_write_bytes(Path(out), sink.getvalue().to_pybytes())
    return table


def _model(models: dict[str, ReplayObject], name: str, shard: Path) -> ReplayObject:
    if name not in models:
        raise DatasetError(f"{shard} holds records of {name!r}, which meta/ does not describe "
                           f"(objects: {', '.join(sorted(models)) or 'none'}): cannot replay it")
    return models[name]


__all__ = ["replay_shard", "validate"]
