"""One name per concept (issue 21): the certificate's squeeze bounds are ``squeeze_min`` /
``squeeze_max``, its penetration band ``pad_penetration`` and its pyramid coefficient
``pyramid_mu``. Data stored before the rename (``f_min``, ``f_max``, ``pad_depth``, the check
``pad_depth``, a certificate's ``mu`` and ``pad_depths``) still reads, and an old dataset still
resumes. ``fixtures/info_before_issue21.json`` is the ``meta/info.json`` that the code before
the rename wrote for ``GenerateConfig()`` (sugar box); parameters added since are filled in at
their defaults."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from dexgrasp_dataset.config import DATASET_CLOSURE_MARGIN, GenerateConfig
from dexgrasp_dataset.io.meta import read_info, write_info
from dexgrasp_env.certificate import CertificateConfig, current_parameters
from dexgrasp_env.certificate.config import LEGACY_FIELDS
from dexgrasp_env.errors import InvalidArgumentError


CHANGED_SINCE = {"closure_margin": DATASET_CLOSURE_MARGIN, "support_gap": CertificateConfig().support_gap}
"""Certificate values whose default changed after the fixture was written (the dataset
certificate's closure margin, 1.0 -> 4.0, and the support gap, 5 -> 3.5 mm, both on
2026-12-24): a dataset made with an old value does not resume, as a changed value must not."""


def _brought_up_to_date(old: dict) -> dict:
    """``old`` (the fixture's parameters) with the parameters added since it was written at
    today's defaults, and :data:`CHANGED_SINCE` at today's values; the keys renamed by issue 21
    keep their old names. So it differs from a new ``meta/info.json`` by the rename only."""
    new = GenerateConfig().parameters()
    out = {**{k: v for k, v in new.items() if k not in old}, **old}
    renamed = set(LEGACY_FIELDS.values())
    out["certificate"] = {**{k: v for k, v in new["certificate"].items()
                             if k not in old["certificate"] and k not in renamed}, **old["certificate"],
                          **CHANGED_SINCE}
    return out


_FILE = json.loads((Path(__file__).with_name("fixtures") / "info_before_issue21.json").read_text())
OLD_INFO = {**_FILE, "parameters": _brought_up_to_date(_FILE["parameters"])}
OLD_CERT = OLD_INFO["parameters"]["certificate"]


def test_the_fixture_is_old_style():
    assert {"f_min", "f_max", "pad_depth"} <= set(_FILE["parameters"]["certificate"])
    assert {"f_min", "f_max", "pad_depth"} <= set(OLD_CERT)
    assert not {"squeeze_min", "squeeze_max", "pad_penetration"} & set(OLD_CERT)
    # the two f_min of the old file: the squeeze's 3 N beside the internal-force QP's 1 N
    assert (OLD_CERT["f_min"], OLD_INFO["parameters"]["f_min"]) == (3.0, 1.0)


def test_generate_config_reads_an_old_certificate_dict():
    config = GenerateConfig(certificate=OLD_CERT)
    assert config.certificate == GenerateConfig().certificate
    cert = config.certificate
    assert (cert.squeeze_min, cert.squeeze_max, cert.pad_penetration) == (3.0, 15.0, (0.0032, 0.0068))
    assert config.parameters() == GenerateConfig().parameters()


def test_an_old_gate_name_is_mapped():
    old = {**OLD_CERT, "gates": [*OLD_CERT["gates"], "pad_depth"]}
    assert "pad_penetration" in GenerateConfig(certificate=old).certificate.gates
    with pytest.raises(InvalidArgumentError, match="pad_depth.*valid choices: .*pad_penetration"):
        CertificateConfig(gates=("pad_depth",))  # the constructor takes today's names only


def test_both_names_or_an_unknown_name_are_refused():
    with pytest.raises(InvalidArgumentError, match="both 'f_min'.*and 'squeeze_min'"):
        CertificateConfig.from_parameters({**OLD_CERT, "squeeze_min": 3.0})
    with pytest.raises(InvalidArgumentError, match=r"unknown certificate field\(s\) \['f_mid'\]; "
                                                   r"valid fields: .*squeeze_max"):
        CertificateConfig.from_parameters({"f_mid": 2.0})


def test_current_parameters_renames_only():
    new = current_parameters(OLD_CERT)
    assert new == GenerateConfig().certificate.parameters()
    assert current_parameters(new) == new


def test_an_old_dataset_resumes_and_a_changed_value_is_still_refused(tmp_path):
    from dexgrasp_dataset.run.generation import _info

    (tmp_path / "meta").mkdir()
    (tmp_path / "meta" / "info.json").write_text(json.dumps(OLD_INFO))
    write_info(tmp_path, _info(GenerateConfig(), ["sugar_box"]))  # resumes: same thresholds
    stored = read_info(tmp_path)["parameters"]["certificate"]
    assert stored["squeeze_min"] == 3.0 and "f_min" not in stored  # rewritten under today's names

    changed = {**OLD_INFO, "parameters": {**OLD_INFO["parameters"],
                                          "certificate": {**OLD_CERT, "f_min": 2.0}}}
    (tmp_path / "meta" / "info.json").write_text(json.dumps(changed))
    with pytest.raises(InvalidArgumentError, match="other parameters .*certificate.*'squeeze_min': 2.0"):
        write_info(tmp_path, _info(GenerateConfig(), ["sugar_box"]))


def test_the_pyramid_coefficient_has_one_name():
    cert = CertificateConfig()
    assert cert.pyramid_mu == pytest.approx(0.9 * 0.6 / math.sqrt(2.0))  # 0.38: DexGraspBench's cone
    assert cert.inscribed_mu(1.0) == pytest.approx(0.9 / math.sqrt(2.0))
    assert not hasattr(cert, "mu") and not hasattr(cert, "f_min") and not hasattr(cert, "pad_depth")


def test_an_old_trial_file_certificate_reads_under_todays_names():
    from dexgrasp_agents.benchmark.results import TrialResult

    old = {"certified": False, "mu": 0.38, "pad_depths": [0.004, 0.005, 0.006],
           "failed": ["pad_depth"], "warnings": ["wrench"]}
    trial = TrialResult(planner="bilevel", object="sugar_box", category="seen", trial=0,
                        env_seed=0, success=False, plan={"certificate": old})
    cert = trial.certificate
    assert cert["pyramid_mu"] == 0.38 and cert["pad_penetrations"] == [0.004, 0.005, 0.006]
    assert cert["failed"] == ["pad_penetration"] and cert["warnings"] == ["wrench"]
    assert "mu" not in cert and "pad_depths" not in cert
