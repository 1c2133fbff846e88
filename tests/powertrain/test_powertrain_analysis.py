"""The powertrain analysis script, and the powertrain plots."""

import dataclasses
import importlib.util
import math
import pathlib

import matplotlib.pyplot as plt
import numpy as np
import pytest

import mountctl
from mountctl.powertrain import (
    energy_plot,
    modes,
    order_response,
    order_response_plot,
    yim2002_powertrain,
)
from mountctl.studies import powertrain as study

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_powertrain_script_headline(tmp_path, capsys):
    spec = importlib.util.spec_from_file_location("pt", ROOT / "analyses" / "powertrain.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    res = script.main(["--out", str(tmp_path), "--n-rpm", "12", "--amplitude-mm", "0"])
    plt.close("all")
    assert isinstance(res, study.PowertrainStudyResult) and res.response_hb is None
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.rpm = None
    # each of the three mounts carries Table 3's 75 kg, so the heave mode on rubber mounts is
    # the paper's single-mount resonance sqrt(393 N/mm / 75 kg) / 2 pi
    np.testing.assert_allclose(res.static_load_kg, 75.0, rtol=1e-12)
    m = res.rubber.modes
    heave = float(m.frequencies[m.dominant.index("z")])
    assert heave == pytest.approx(math.sqrt(393e3 / 75.0) / (2 * math.pi), rel=1e-9)
    assert res.reciprocating_mass == pytest.approx(1.67, abs=0.005)
    assert "torque roll axis" in capsys.readouterr().out
    assert "hydraulic_hb" not in study.summary(res)["powertrain.peak_axial_mount_force_order2_n"]
    for name in study.FIGURES:
        assert (tmp_path / name).exists()


def test_plots_return_axes():
    pt = yim2002_powertrain("rubber")
    ax = energy_plot(modes(pt), title="rubber")
    assert len(ax.patches) == 36
    res = order_response(pt, np.linspace(200, 3000, 8))
    ax2 = order_response_plot(res)
    assert len(ax2.lines) == 3
    ax3 = order_response_plot(res, quantity="acceleration", coordinate="ry")
    assert ax3.get_ylabel().startswith("|ry|")
    with pytest.raises(ValueError, match="quantity"):
        order_response_plot(res, quantity="phase")
    with pytest.raises(ValueError, match="order"):
        order_response_plot(res, order=3)
    plt.close("all")


def test_preset_facade_builds_the_powertrain():
    pt = mountctl.presets.yim2002_powertrain()
    assert pt.mass == 225.0 and pt.frequency_dependent
