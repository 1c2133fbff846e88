"""The powertrain analysis script, the registered study, and the plots."""

import importlib.util
import json
import math
import pathlib

import matplotlib.pyplot as plt
import numpy as np
import pytest

import mountctl
from mountctl.powertrain import energy_plot, forced_response_plot, yim2002_powertrain

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "analyses" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_powertrain_script_headline(tmp_path):
    data = _load("powertrain").main(["--out", str(tmp_path), "--n-rpm", "12"])
    plt.close("all")
    # each of the three mounts carries Table 3's 75 kg, so the heave mode on rubber mounts is
    # the paper's single-mount resonance sqrt(393 N/mm / 75 kg) / 2 pi
    np.testing.assert_allclose(data["static_load_kg"], 75.0, rtol=1e-12)
    assert data["heave_hz"] == pytest.approx(math.sqrt(393e3 / 75.0) / (2 * math.pi), rel=1e-9)
    assert data["heave_hz"] == pytest.approx(11.52, abs=0.005)
    assert data["reciprocating_mass_kg"] == pytest.approx(1.67, abs=0.005)
    assert (tmp_path / "powertrain_energy.png").exists()
    assert (tmp_path / "powertrain_mount_force.png").exists()


def test_registered_study_summary(tmp_path):
    from mountctl.registry import run_all

    ctx = run_all(tmp_path, quick=True, only=["powertrain"], progress=False)
    plt.close("all")
    summary = json.loads((tmp_path / "summary.json").read_text())["powertrain"]
    f = summary["frequencies_hz"]
    assert len(f) == 6 and f == sorted(f)
    e = summary["energy_fraction_max"]
    assert len(e) == 6 and all(1 / 6 <= v <= 1 + 1e-12 for v in e)
    ref = yim2002_powertrain().modes()
    np.testing.assert_allclose(f, ref.frequencies)
    assert "torque roll axis" in (tmp_path / "report.md").read_text()
    assert ctx.summary["powertrain"]["static_load_per_mount_kg"] == pytest.approx([75.0] * 3)


def test_plots_return_axes():
    pt = yim2002_powertrain("rubber")
    ax = energy_plot(pt.modes(), title="rubber")
    assert len(ax.patches) == 36
    res = pt.forced_response(np.linspace(200, 3000, 8))
    ax2 = forced_response_plot(res)
    assert len(ax2.lines) == 3
    ax3 = forced_response_plot(res, quantity="acceleration", coordinate="ry")
    assert ax3.get_ylabel().startswith("|ry|")
    with pytest.raises(ValueError, match="quantity"):
        forced_response_plot(res, quantity="phase")
    with pytest.raises(ValueError, match="order"):
        forced_response_plot(res, order=3)
    plt.close("all")


def test_preset_stub_builds_the_powertrain():
    pt = mountctl.presets.yim2002_powertrain()
    assert pt.mass == 225.0 and pt.frequency_dependent
    assert pt.crank_train.reciprocating_mass == pytest.approx(1.668, abs=1e-3)


def test_powertrain_package_doctest():
    import doctest

    import mountctl.powertrain

    res = doctest.testmod(mountctl.powertrain)
    assert res.attempted > 0 and res.failed == 0
