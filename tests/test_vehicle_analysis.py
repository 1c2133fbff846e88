"""The vehicle analysis script and the registered study (paper Figs. 9-10)."""

import importlib.util
import json
import pathlib

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "analyses" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_vehicle_script_reproduces_the_papers_conclusion(tmp_path):
    data = _load("vehicle").main(["--out", str(tmp_path), "--duration", "6"])
    h, r = data["stats"]["hydraulic"], data["stats"]["rubber"]
    # the paper: smaller engine and body accelerations with the hydraulic mount
    assert h["engine_rms"] < r["engine_rms"]
    assert h["body_rms"] < 0.97 * r["body_rms"]
    assert h["body_wk"] < 0.97 * r["body_wk"]
    assert (tmp_path / "vehicle_fig9.png").exists() and (tmp_path / "vehicle_fig10.png").exists()


def test_study_frequency_domain_parts():
    from mountctl.studies import vehicle as study

    cc = study.compute_class_c(np.linspace(0.05, 40.0, 400))
    assert cc["hydraulic"]["a_engine_rms"] < cc["rubber"]["a_engine_rms"]
    assert cc["hydraulic"]["a_body_wk"] < cc["rubber"]["a_body_wk"]
    tr = study.compute_transfers(np.logspace(-1.5, 1.5, 50))
    t = tr["rubber"]["engine_force_to_body_force"]
    assert t.magnitude[0] == pytest.approx(1.0, rel=0.01)  # 0.03 Hz: quasi-static


def test_study_is_registered():
    from mountctl.registry import analyses

    assert "vehicle" in [a.name for a in analyses()]


@pytest.mark.slow
def test_quick_study_writes_the_summary_keys(tmp_path):
    from mountctl.registry import run_all

    run_all(tmp_path, quick=True, only=["vehicle"], progress=False)
    summary = json.loads((tmp_path / "summary.json").read_text())["vehicle"]
    for key in (
        "engine_acceleration_rms_m_s2",
        "body_acceleration_rms_m_s2",
        "body_wk_rms_m_s2",
    ):
        assert set(summary[key]) == {"hydraulic", "rubber"}
    assert summary["body_wk_rms_m_s2"]["hydraulic"] < summary["body_wk_rms_m_s2"]["rubber"]
    assert (tmp_path / "vehicle_fig9_engine_acceleration.png").exists()


def test_vehicle_plots_return_axes():
    import matplotlib.pyplot as plt

    import mountctl
    from mountctl import road, vehicle

    eng, mnt = mountctl.presets.yim2002_engine(), mountctl.presets.yim2002_rubber_mount()
    sys = vehicle.quarter_car(300.0, 40.0, 24e3, 1800.0, 200e3, engine=eng, mount=mnt)
    t = np.arange(0.0, 2.0, 1e-3)
    res = vehicle.simulate_linear(sys, t, road=road.road_inputs(road.Bump(0.02, 0.5), t, 8.0))
    tr = vehicle.transfer_function(sys, "f_engine", "f_mount", np.logspace(0, 2, 20))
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
