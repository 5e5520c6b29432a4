"""Certified dataset records: they re-verify, re-certify from scratch, fail when mutated, and lift.

One small certified dataset (gelatin box, one rest pose, 64 points, at most 6 records) is made
once per session. The physics test is the point of the certificate: every certified record, run
by the executor from its own pre-grasp with its own forces at its rest pose, lifts the object.
"""

from __future__ import annotations

from dataclasses import replace

import mujoco
import numpy as np
import pyarrow.parquet as pq
import pytest

from dexgrasp_dataset.config import GenerateConfig
from dexgrasp_dataset.io.shards import list_shards
from dexgrasp_dataset.pipeline.verify import verify_shard
from dexgrasp_dataset.run.generation import generate
from dexgrasp_env import GraspPlan
from dexgrasp_env.certificate import Certifier, CertificateConfig
from dexgrasp_env.execution import execute_plan
from dexgrasp_env.objects import load_object
from dexgrasp_env.sim.physics import Physics
from dexgrasp_env.sim.scene import build_scene

CONFIG = GenerateConfig(rest_poses=1, points=64, max_grasps_per_pose=6, seed=0)


@pytest.fixture(scope="module")
def certified(tmp_path_factory):
    out = tmp_path_factory.mktemp("certified") / "grasps"
    summary = generate("gelatin_box", out, CONFIG, workers=1, progress=False)
    assert not summary.failures, summary.failures
    rows = pq.read_table(list_shards(out)[0]).to_pydict()
    assert len(rows["q"]) >= 3, "too few certified records to test"
    return rows, summary


def _plan(rows: dict, k: int) -> GraspPlan:
    arr = lambda key, shape: np.asarray(rows[key][k], float).reshape(shape)  # noqa: E731
    return GraspPlan(q=arr("q", (22,)), contacts=arr("contacts", (3, 3)), normals=arr("normals", (3, 3)),
                     forces=arr("forces", (3, 3)), pregrasp=arr("pregrasp_q", (22,)))


def _certifier(rows: dict, config: CertificateConfig = CONFIG.certificate) -> Certifier:
    return Certifier(load_object("gelatin_box"), np.asarray(rows["rest_pose"][0], float), config)


def test_records_are_certified_and_reverify(certified):
    rows, summary = certified
    assert all(rows["certified"])
    for check, ok in verify_shard(rows, "gelatin_box", CONFIG).items():
        assert ok.all(), f"{check} fails for rows {np.flatnonzero(~ok)}"
    lo, hi = CONFIG.certificate.pad_depth
    depths = np.asarray(rows["pad_depths"])
    assert ((depths >= lo) & (depths <= hi)).all()
    task = summary.tasks[0]["counts"]
    assert task["records"] == len(rows["q"]) and task["kinematic_records"] >= task["records"]


def test_records_recertify_from_scratch_and_mutations_fail(certified):
    rows, _ = certified
    cert = _certifier(rows)
    for k in range(len(rows["q"])):
        assert cert.certify(_plan(rows, k)).certified, cert.certify(_plan(rows, k)).failed
    plan = _plan(rows, 0)
    weak = replace(plan, forces=0.2 * plan.forces)  # below f_min and too weak for the load
    assert "load" in cert.certify(weak).failed
    q = plan.q.copy()
    q[2] -= 0.02  # the hand 2 cm lower: pads and links dig into the object or the table
    assert not cert.certify(replace(plan, q=q)).certified
    below = plan.q.copy()
    below[2] -= 0.12  # start 12 cm below the grasp: the approach comes up through the table
    below[6:] = plan.pregrasp[6:]
    assert "approach" in cert.certify(replace(plan, pregrasp=below)).failed
    slippery = _certifier(rows, replace(CONFIG.certificate, default_friction=0.05,
                                        dexgraspbench_friction=0.05))
    assert {"wrench", "load"} & set(slippery.certify(plan).failed)


def test_certified_records_lift_in_the_simulator(certified):
    rows, _ = certified
    model = build_scene(load_object("gelatin_box"))
    pose = np.asarray(rows["rest_pose"][0], float)
    outcomes = []
    for k in range(len(rows["q"])):
        physics = Physics(model, mujoco.MjData(model))
        physics.set_object_pose(pose[:3], pose[3:])
        mujoco.mj_forward(model, physics.data)
        plan = _plan(rows, k)
        info = execute_plan(physics, plan.q, plan.forces, protocol="lift", pregrasp=plan.pregrasp)
        outcomes.append(bool(info["is_success"]) and not info.get("diverged", False))
    assert all(outcomes), f"certified records that did not lift: {np.flatnonzero(~np.array(outcomes))}"


def test_the_wrench_check_keeps_the_closure_friction_margin(certified):
    """Every certified record closes with ``closure_margin x mu`` of the friction (its stored
    ``critical_mu`` is within it); demanding closure at a friction just below a record's
    critical mu fails its ``wrench`` check, and the same record with no margin (1) passes."""
    rows, _ = certified
    cfg = CONFIG.certificate
    crit = np.asarray(rows["critical_mu"], float)
    assert np.all(crit <= cfg.closure_margin * cfg.mu * (1 + 1e-3)), (crit, cfg.closure_margin * cfg.mu)
    k = int(np.argmax(crit))
    assert crit[k] > 0.01, "need a record that uses friction to close"
    plan = _plan(rows, k)
    strict = _certifier(rows, replace(cfg, closure_margin=0.9 * crit[k] / cfg.mu))
    assert "wrench" in strict.certify(plan).failed
    assert _certifier(rows, replace(cfg, closure_margin=1.0)).certify(plan).certified
