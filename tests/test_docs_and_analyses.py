"""The README examples, and the linear and nonlinear mount scripts of ``analyses/``."""

import dataclasses
import importlib.util
import pathlib
import re

import matplotlib.pyplot as plt
import pytest

from mountctl.studies import linear_mount, nonlinear_mount

ROOT = pathlib.Path(__file__).resolve().parents[1]


def load_script(name):
    """The module of ``analyses/<name>.py``."""
    spec = importlib.util.spec_from_file_location(name, ROOT / "analyses" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_linear_mount_script(tmp_path, capsys):
    res = load_script("linear_mount").main(["--out", str(tmp_path), "--n-freq", "20"])
    plt.close("all")
    assert isinstance(res, linear_mount.LinearMountResult)
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.freq = None
    assert res.mount.fluid_resonance_hz == pytest.approx(11.11, abs=0.01)
    assert res.equivalent_fluid_mass == pytest.approx(22.57, abs=0.01)
    # the paper's c = 0.24 N s/m overdamps the fluid column; the laminar track does not
    assert res.damping_ratio(res.paper_damping) > 1 > res.damping_ratio(res.laminar_damping)
    assert "equivalent fluid mass" in capsys.readouterr().out
    assert all((tmp_path / f).exists() for f in linear_mount.FIGURES)


def test_nonlinear_mount_script(tmp_path):
    res = load_script("nonlinear_mount").main(
        ["--out", str(tmp_path), "--quick", "--n-rpm", "60", "--n-freq", "20"]
    )
    plt.close("all")
    assert isinstance(res, nonlinear_mount.NonlinearMountResult)
    e, i = res.engine, res.engine.i300
    # the paper's headline: near 300 rpm the hydraulic mount lowers both
    assert e.hydraulic.displacement[i] < 0.6 * e.rubber.displacement[i]
    assert e.hydraulic.transmitted_force[i] < 0.7 * e.rubber.transmitted_force[i]
    # the one-term method is within 1 % of the multi-harmonic answer (Figs. 5-8)
    assert e.one_term_error.max() < 0.01 and res.stiffness.error.max() < 0.01
    assert all((tmp_path / f).exists() for f in nonlinear_mount.FIGURES)


def test_readme_examples_run(tmp_path, monkeypatch):
    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    for code in blocks:
        exec(compile(code, "README.md", "exec"), namespace)
    assert (tmp_path / "stiffness.png").exists()
