"""The vehicle plots name the unit of each output and say that run-up amplitudes are
zero-to-peak (half the peak-to-peak value of each window)."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest

import mountctl
from mountctl import road, vehicle


@pytest.fixture(scope="module")
def runs():
    eng, mnt = mountctl.presets.yim2002_engine(), mountctl.presets.yim2002_rubber_mount()
    qc = vehicle.quarter_car(300.0, 40.0, 24e3, 1800.0, 200e3, engine=eng, mount=mnt)
    t = np.arange(0.0, 1.0, 1e-3)
    res = vehicle.simulate_linear(qc, t, road=road.road_inputs(road.Bump(0.02, 0.5), t, 8.0))
    yield res, vehicle.run_up(qc, eng, 300.0, 400.0, 2.0)
    plt.close("all")


@pytest.mark.parametrize(
    ("output", "scale", "unit", "label"),
    [
        ("z_engine", 1e3, "mm", "amplitude of z_engine (mm, 0-pk)"),
        ("z_engine", 1.0, None, "amplitude of z_engine (m, 0-pk)"),
        ("f_mount", 1.0, None, "amplitude of f_mount (N, 0-pk)"),
        ("f_mount", 1e-3, None, "amplitude of f_mount (0-pk)"),  # scaled: no unit guessed
    ],
)
def test_a_run_up_label_says_unit_and_zero_to_peak(runs, output, scale, unit, label):
    _, ru = runs
    ax = vehicle.plots.run_up_plot(ru, output, scale=scale, unit=unit)
    assert ax.get_ylabel() == label
    np.testing.assert_array_equal(ax.lines[0].get_ydata(), scale * ru.amplitude[output])


@pytest.mark.parametrize(
    ("output", "time_label", "psd_label"),
    [
        ("a_body", "a_body (m/s^2)", "PSD of a_body ((m/s^2)^2/Hz)"),
        ("z_body", "z_body (m)", "PSD of z_body (m^2/Hz)"),
        ("f_tyre", "f_tyre (N)", "PSD of f_tyre (N^2/Hz)"),
        ("suspension_travel", "suspension_travel (m)", "PSD of suspension_travel (m^2/Hz)"),
        ("tyre_deflection", "tyre_deflection (m)", "PSD of tyre_deflection (m^2/Hz)"),
    ],
)
def test_time_and_spectrum_labels_name_the_si_unit(runs, output, time_label, psd_label):
    res, _ = runs
    assert vehicle.plots.time_response_plot(res, output).get_ylabel() == time_label
    assert vehicle.plots.spectrum_plot(res, output).get_ylabel() == psd_label


@pytest.mark.parametrize(
    ("output", "unit"),
    [("pitch_body", "rad"), ("roll_rate_body", "rad/s"), ("pitch_acc_body", "rad/s^2"),
     ("suspension_travel_fl", "m"), ("mount_deflection", "m"), ("v_wheel", "m/s"),
     ("temperature", None)],
)  # fmt: skip
def test_the_unit_of_every_kind_of_vehicle_output(output, unit):
    assert vehicle.plots._unit(output) == unit
