"""The console scripts' flags (docs/cli.md, "Flags"): every argument has help text, ``--help``
shows every default, one name and one meaning per concept across the tools, and the choice lists
come from the registries."""

from __future__ import annotations

import argparse
import importlib
import tomllib
from pathlib import Path

import pytest

from dexgrasp_env.cli import HelpFormatter, hand_choices, protocol_choices

ROOT = Path(__file__).resolve().parents[1]

# concept -> (the one flag every tool spells it with, spellings no tool may use for it)
CONCEPTS = {
    "no progress bar": ("--no-progress", {"--quiet", "-q", "--silent", "--no-bar"}),
    "points per cloud": ("--points", {"--n-points", "--num-points", "--npoints", "--n-pts"}),
    "whether the planner is told the object's mass (assumed | known)": ("--object-mass", set()),
    "mass (kg) of the simulated object": ("--mass-kg", {"--mass", "--object-mass-kg", "--kg"}),
    "camera clouds per rest pose (K)": ("--camera-clouds", {"--k", "-k", "--clouds"}),
    "evaluation protocol": ("--protocol", {"--test"}),
    "physics preset": ("--physics", {"--physics-preset", "--preset-physics"}),
    "observed cloud (cameras | surface)": ("--point-cloud", {"--cloud", "--cloud-mode",
                                                              "--point-cloud-mode"}),
    "point noise std (m)": ("--point-noise", {"--noise", "--noise-std"}),
    "worker processes": ("--workers", {"--jobs", "-j", "--num-workers", "--processes"}),
    "worker pool": ("--backend", {"--pool"}),
    "seed": ("--seed", {"--random-seed"}),
    "output folder or file": ("--out", {"--output", "--out-dir", "-o"}),
    "no rendered images": ("--no-render", {"--no-images"}),
    "the hand": ("--hand", {"--hand-name", "--hand-source"}),
}


def _registry_choices() -> dict[str, tuple[str, ...]]:
    """Flags whose valid values are known -> the registry they must come from."""
    from dexgrasp_agents.benchmark.runner import OBJECT_MASS
    from dexgrasp_agents.models.config import PRESETS
    from dexgrasp_agents.robot.factory import ROBOTS
    from dexgrasp_dataset.run.pool import BACKENDS
    from dexgrasp_env.env.config import POINT_CLOUD_MODES
    from dexgrasp_env.sim.presets import PHYSICS_PRESETS

    return {"--protocol": protocol_choices(), "--hand": hand_choices(), "--physics": tuple(PHYSICS_PRESETS),
            "--point-cloud": tuple(POINT_CLOUD_MODES), "--backend": tuple(BACKENDS),
            "--object-mass": tuple(OBJECT_MASS), "--robot": tuple(ROBOTS),
            "--preset": tuple(sorted(PRESETS))}


def _parsers() -> list[tuple[str, argparse.ArgumentParser]]:
    """(``prog [command]``, parser) for every console script of pyproject.toml and every one of
    its sub-commands."""
    scripts = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]
    out = []

    def walk(name: str, parser: argparse.ArgumentParser) -> None:
        out.append((name, parser))
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                for command, sub in action.choices.items():
                    walk(f"{name} {command}", sub)

    for prog, target in sorted(scripts.items()):
        module = importlib.import_module(target.split(":")[0])
        walk(prog, module.build_parser())
    return out


PARSERS = _parsers()


def _arguments(parser: argparse.ArgumentParser) -> list[argparse.Action]:
    return [a for a in parser._actions if not isinstance(a, argparse._HelpAction)]


def _flag(action: argparse.Action) -> str | None:
    """The action's long option (its name in this module's tables), None for a positional."""
    longs = [s for s in action.option_strings if s.startswith("--")]
    return longs[0] if longs else None


def _meaning(action: argparse.Action) -> tuple:
    """What a flag's value is: the kind of action, the value type and the valid choices."""
    choices = tuple(action.choices) if action.choices is not None else None
    return type(action).__name__, getattr(action.type, "__name__", action.type), choices


def test_every_console_script_and_command_is_covered():
    names = {name for name, _ in PARSERS}
    assert {"dexgrasp-bench", "dexgrasp-plan", "dexgrasp-dataset generate", "dexgrasp-dataset validate",
            "dexgrasp-dataset add-camera-clouds", "dexgrasp-train cvae"} <= names


@pytest.mark.parametrize("name, parser", PARSERS, ids=[n for n, _ in PARSERS])
def test_every_argument_has_help(name, parser):
    missing = [a.option_strings or a.dest for a in _arguments(parser) if not (a.help or "").strip()]
    assert not missing, f"{name}: arguments without help text: {missing}"


@pytest.mark.parametrize("name, parser", PARSERS, ids=[n for n, _ in PARSERS])
def test_help_shows_every_default(name, parser):
    """A default that is a value appears as ``(default: X)``; an optional flag whose default is
    None says in its help what leaving it out means."""
    assert parser.formatter_class is HelpFormatter, name
    text = " ".join(parser.format_help().split())
    for a in _arguments(parser):
        if not a.option_strings or a.required or isinstance(a.default, bool):
            continue
        if a.default is None:
            assert "default" in a.help, f"{name} {_flag(a)}: say what omitting it means"
        else:
            assert f"(default: {a.default})" in text, f"{name} {_flag(a)}: default not shown"


def test_one_name_per_concept():
    used = {}
    for name, parser in PARSERS:
        for a in _arguments(parser):
            for option in a.option_strings:
                used.setdefault(option, []).append(name)
    for concept, (flag, others) in CONCEPTS.items():
        assert flag in used, f"{concept}: no tool has {flag} (update the table)"
        wrong = {o: used[o] for o in others if o in used}
        assert not wrong, f"{concept} is spelled {flag}; these tools spell it otherwise: {wrong}"


def test_one_meaning_per_flag():
    """A flag that several tools (or commands) have takes the same kind of value in each."""
    meanings: dict[str, dict[tuple, list[str]]] = {}
    for name, parser in PARSERS:
        for a in _arguments(parser):
            if _flag(a):
                meanings.setdefault(_flag(a), {}).setdefault(_meaning(a), []).append(name)
    clashes = {flag: m for flag, m in meanings.items() if len(m) > 1}
    assert not clashes, f"one flag, several meanings: {clashes}"


def test_known_values_are_choices_from_the_registries():
    registry = _registry_choices()
    seen = set()
    for name, parser in PARSERS:
        for a in _arguments(parser):
            if _flag(a) in registry:
                seen.add(_flag(a))
                assert a.choices is not None and tuple(a.choices) == registry[_flag(a)], \
                    f"{name} {_flag(a)}: choices {a.choices} != {registry[_flag(a)]}"
    assert seen == set(registry)


def test_a_value_outside_the_choices_is_one_line_and_exit_2(capsys):
    from dexgrasp_dataset.run.cli import main

    assert main(["validate", "somewhere", "--out", "x.parquet", "--protocol", "shake"]) == 2
    err = capsys.readouterr().err
    assert err == ("dexgrasp-dataset: error: argument --protocol: unknown value 'shake'; valid "
                   f"choices: {', '.join(protocol_choices())} (see dexgrasp-dataset validate "
                   "--help)\n")
