"""What the design commands say when the input is wrong: one line naming the file, the key
and what is expected; a sweep whose loss peaks all fall outside the band fails and says so;
a value in mm is warned once, not once per design."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from mountctl.cli import main
from mountctl.cli import sweep as sweep_command

DATA = Path(__file__).resolve().parents[2] / "analyses" / "data"
MOUNT = DATA / "yim2002_mount.toml"

SWEEP = f"""initial = "{MOUNT.as_posix()}"
[design]
track_length = [0.10, 0.15]
k_bulge = [90e3, 130e3]
[sweep]
method = "grid"
n = 3
amplitude = AMPLITUDE
freq = [4.0, 20.0]
points = 21
"""


def _spec(tmp_path, text, name="spec.toml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _rows(path):
    with path.open(encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


@pytest.mark.filterwarnings("always::UserWarning")  # every repeat shown, to be counted
def test_a_sweep_at_an_amplitude_in_mm_warns_once_and_fails_naming_the_band(tmp_path, capsys):
    """amplitude = 1.0 (1 mm meant, 1 m read): 9 designs, one warning naming the file, every
    loss peak outside the band (the mount is far past its travel): exit 1, the report and
    the error count them."""
    spec = _spec(tmp_path, SWEEP.replace("AMPLITUDE", "1.0"))
    out = tmp_path / "s"
    assert main(["sweep", str(spec), "--out", str(out), "--quiet"]) == 1
    err = capsys.readouterr().err
    warned = [line for line in err.splitlines() if "warning:" in line]
    assert len(warned) == 1 and "spec.toml: [sweep] amplitude = 1.0 m" in warned[0], err
    assert "loss peak outside the band 4-20 Hz" in err and "for 9 of 9 designs" in err
    report = (out / "report.md").read_text(encoding="utf-8")
    assert "for 9 of 9 designs" in report
    rows = _rows(out / "sweep.csv")
    assert {r["peak"] for r in rows} <= {"below the band", "above the band"}
    assert all(r["peak_freq_hz"] == "nan" for r in rows)


def test_a_sweep_csv_has_int_flags_and_inputs_with_units(tmp_path, capsys):
    spec = _spec(tmp_path, SWEEP.replace("AMPLITUDE", "1e-3"))
    out = tmp_path / "s"
    assert main(["sweep", str(spec), "--out", str(out), "--quiet", "--n", "2"]) == 0
    rows = _rows(out / "sweep.csv")
    assert len(rows) == 4  # --n 2 over two fields of a grid: 2**2 designs
    assert {"track_length_m", "k_bulge_n_per_m", "static_stiffness_n_per_m"} <= set(rows[0])
    assert {r["cavitation"] for r in rows} <= {"0", "1"}
    assert {r["peak"] for r in rows} == {"in the band"}
    assert "Failed designs: 0" in (out / "report.md").read_text(encoding="utf-8")


def test_the_help_of_n_says_a_grid_counts_per_field():
    parser = main.__globals__["_parser"]([sweep_command])
    text = parser._subparsers._group_actions[0].choices["sweep"].format_help()
    assert "values per [design] field" in " ".join(text.split())


@pytest.mark.filterwarnings("always::UserWarning")
def test_a_mm_range_of_a_spec_warns_once_naming_the_file(tmp_path, capsys):
    text = SWEEP.replace("AMPLITUDE", "1e-3").replace("[0.10, 0.15]", "[100.0, 150.0]")
    spec = _spec(tmp_path, text)
    main(["sweep", str(spec), "--out", str(tmp_path / "s"), "--quiet"])
    warned = [line for line in capsys.readouterr().err.splitlines() if "warning:" in line]
    assert len(warned) == 1, warned
    assert "spec.toml: [design]: track_length = 100.0 m" in warned[0]
    assert "looks like mm" in warned[0]


def test_a_negative_design_bound_names_the_file_and_the_key(tmp_path, capsys):
    spec = _spec(tmp_path, SWEEP.replace("AMPLITUDE", "1e-3").replace("[90e3", "[-90e3"))
    assert main(["sweep", str(spec), "--out", str(tmp_path / "s")]) == 1
    (line,) = capsys.readouterr().err.splitlines()
    assert "spec.toml: [design] k_bulge[0] = -90000.0 is not a valid k_bulge (> 0 N/m)" in line


def test_a_typo_in_a_target_key_names_the_file_the_target_and_the_keys(tmp_path, capsys):
    body = (
        f'initial = "{MOUNT.as_posix()}"\n[design]\ntrack_length = [0.08, 0.2]\n'
        '[[target]]\nkind = "loss_peak_at"\nfrq = 9.0\n'
    )
    spec = _spec(tmp_path, body)
    assert main(["tune", str(spec), "--out", str(tmp_path / "t")]) == 1
    (line,) = capsys.readouterr().err.splitlines()
    assert str(spec) in line and "[[target]] 1" in line and "LossPeakAt" in line
    assert "has no key 'frq'; did you mean 'freq'?" in line
    assert "valid keys: kind, freq, amplitude, tol" in line and "__init__" not in line


def test_out_pointing_at_a_file_is_one_line_naming_it(tmp_path, capsys):
    spec = _spec(tmp_path, SWEEP.replace("AMPLITUDE", "1e-3"))
    taken = tmp_path / "taken"
    taken.write_text("", encoding="utf-8")
    for command in ("sweep", "tune"):
        if command == "tune":
            spec = _spec(tmp_path, SWEEP.split("[sweep]")[0] + '[[target]]\nkind = "loss_peak_at"'
                         "\nfreq = 9.0\n", "tune.toml")  # fmt: skip
        assert main([command, str(spec), "--out", str(taken / "sub")]) == 1
        (line,) = capsys.readouterr().err.splitlines()
        assert f"--out {taken / 'sub'}: {taken} is a file, not a folder" in line
        assert "Errno" not in line


def test_a_key_outside_any_table_of_a_mount_file_is_called_so(tmp_path, capsys):
    text = "k_rubber = 393e3\n" + MOUNT.read_text(encoding="utf-8")
    path = _spec(tmp_path, text, "mount.toml")
    assert main(["stiffness", str(path), "--freq", "5"]) == 1
    (line,) = capsys.readouterr().err.splitlines()
    assert "'k_rubber' is a key outside any table" in line and "unknown table" not in line
    assert "[hydraulic_mount]" in line and "[rubber_mount]" in line
