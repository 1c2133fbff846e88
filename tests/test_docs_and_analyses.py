import doctest
import importlib.util
import pathlib

import pytest

import mountctl

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "analyses" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_package_doctest():
    res = doctest.testmod(mountctl)
    assert res.attempted > 0 and res.failed == 0


def test_linear_mount_script(tmp_path):
    data = _load("linear_mount").main(["--out", str(tmp_path), "--n-freq", "20"])
    assert data["fluid_resonance_hz"] == pytest.approx(11.11, abs=0.01)
    assert (tmp_path / "linear_mount.png").exists()


def test_nonlinear_mount_script(tmp_path):
    data = _load("nonlinear_mount").main(
        ["--out", str(tmp_path), "--n-rpm", "60", "--n-freq", "20"]
    )
    h = data["headline"]
    # the paper's headline: near 300 rpm the hydraulic mount lowers both
    assert h["hydraulic_displacement_m"] < 0.6 * h["rubber_displacement_m"]
    assert h["hydraulic_force_n"] < 0.7 * h["rubber_force_n"]
    assert (tmp_path / "fig5_6.png").exists() and (tmp_path / "fig7_8.png").exists()


def test_nonlinear_study_quick(tmp_path):
    import json

    from mountctl import cli

    assert (
        cli.main(["reproduce", "--out", str(tmp_path), "--quick", "--only", "nonlinear_mount"])
        == 0
    )
    s = json.loads((tmp_path / "summary.json").read_text())
    er = s["engine_response"]
    assert er["at_300rpm"]["hydraulic"]["force_n"] < er["at_300rpm"]["rubber"]["force_n"]
    assert er["crossover_rpm"] > 300
    assert er["rubber_peak_rpm"] < er["hydraulic_peak_rpm"]
    ds = s["dynamic_stiffness"]
    assert ds["amplitudes_m"] == [0.0001, 0.0005, 0.001, 0.002]
    assert len(ds["peak_loss_angle_deg"]) == 4
    # the loss peak falls and flattens with amplitude (C_e grows with X_c omega)
    assert ds["peak_loss_angle_deg"] == sorted(ds["peak_loss_angle_deg"], reverse=True)
    assert 5 <= min(ds["peak_loss_frequency_hz"]) and max(ds["peak_loss_frequency_hz"]) <= 15


def test_readme_examples_run(tmp_path, monkeypatch):
    import re

    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    for code in blocks:
        exec(compile(code, "README.md", "exec"), namespace)
    assert (tmp_path / "stiffness.png").exists()
