import math

import numpy as np
import pytest
from scipy.signal import welch

from mountctl import road


def test_class_values_follow_iso8608_table():
    # ISO 8608 Table 1 geometric means: A 16, B 64, C 256, D 1024, ... H 262144 (1e-6 m^3)
    expected = [16, 64, 256, 1024, 4096, 16384, 65536, 262144]
    got = [road.iso8608_class_value(c) * 1e6 for c in "ABCDEFGH"]
    assert got == pytest.approx(expected, rel=1e-12)
    assert road.iso8608_psd(0.2, "C") == pytest.approx(256e-6 / 4, rel=1e-12)
    with pytest.raises(ValueError, match="road_class"):
        road.iso8608_class_value("J")
    with pytest.raises(ValueError, match="n must be"):
        road.iso8608_psd(0.0, "A")


def test_iso_profile_psd_lies_on_its_class_line():
    # Welch estimate of a sampled class-C profile (independent of the generator's bins)
    prof = road.iso8608_road("C", 800.0, seed=3)
    dx = 0.05
    x = prof.fade_in + dx * np.arange(int(800.0 / dx))
    z = prof.elevation(x)
    n, g = welch(z, fs=1 / dx, nperseg=4096)
    line = road.iso8608_psd(np.where(n > 0, n, 1.0), "C")
    ratios = []
    for lo in 0.05 * 2.0 ** np.arange(5):  # octave bands 0.05-1.6 cycle/m
        band = (n >= lo) & (n < 2 * lo)
        ratios.append(np.mean(g[band]) / np.mean(line[band]))
    assert np.all(np.abs(np.log(ratios)) < np.log(1.3)), ratios
    # fitted slope in log-log: the waviness w = 2
    band = (n > 0.03) & (n < 2.0)
    slope = np.polyfit(np.log(n[band]), np.log(g[band]), 1)[0]
    assert slope == pytest.approx(-2.0, abs=0.12)
    # variance over one period: each cosine carries the PSD's power over its bin, so it is
    # the integral of G over the bins, G(n0) n0^2 (1/n_lo - 1/n_hi) for w = 2
    dn = 1 / 800.0
    lo, hi = prof.wavenumber[0] - dn / 2, prof.wavenumber[-1] + dn / 2
    var = 256e-6 * 0.01 * (1 / lo - 1 / hi)
    assert np.var(z) == pytest.approx(var, rel=0.01)


def test_profile_is_seeded_and_faded_in():
    a = road.iso8608_road("B", 100.0, seed=1)
    b = road.iso8608_road("B", 100.0, seed=1)
    c = road.iso8608_road("B", 100.0, seed=2)
    x = np.linspace(-2.0, 50.0, 3001)
    assert np.array_equal(a.elevation(x), b.elevation(x))
    assert not np.allclose(a.elevation(x), c.elevation(x))
    assert np.all(a.elevation(x[x <= 0]) == 0.0)
    # the uniform-grid fast path equals the direct cosine sum
    direct = np.array([a.elevation(np.array([xi]))[0] for xi in x[::97]])
    assert np.allclose(a.elevation(x)[::97], direct, rtol=0, atol=1e-12)


def test_paper_rough_road_has_5_cm_range():
    prof = road.paper_rough_road()
    z = prof.elevation(np.linspace(0.0, 200.0, 20001))
    assert z.max() - z.min() == pytest.approx(0.05, rel=1e-9)
    assert "class" in prof.description
    assert road.PAPER_SPEED == pytest.approx(8.04672, rel=1e-9)


def test_bump_shape():
    b = road.Bump(0.05, 0.4, position=2.0)
    x = np.array([1.9, 2.0, 2.1, 2.2, 2.4, 2.5])
    assert b.elevation(x) == pytest.approx([0, 0, 0.025, 0.05, 0, 0], abs=1e-15)
    with pytest.raises(ValueError, match="length"):
        road.Bump(0.05, 0.0)


def test_rear_axle_sees_the_front_input_delayed():
    bump = road.Bump(0.02, 0.3, position=1.0)
    t = np.arange(0.0, 2.0, 1e-3)
    z = road.road_inputs(bump, t, 10.0, wheelbase=2.5)
    delay = t[np.argmax(z["z_road_rear"])] - t[np.argmax(z["z_road_front"])]
    assert delay == pytest.approx(road.axle_delay(2.5, 10.0), abs=1.5e-3)
    assert road.axle_delay(2.5, 10.0) == 0.25


def test_tracks_identical_or_independent():
    left = road.iso8608_road("C", 100.0, seed=1)
    right = road.iso8608_road("C", 100.0, seed=2)
    t = np.linspace(0.0, 5.0, 501)
    same = road.road_inputs(left, t, 8.0, wheelbase=2.7, right="identical")
    assert np.array_equal(same["z_road_fl"], same["z_road_fr"])
    indep = road.road_inputs(left, t, 8.0, wheelbase=2.7, right=right)
    assert set(indep) == {"z_road_fl", "z_road_fr", "z_road_rl", "z_road_rr"}
    assert not np.allclose(indep["z_road_fl"], indep["z_road_fr"])
    assert list(road.road_inputs(left, t, 8.0)) == ["z_road"]
    with pytest.raises(ValueError, match="wheelbase"):
        road.road_inputs(left, t, 8.0, right="identical")
    with pytest.raises(ValueError, match="identical"):
        road.road_inputs(left, t, 8.0, wheelbase=2.7, right="same")
    with pytest.raises(ValueError, match="speed"):
        road.road_inputs(left, t, -1.0)
    assert math.isclose(road.MPH * 18, road.PAPER_SPEED)


def test_road_names_stay_importable_from_the_package():
    # the package's submodules (iso8608, profiles, inputs) are re-exported as before
    names = {
        "ISO8608_CLASSES",
        "ISO8608_N0",
        "MPH",
        "PAPER_ROUGH_ROAD_RANGE",
        "PAPER_SPEED",
        "Bump",
        "HarmonicRoad",
        "axle_delay",
        "iso8608_class_value",
        "iso8608_psd",
        "iso8608_road",
        "paper_rough_road",
        "road_inputs",
    }
    assert set(road.__all__) == names
    assert all(hasattr(road, n) for n in names)
