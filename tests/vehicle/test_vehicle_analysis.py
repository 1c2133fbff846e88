"""The vehicle analysis script and the vehicle study's parts (paper Figs. 9-10)."""

import dataclasses
import importlib.util
import pathlib

import matplotlib.pyplot as plt
import numpy as np
import pytest

import mountctl
from mountctl import road, vehicle
from mountctl.studies import vehicle as study
from mountctl.studies.registry import analyses

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_vehicle_script_reproduces_the_papers_conclusion(tmp_path):
    spec = importlib.util.spec_from_file_location("vehicle", ROOT / "analyses" / "vehicle.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    res = script.main(["--out", str(tmp_path), "--duration", "6"])
    plt.close("all")
    assert isinstance(res, study.RoughRoadResult) and res.duration == 6.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.rpm = 0.0
    h, r = res.stats["hydraulic"], res.stats["rubber"]
    # the paper: smaller engine and body accelerations with the hydraulic mount
    assert h.a_engine_rms < r.a_engine_rms
    assert h.a_body_rms < 0.97 * r.a_body_rms
    assert h.a_body_wk < 0.97 * r.a_body_wk
    for name in ("vehicle_fig9_engine_acceleration.png", "vehicle_fig10_body_acceleration.png"):
        assert (tmp_path / name).exists()


def test_study_frequency_domain_parts():
    cc = study.compute_class_c(np.linspace(0.05, 40.0, 400))
    assert cc.hydraulic.a_engine_rms < cc.rubber.a_engine_rms
    assert cc.hydraulic.a_body_wk < cc.rubber.a_body_wk
    tr = study.compute_transfers(np.logspace(-1.5, 1.5, 50))
    t = tr.rubber["engine_force_to_body_force"]
    assert t.magnitude[0] == pytest.approx(1.0, rel=0.01)  # 0.03 Hz: quasi-static


def test_quarter_car_harmonic_balance_on_a_heavy_body_is_the_rigid_base():
    # a body a million times heavier than the engine does not move: the engine on the quarter
    # car is the engine on a rigid base (eq. 9), whose harmonic balance is engine_response
    eng, hyd = mountctl.presets.yim2002_engine(), mountctl.presets.yim2002_mount()
    heavy = dataclasses.replace(vehicle.default_quarter_car(), sprung_mass=1e8)
    rpm = np.array([250.0, 330.0, 400.0, 500.0])
    z = study.quarter_car_hb(heavy, eng, hyd, rpm)
    ref = mountctl.engine_response(hyd, eng, rpm).displacement
    np.testing.assert_allclose(z, ref, rtol=1e-5)


def test_study_is_registered():
    assert "vehicle" in [a.name for a in analyses()]


def test_vehicle_plots_return_axes():
    eng, mnt = mountctl.presets.yim2002_engine(), mountctl.presets.yim2002_rubber_mount()
    sys = vehicle.quarter_car(300.0, 40.0, 24e3, 1800.0, 200e3, engine=eng, mount=mnt)
    t = np.arange(0.0, 2.0, 1e-3)
    res = vehicle.simulate_linear(sys, t, road=road.road_inputs(road.Bump(0.02, 0.5), t, 8.0))
    tr = vehicle.frequency_response(sys, "f_engine", "f_mount", np.logspace(0, 2, 20))
    ru = vehicle.run_up(sys, eng, 300.0, 400.0, 3.0)
    axes = [
        vehicle.plots.transfer_plot(tr, label="rubber"),
        vehicle.plots.transmissibility_plot(tr),
        vehicle.plots.time_response_plot(res, "a_body"),
        vehicle.plots.spectrum_plot(res, "a_body"),
        vehicle.plots.run_up_plot(ru, "z_engine"),
        vehicle.plots.weighting_plot(),
    ]
    two = vehicle.plots.transfer_plot(tr, phase=True)
    assert len(two) == 2
    assert all(hasattr(ax, "plot") for ax in axes)
    plt.close("all")
