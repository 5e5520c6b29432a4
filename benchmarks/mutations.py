"""Break one core guard in a scratch copy of the repository and run the tests that should notice.

    python benchmarks/mutations.py --list
    python benchmarks/mutations.py certificate [--keep] [--all-failures] [--tests T ...]

For the named mutation: ``git worktree add --detach`` of HEAD in a temporary folder, the
mutation applied there (its text must occur exactly once, so a mutation that no longer matches
the code fails loudly instead of testing nothing), and ``pytest`` on the mutation's test files
with that copy's packages first on the path (this checkout and its venv are not touched).
Exit status 0 when some test failed (the guard is guarded), 1 when every test passed (the
mutation survived), 2 when the mutation does not apply. docs/testing.md lists what each
mutation is and which test catches it.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

REFINE_NOOP = '''

def _noop_results(q0s, surface, kinematics, config, table_height, spheres):
    q0s = _check_q(np.atleast_2d(q0s), "q0s", kinematics.hand.nq)
    _, judge = row_models(surface, kinematics, config, table_height, spheres)
    return [result_of(q, SolveOutcome(q, 0, "no-op", 0), judge, config, 0.0) for q in q0s]


def refine(q0, surface, kinematics, config=RefineConfig(), *, table_height=0.0, spheres=None):
    return _noop_results(q0, surface, kinematics, config, table_height, spheres)[0]


def refine_batch(q0s, surface, kinematics, config=RefineConfig(), *, table_height=0.0,
                 spheres=None, sqp=True):
    return _noop_results(q0s, surface, kinematics, config, table_height, spheres)
'''

MUTATIONS: dict[str, tuple[str, str, str, str, list[str]]] = {
    # name: (what it breaks, file, old text, new text, test paths)
    "certificate": (
        "every plan certified, whatever its checks found",
        "dexgrasp_env/certificate/certify.py", "certified=not failed,", "certified=True,",
        ["tests/certificate", "tests/dataset/test_dataset_certified_records.py"]),
    "lift": (
        "lift success without the object rising with the wrist",
        "dexgrasp_env/execution/lift.py",
        "success = (wrist_rise > 0 and rise >= config.lift_ratio * wrist_rise",
        "success = (wrist_rise > 0",
        ["tests/sim/test_sim_execution.py", "tests/env/test_env_outcomes.py"]),
    "lift_any": (
        "lift success whenever the wrist rose",
        "dexgrasp_env/execution/lift.py",
        "success = (wrist_rise > 0 and rise >= config.lift_ratio * wrist_rise\n"
        "                   and not physics.object_table_contact() and all(finger_contact.values()))",
        "success = wrist_rise > 0",
        ["tests/sim/test_sim_execution.py", "tests/env/test_env_outcomes.py"]),
    "squeeze": (
        "no squeeze: the finger targets stay at the planned q",
        "dexgrasp_env/execution/squeeze.py",
        "out[cols] += gain_kp / kp[cols] *", "out[cols] += 0.0 * gain_kp / kp[cols] *",
        ["tests/sim/test_sim_squeeze_forces.py"]),
    "wrench": (
        "the exhaustive wrench filter runs at 3x the friction asked for",
        "dexgrasp_env/grasp/triplets.py",
        "    mu = check_mu(mu)\n    found", "    mu = 3.0 * check_mu(mu)\n    found",
        ["tests/grasp/test_grasp_triplets.py"]),
    "refine": (
        "the bilevel refinement a no-op (each seed judged as it is)",
        "agents/planners/bilevel/refine.py",
        '__all__ = ["RefineConfig"', REFINE_NOOP + '\n\n__all__ = ["RefineConfig"',
        ["tests/agents/bilevel/test_refine_solve.py", "tests/agents/planner"]),
    "bench_count": (
        "the benchmark worker marks every executed trial a success",
        "agents/benchmark/worker.py",
        'success=bool(info["is_success"]) and not diverged', "success=True",
        ["tests/bench"]),
    "cvae": (
        "the CVAE sampler returns random points of the cloud",
        "agents/models/cvae.py",
        "pts = self.decode(feat.repeat_interleave(n, 0), z.reshape(b * n, d)).view(b, n * 3, 3)",
        "pts = local[:, torch.randint(local.shape[1], (n * 3,))]",
        ["tests/agents/test_cvae_sampler_quality.py", "tests/agents/test_cvae_model.py"]),
    "ik_filter": (
        "the IK filter keeps solutions whose pads missed their targets",
        "dataset/pipeline/ik_filter.py",
        "ok, pads = self._cheap_checks(q32, targets[todo])",
        "ok, pads = np.ones(len(todo), bool), self.pads(q32)",
        ["tests/dataset/test_dataset_reach.py", "tests/dataset/test_dataset_generate.py"]),
}

PACKAGES = {"dexgrasp_env": "dexgrasp_env", "dexgrasp_dataset": "dataset",
            "dexgrasp_agents": "agents"}


def run(name: str, keep: bool, all_failures: bool, tests: list[str] | None) -> int:
    what, path, old, new, default_tests = MUTATIONS[name]
    tmp = Path(tempfile.mkdtemp(prefix=f"mutation-{name}-"))
    copy = tmp / "repo"
    subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "-q", str(copy), "HEAD"],
                   check=True)
    try:
        target = copy / path
        text = target.read_text()
        if text.count(old) != 1:
            print(f"{name}: the text to mutate occurs {text.count(old)} times in {path} "
                  "(expected once): update benchmarks/mutations.py", file=sys.stderr)
            return 2
        target.write_text(text.replace(old, new))
        links = tmp / "packages"  # the copy's packages, found before the editable install's
        links.mkdir()
        for package, folder in PACKAGES.items():
            (links / package).symlink_to(copy / folder)
        env = {**os.environ, "PYTHONPATH": os.pathsep.join(
            [str(links), *filter(None, [os.environ.get("PYTHONPATH")])])}
        print(f"{name}: {what} ({path}); pytest in {copy}", flush=True)
        cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
               *([] if all_failures else ["-x"]), *(tests or default_tests)]
        done = subprocess.run(cmd, cwd=copy, env=env)
        caught = done.returncode == 1
        print(f"{name}: {'caught' if caught else 'SURVIVED' if done.returncode == 0 else 'error'}")
        return 0 if caught else 1
    finally:
        if not keep:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(copy)],
                           check=False)
            shutil.rmtree(tmp, ignore_errors=True)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("name", nargs="?", choices=sorted(MUTATIONS))
    p.add_argument("--list", action="store_true", help="print the mutations and exit")
    p.add_argument("--keep", action="store_true", help="keep the mutated worktree")
    p.add_argument("--all-failures", action="store_true", help="run on past the first failure")
    p.add_argument("--tests", nargs="+", help="test paths instead of the mutation's own")
    a = p.parse_args()
    if a.list or not a.name:
        for key, (what, path, *_rest, tests) in MUTATIONS.items():
            print(f"{key:<12} {what} ({path}); tests: {' '.join(tests)}")
        return
    sys.exit(run(a.name, a.keep, a.all_failures, a.tests))


if __name__ == "__main__":
    main()
