"""Certified dataset records: they re-verify, re-certify from scratch, fail when mutated, and lift.

One small certified dataset (gelatin box, one rest pose, 64 points, at most 6 records) is made
once per session. The physics test is the point of the certificate: every certified record, run
by the executor from its own pre-grasp with its own forces at its rest pose, lifts the object.
"""

from __future__ import annotations

from dataclasses import replace

import mujoco
import numpy as np

from dexgrasp_dataset.pipeline.verify import verify_shard
from dexgrasp_env.certificate import Certifier, CertificateConfig
from dexgrasp_env.execution import execute_plan
from dexgrasp_env.objects import load_object
from dexgrasp_env.sim.physics import Physics
from dexgrasp_env.sim.scene import build_scene

from certified_records import CONFIG, certified_plan as _plan


def _certifier(rows: dict, config: CertificateConfig = CONFIG.certificate) -> Certifier:
    asset = load_object("gelatin_box")
    return Certifier(asset, np.asarray(rows["rest_pose"][0], float), config, mass=asset.mass)


def test_records_are_certified_and_reverify(certified):
    rows, summary = certified
    assert all(rows["certified"])
    for check, ok in verify_shard(rows, "gelatin_box", CONFIG).items():
        assert ok.all(), f"{check} fails for rows {np.flatnonzero(~ok)}"
    lo, hi = CONFIG.certificate.pad_penetration
    depths = np.asarray(rows["pad_depths"])
    assert ((depths >= lo) & (depths <= hi)).all()
    task = summary.tasks[0]["counts"]
    assert task["records"] == len(rows["q"]) and task["kinematic_records"] >= task["records"]


def _certifier_with_mass(rows: dict, mass: float) -> Certifier:
    return Certifier(load_object("gelatin_box"), np.asarray(rows["rest_pose"][0], float),
                     CONFIG.certificate, mass=mass)


def test_records_recertify_from_scratch_and_mutations_fail(certified):
    rows, _ = certified
    asset = load_object("gelatin_box")
    cert = _certifier_with_mass(rows, asset.mass)
    for k in range(len(rows["q"])):
        c = cert.certify(_plan(rows, k))
        assert c.certified, c.failed
        assert c.capacity_kg >= CONFIG.certificate.payload_margin * asset.mass
        assert c.push_capacity_kg >= CONFIG.certificate.payload_margin * asset.mass
    plan = _plan(rows, 0)
    heavy = _certifier_with_mass(rows, 25.0)  # no three-finger grip of this hand holds 25 kg
    assert "capacity" in heavy.certify(plan).failed
    q = plan.q.copy()
    q[2] -= 0.02  # the hand 2 cm lower: pads and links dig into the object or the table
    assert not cert.certify(replace(plan, q=q)).certified
    below = plan.q.copy()
    below[2] -= 0.12  # start 12 cm below the grasp: the approach comes up through the table
    below[6:] = plan.pregrasp[6:]
    through = cert.certify(replace(plan, pregrasp=below))
    assert not through.certified and "approach" in through.failed + through.warnings
    slippery = _certifier(rows, replace(CONFIG.certificate, default_friction=0.05,
                                        dexgraspbench_friction=0.05))
    assert "wrench" in slippery.certify(plan).failed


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
    assert np.all(crit <= cfg.closure_margin * cfg.pyramid_mu * (1 + 1e-3)), (crit, cfg.closure_margin * cfg.pyramid_mu)
    k = int(np.argmax(crit))
    assert crit[k] > 0.01, "need a record that uses friction to close"
    plan = _plan(rows, k)
    strict = _certifier(rows, replace(cfg, closure_margin=0.9 * crit[k] / cfg.pyramid_mu))
    assert "wrench" in strict.certify(plan, simulate=False).failed
    loose = _certifier(rows, replace(cfg, closure_margin=1.1 * crit[k] / cfg.pyramid_mu))
    assert "wrench" not in loose.certify(plan, simulate=False).failed
