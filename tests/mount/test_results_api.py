"""Every result: .plot() (its plot twin), .to_csv() (tidy, units in the names), a one-screen
repr, .complex (old names as aliases) and, in frequency, .to_frd() in rad/s."""

import csv
import math
import warnings

import control as ct
import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pytest

from mountctl import mount, vehicle
from mountctl.io.tables import read_stiffness_csv
from mountctl.warnings import ModelValidityWarning

matplotlib.use("Agg")


def _rows(path):
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def hb():
    m = mount.presets.yim2002_mount()
    return mount.dynamic_stiffness(m, np.linspace(2.0, 40.0, 20), amplitude=[1e-4, 2e-3])


def test_dynamic_stiffness_csv_is_tidy_and_read_back(hb, tmp_path):
    path = hb.to_csv(tmp_path / "k.csv")
    rows = _rows(path)
    assert len(rows) == hb.freq.size * hb.amplitude.size
    assert list(rows[0])[:4] == ["freq_hz", "amplitude_mm", "stiffness_n_per_mm", "loss_angle_deg"]
    assert {"min_pressure_kpa", "cavitation"} <= set(rows[0])
    r = rows[hb.freq.size + 3]  # second amplitude, fourth frequency
    assert float(r["amplitude_mm"]) == pytest.approx(2.0)
    assert float(r["stiffness_n_per_mm"]) == pytest.approx(hb.magnitude[1, 3] / 1e3, rel=1e-15)
    assert int(r["cavitation"]) == int(hb.cavitation[1, 3])
    assert not list(tmp_path.glob(".*tmp"))  # the temporary file was moved into place
    lin = mount.dynamic_stiffness(mount.presets.yim2002_mount(), [1.0, 10.0])
    table = read_stiffness_csv(lin.to_csv(tmp_path / "lin.csv"))
    np.testing.assert_allclose(table.magnitude, lin.magnitude[0], rtol=1e-15)


def test_to_frd_in_rad_per_s(hb):
    frds = hb.to_frd()
    assert isinstance(frds, list) and len(frds) == 2
    np.testing.assert_allclose(frds[1].omega, 2 * math.pi * hb.freq)
    np.testing.assert_allclose(np.ravel(frds[1].frdata), hb.complex[1])
    lin = mount.dynamic_stiffness(mount.presets.yim2002_mount(), [1.0, 10.0]).to_frd()
    assert isinstance(lin, ct.FrequencyResponseData)
    assert (lin.input_labels, lin.output_labels) == (["x_top"], ["f_base"])
    t = mount.transmissibility(mount.presets.yim2002_mount(), 75.0, [1.0, 10.0])
    assert np.ravel(t.to_frd().frdata) == pytest.approx(t.complex)


def test_one_screen_reprs(hb):
    t = mount.transmissibility(mount.presets.yim2002_mount(), 75.0, np.linspace(0, 50, 2000))
    for r in (hb, t):
        text = repr(r)
        assert len(text) < 800 and text.count("\n") < 8 and "array" not in text


def test_complex_name_and_aliases(hb):
    assert hb.complex is hb.stiffness
    t = mount.transmissibility(mount.presets.yim2002_mount(), 75.0, [1.0])
    assert t.complex is t.transmissibility
    qc = vehicle.quarter_car(300.0, 40.0, 24e3, 1800.0, 200e3)
    tr = vehicle.frequency_response(qc, "z_road", "a_body", [1.0, 2.0])
    i, o = qc.input_labels.index("z_road"), qc.output_labels.index("a_body")
    h = [qc(2j * math.pi * f)[o, i] for f in (1.0, 2.0)]  # the state space at s = i w
    np.testing.assert_allclose(tr.complex, h, rtol=1e-12)


def test_plots_return_their_axes(hb):
    assert hb.plot() is not None
    t = mount.transmissibility(mount.presets.yim2002_mount(), 75.0, [1.0, 10.0])
    assert t.plot() is not None
    plt.close("all")


