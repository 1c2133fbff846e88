import json
import subprocess
import sys

import pytest

from mountctl import cli


def test_reproduce_quick_linear(tmp_path):
    assert (
        cli.main(["reproduce", "--out", str(tmp_path), "--quick", "--only", "linear_mount"]) == 0
    )
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["mount"]["equivalent_fluid_mass_kg"] == pytest.approx(22.57, abs=0.01)
    assert s["mount"]["fluid_resonance_hz"] == pytest.approx(11.11, abs=0.01)
    assert s["mount"]["static_stiffness_n_per_m"] == 393e3
    assert s["mount"]["high_frequency_stiffness_n_per_m"] == 503e3
    assert (tmp_path / "linear_dynamic_stiffness.png").stat().st_size > 1000
    assert "linear_dynamic_stiffness.png" in (tmp_path / "report.md").read_text()


def test_bad_arguments_give_one_line_errors(tmp_path, capsys):
    with pytest.raises(SystemExit) as info:
        cli.main(["reproduce"])
    err = capsys.readouterr().err
    assert info.value.code != 0 and "Traceback" not in err and "--out" in err
    assert cli.main(["reproduce", "--out", str(tmp_path / "o"), "--only", "nosuch"]) == 1
    err = capsys.readouterr().err
    assert "Traceback" not in err and err.strip().count("\n") == 0 and "nosuch" in err


def test_help_lists_subcommands(capsys):
    with pytest.raises(SystemExit) as info:
        cli.main(["--help"])
    out = capsys.readouterr().out
    assert info.value.code == 0 and "reproduce" in out and "list" in out


def test_version_answers_without_loading_the_numerics():
    code = (
        "import sys; from mountctl.cli import main; main(['--version']); "
        "print('numpy' in sys.modules, 'control' in sys.modules)"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.split() == ["mountctl", "0.1.0", "False", "False"]
