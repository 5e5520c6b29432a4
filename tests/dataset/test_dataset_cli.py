"""The ``dexgrasp-dataset`` command line: stats output, PNG, errors and exit codes."""

from __future__ import annotations

from pathlib import Path

import imageio.v3 as iio

from dexgrasp_dataset.run.cli import main


def test_stats_prints_counts_and_writes_png(tiny_dataset, capsys, tmp_path: Path) -> None:
    out, summary = tiny_dataset
    png = tmp_path / "s.png"
    assert main(["stats", str(out), "--png", str(png)]) == 0
    text = capsys.readouterr().out
    assert "sugar_box" in text and f"{summary.records}" in text and str(png.resolve()) in text
    image = iio.imread(png)
    assert image.ndim == 3 and image.shape[0] > 200 and image.std() > 5


def test_unknown_object_fails_with_exit_code(tmp_path: Path, capsys) -> None:
    code = main(["generate", "--objects", "no_such_thing", "--points", "32", "--rest-poses", "1",
                 "--workers", "1", "--out", str(tmp_path / "o"), "--no-progress"])
    err = capsys.readouterr().err
    assert code == 2 and "no_such_thing" in err and "valid choices" in err  # bad input (docs/cli.md)


def test_bad_parameters_are_rejected(tmp_path: Path, capsys) -> None:
    code = main(["generate", "--points", "4", "--out", str(tmp_path / "o")])
    assert code == 2 and "points must be >= 8" in capsys.readouterr().err