def test_vehicle_results(tmp_path):
    v = vehicle.default_half_car()
    sys = vehicle.half_car(v)
    tr = vehicle.road_transfer(sys, "a_body", [1.0, 2.0, 5.0], 10.0, wheelbase=v.wheelbase)
    rows = _rows(tr.to_csv(tmp_path / "h.csv"))
    assert list(rows[0]) == ["freq_hz", "magnitude_m_s2_per_m", "phase_deg"]
    frd = tr.to_frd()
    np.testing.assert_allclose(frd.omega, 2 * math.pi * tr.freq)
    assert "array" not in repr(tr) and len(repr(tr)) < 400
    qc = vehicle.quarter_car(300.0, 40.0, 24e3, 1800.0, 200e3)
    t = np.linspace(0.0, 1.0, 201)
    resp = vehicle.simulate_linear(qc, t, road={"z_road": 0.01 * np.sin(2 * math.pi * 2 * t)})
    rows = _rows(resp.to_csv(tmp_path / "t.csv"))
    assert len(rows) == t.size and "time_s" in rows[0] and "a_body_m_s2" in rows[0]
    assert len(repr(resp)) < 800 and "array" not in repr(resp)
    assert isinstance(resp, ct.TimeResponseData)
    np.testing.assert_array_equal(
        resp.outputs["a_body"], resp.outputs[qc.output_labels.index("a_body")]
    )
    assert vehicle.plots.time_response_plot(resp, "a_body") is not None
    assert tr.plot() is not None
    plt.close("all")


def test_signal_units():
    from mountctl.vehicle.results import signal_unit

    assert [signal_unit(n) for n in ("z_body", "v_body", "a_wheel_fl", "f_tyre_fl")] == [
        "m",
        "m_s",
        "m_s2",
        "n",
    ]
    assert signal_unit("p_chamber_1") == "pa" and signal_unit("pitch_acc_body") == "rad_s2"


def test_powertrain_results(tmp_path):
    from mountctl.powertrain import modes, yim2002_powertrain

    res = modes(yim2002_powertrain())
    rows = _rows(res.to_csv(tmp_path / "modes.csv"))
    assert len(rows) == 6 and "freq_hz" in rows[0] and "shape_rx_rad" in rows[0]
    assert float(rows[0]["freq_hz"]) == pytest.approx(res.frequencies[0], rel=1e-15)
    assert len(repr(res)) < 800 and "array" not in repr(res)
    assert res.plot() is not None
    plt.close("all")


def test_stiffness_csv_carries_stability_and_truncation_where_computed(hb, tmp_path):
    """The harmonic balance writes each point's stability and largest multiplier; under
    harmonics="auto" also its own H and truncation; a linear result none of them (it has no
    orbit, hence no multiplier: no column of NaN)."""
    rows = _rows(hb.to_csv(tmp_path / "hb.csv"))
    assert list(rows[0])[-2:] == ["stable", "max_multiplier"]
    mu = np.abs(hb.floquet_multipliers[..., 0]).ravel()
    np.testing.assert_array_equal([float(r["max_multiplier"]) for r in rows], mu)
    assert [int(r["stable"]) for r in rows] == (mu <= 1.0).astype(int).tolist()
    m = mount.presets.yim2002_mount()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        auto = mount.dynamic_stiffness(m, [5.0, 10.0, 40.0], amplitude=[1e-4, 2e-3],
                                       harmonics="auto")  # fmt: skip
    rows = _rows(auto.to_csv(tmp_path / "auto.csv"))
    assert list(rows[0])[-4:] == ["stable", "max_multiplier", "harmonics", "truncation"]
    hs = [int(r["harmonics"]) for r in rows]
    assert hs == auto.point_harmonics.ravel().tolist() and len(set(hs)) > 1
    np.testing.assert_array_equal([float(r["truncation"]) for r in rows],
                                  auto.truncation.ravel())  # fmt: skip
    assert f"harmonics auto ({min(hs)}-{max(hs)})" in repr(auto)
    assert "harmonics=" not in repr(auto)
    lin = mount.dynamic_stiffness(m, [1.0, 10.0])
    header = list(_rows(lin.to_csv(tmp_path / "lin.csv"))[0])
    assert not {"stable", "max_multiplier", "harmonics", "truncation"} & set(header)
    assert lin.stable.all() and np.isnan(lin.max_multiplier).all()
    assert "harmonics=1" in repr(lin) and "multiplier" not in repr(lin)
