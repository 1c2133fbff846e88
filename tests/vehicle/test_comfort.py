import math

import control as ct
import numpy as np
import pytest

from mountctl.vehicle import comfort

# ISO 2631-1:1997 Table 3 (weighting factors x 1000) at the nominal one-third-octave centres.
NOMINAL = [0.1, 0.125, 0.16, 0.2, 0.25, 0.315, 0.4, 0.5, 0.63, 0.8, 1, 1.25, 1.6, 2, 2.5, 3.15,
           4, 5, 6.3, 8, 10, 12.5, 16, 20, 25, 31.5, 40, 50, 63, 80, 100]  # fmt: skip
TABLE3_WK = [31.2, 48.6, 79.0, 121, 182, 263, 352, 418, 459, 477, 482, 484, 494, 531, 631,
             804, 967, 1039, 1054, 1036, 988, 902, 768, 636, 513, 405, 314, 246, 186, 132,
             88.7]  # fmt: skip
# Wd at 10 Hz: Table 3 prints 212, a known misprint of 201.7 (ISO 2631-1 amendment / ISO 8041)
TABLE3_WD = [62.4, 97.3, 158, 243, 365, 530, 713, 853, 944, 992, 1011, 1008, 968, 890, 776,
             642, 512, 409, 323, 253, 201.7, 161, 125, 100, 80.0, 63.2, 49.4, 38.8, 29.5, 21.1,
             14.1]  # fmt: skip


@pytest.mark.parametrize("name,table", [("Wk", TABLE3_WK), ("Wd", TABLE3_WD)])
def test_weighting_matches_iso_2631_table_3(name, table):
    got = comfort.weighting_magnitude(name, NOMINAL) * 1000
    # three significant figures in the table: within 0.4 %
    assert got == pytest.approx(table, rel=4e-3)


def test_wk_and_wd_spot_values():
    wk = comfort.weighting_magnitude("Wk", [1.0, 4.0, 8.0, 16.0])
    assert wk == pytest.approx([0.482, 0.967, 1.036, 0.768], abs=1e-3)
    wd = comfort.weighting_magnitude("Wd", [1.0, 2.0, 10.0])
    assert wd == pytest.approx([1.011, 0.890, 0.2017], abs=6e-4)


def test_wb_follows_bs6841_asymptotes():
    # BS 6841 Wb asymptotic approximation: 0.4 (0.5-2 Hz), 1 (5-16 Hz), 16/f above 16 Hz
    wb = comfort.weighting_magnitude("Wb", [1.0, 8.0, 40.0])
    assert wb == pytest.approx([0.4, 1.0, 0.4], rel=0.05)


def test_weighting_is_a_named_transfer_function():
    w = comfort.weighting("Wk")
    assert isinstance(w, ct.TransferFunction)
    assert w.input_labels == ["a"] and w.output_labels == ["a_w"]
    assert abs(w(0j)) == 0.0  # band limited
    with pytest.raises(ValueError, match="Wk"):
        comfort.weighting("Wx")


def test_weighted_rms_of_a_sine_is_gain_times_rms():
    t = np.arange(0.0, 20.0, 1e-3)
    for f in (1.0, 4.0, 12.5):
        a = 2.0 * np.sin(2 * math.pi * f * t)
        expected = comfort.weighting_magnitude("Wk", [f])[0] * 2.0 / math.sqrt(2)
        assert comfort.weighted_rms(t, a, "Wk", transient=8.0) == pytest.approx(expected, rel=2e-3)
    assert comfort.rms(t, np.ones_like(t)) == 1.0


def test_weighted_rms_from_psd():
    # a narrow band of power P around f0: a_w = |W(f0)| sqrt(P)
    f = np.linspace(0.1, 50.0, 200001)
    f0, width, power = 6.3, 0.01, 4.0
    psd = np.where(np.abs(f - f0) < width / 2, power / width, 0.0)
    expected = comfort.weighting_magnitude("Wk", [f0])[0] * math.sqrt(power)
    assert comfort.weighted_rms_psd(f, psd, "Wk") == pytest.approx(expected, rel=2e-3)
    with pytest.raises(ValueError, match="psd"):
        comfort.weighted_rms_psd(f, -psd, "Wk")
    with pytest.raises(ValueError, match="uniformly"):
        comfort.weighted_rms(np.array([0.0, 1.0, 3.0]), np.zeros(3))
