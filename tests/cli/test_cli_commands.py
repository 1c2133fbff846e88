"""The computing subcommands: ``mountctl stiffness`` and ``mountctl
engine`` on the example TOML files of ``analyses/data/``, run in-process."""

from __future__ import annotations

import csv
import pathlib

import numpy as np
import pytest

import mountctl
from mountctl import cli
from mountctl.io import load_toml

DATA = pathlib.Path(__file__).parents[2] / "analyses" / "data"
MOUNT, RUBBER, ENGINE = (
    str(DATA / f"yim2002_{n}.toml") for n in ("mount", "rubber_mount", "engine")
)


def _rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_example_files_are_the_papers_sets():
    assert load_toml(MOUNT) == mountctl.presets.yim2002_mount()
    assert load_toml(RUBBER) == mountctl.presets.yim2002_rubber_mount()
    assert load_toml(ENGINE) == mountctl.presets.yim2002_engine()


def test_stiffness_writes_a_tidy_csv_in_mm_that_matches_the_library(tmp_path, capsys):
    out, png = tmp_path / "k.csv", tmp_path / "k.png"
    argv = ["stiffness", MOUNT, "--amplitude", "0.1", "2", "--freq", "5:20:4"]
    assert cli.main([*argv, "--harmonics", "3", "--csv", str(out), "--plot", str(png)]) == 0
    rows = _rows(out)
    assert list(rows[0]) == [
        "freq_hz", "amplitude_mm", "stiffness_n_per_mm", "loss_angle_deg", "pressure_kpa",
        "min_pressure_kpa", "cavitation", "model_limits", "stable", "max_multiplier",
    ]  # fmt: skip
    assert len(rows) == 8 and png.stat().st_size > 0
    ref = mountctl.dynamic_stiffness(
        load_toml(MOUNT), np.linspace(5, 20, 4), amplitude=[1e-4, 2e-3], harmonics=3
    )
    k = np.array([float(r["stiffness_n_per_mm"]) for r in rows]).reshape(2, 4)
    np.testing.assert_allclose(k, ref.magnitude / 1e3, rtol=1e-5)
    data = mountctl.io.read_stiffness_csv(out)  # the command's table is a fit's input
    np.testing.assert_allclose(data.pressure.reshape(2, 4), ref.chamber_pressure, rtol=1e-5)
    assert {r["amplitude_mm"] for r in rows} == {"0.1", "2"}
    cav = np.array([r["cavitation"] == "1" for r in rows]).reshape(2, 4)
    assert (cav == ref.cavitation).all() and cav.any()
    err = capsys.readouterr().err
    assert "vapour pressure" in err and f"wrote {out}" in err
    assert not list(tmp_path.glob(".*.tmp"))  # the temporary names were renamed


def test_stiffness_unit_m_scales_amplitude_and_columns(tmp_path):
    out = tmp_path / "k.csv"
    argv = ["stiffness", MOUNT, "--amplitude", "0.001", "--unit", "m", "--freq", "10:10:1"]
    assert cli.main([*argv, "--csv", str(out)]) == 0
    (row,) = _rows(out)
    ref = mountctl.dynamic_stiffness(load_toml(MOUNT), [10.0], amplitude=1e-3)
    assert float(row["amplitude_m"]) == 0.001
    assert float(row["stiffness_n_per_m"]) == pytest.approx(ref.magnitude[0, 0], rel=1e-5)


def test_stiffness_of_a_rubber_mount_is_linear_and_goes_to_stdout(capsys):
    assert cli.main(["stiffness", RUBBER, "--freq", "1:50:3"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "freq_hz,amplitude_mm,stiffness_n_per_mm,loss_angle_deg"
    assert len(lines) == 4
    # hysteretic rubber: loss angle atan(0.077) = 4.40 deg at every frequency
    assert all(float(x.split(",")[3]) == pytest.approx(4.403, abs=1e-2) for x in lines[1:])


def test_engine_writes_csv_and_plot_and_names_the_cavitating_speeds(tmp_path, capsys):
    out, png = tmp_path / "e.csv", tmp_path / "e.png"
    argv = ["engine", MOUNT, ENGINE, "--rpm", "300:500:5", "--csv", str(out)]
    assert cli.main([*argv, "--plot", str(png)]) == 0
    rows = _rows(out)
    assert list(rows[0])[:4] == ["rpm", "frequency_hz", "displacement_mm", "transmitted_force_n"]
    ref = mountctl.engine_response(load_toml(MOUNT), load_toml(ENGINE), np.linspace(300, 500, 5))
    x = np.array([float(r["displacement_mm"]) for r in rows])
    np.testing.assert_allclose(x, ref.displacement * 1e3, rtol=1e-5)
    assert [r["cavitation"] == "1" for r in rows] == ref.cavitation.tolist()
    assert ref.cavitation.any() and "rpm" in capsys.readouterr().err
    assert png.stat().st_size > 0


def test_quiet_silences_the_notes_and_log_lines_not_the_results(tmp_path, capsys):
    out = tmp_path / "k.csv"
    argv = ["stiffness", MOUNT, "--amplitude", "2", "--freq", "5:20:4", "--csv", str(out)]
    assert cli.main([*argv, "--quiet"]) == 0
    assert capsys.readouterr().err == "" and any(r["cavitation"] == "1" for r in _rows(out))
    out = tmp_path / "e.csv"
    argv = ["engine", MOUNT, ENGINE, "--rpm", "300:500:5", "--csv", str(out), "--quiet"]
    assert cli.main(argv) == 0
    assert capsys.readouterr().err == "" and len(_rows(out)) == 5
    assert cli.main(["stiffness", "missing.toml", "--quiet"]) == 1  # errors still print
    assert "missing.toml" in capsys.readouterr().err


@pytest.mark.parametrize("command", ["stiffness", "engine"])
def test_help_shows_examples(command, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main([command, "--help"])
    assert exc.value.code == 0
    text = capsys.readouterr().out
    assert "examples:" in text and f"mountctl {command} analyses/data/" in text


@pytest.mark.parametrize(
    "argv, message",
    [
        (["stiffness", ENGINE], "not a mount"),
        (["engine", MOUNT, MOUNT], "not an engine"),
        (["stiffness", "no-such-file.toml"], "no-such-file.toml"),
        (["stiffness", MOUNT, "--amplitude", "1", "--freq", "0:10:3"], "freq[0] = 0 Hz"),
    ],
)
def test_bad_files_give_one_line_errors(argv, message, capsys):
    assert cli.main(argv) == 1
    err = capsys.readouterr().err.strip()
    assert err.startswith("mountctl: error:") and message in err and "\n" not in err


def test_a_bad_grid_is_a_usage_error(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["stiffness", MOUNT, "--freq", "1:50"])
    assert exc.value.code == 2 and "START:STOP:COUNT" in capsys.readouterr().err


@pytest.mark.parametrize("command", ["stiffness", "engine"])
def test_csv_dash_is_standard_output_beside_a_figure(command, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    files = [RUBBER] if command == "stiffness" else [RUBBER, ENGINE]
    grid = ["--freq", "1:50:3"] if command == "stiffness" else ["--rpm", "500:3000:3"]
    png = tmp_path / "k.png"
    assert cli.main([command, *files, *grid, "--csv", "-", "--plot", str(png)]) == 0
    out, err = capsys.readouterr()
    assert len(out.splitlines()) == 4 and png.exists()  # header and three rows on stdout
    assert not (tmp_path / "-").exists() and "wrote -" not in err and f"wrote {png}" in err
