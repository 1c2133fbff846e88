"""Identification: synthetic tables recovered within their intervals, a far start converges,
a direction the data cannot see is named."""

import dataclasses
import math
import warnings

import numpy as np
import pytest

from mountctl.identify import BoundWarning, fit_mount, fit_plot
from mountctl.identify.fit import interval_digits
from mountctl.identify.fit_statistics import MisfitWarning
from mountctl.identify.model import mount_at
from mountctl.io import StiffnessTable
from mountctl.mount.presets import yim2002_mount
from mountctl.mount.stiffness import dynamic_stiffness
from mountctl.warnings import QuasiSteadyTrackWarning

FREE = ("k_rubber", "k_bulge", "track_length")
H = 3  # multi-harmonic, and fast


def _table(mount, freq, amplitudes, harmonics=H, noise=0.0, seed=0):
    res = dynamic_stiffness(mount, freq, amplitudes, harmonics=harmonics)
    a, f = np.meshgrid(res.amplitude, res.freq, indexing="ij")
    mag, ang = res.magnitude.ravel(), res.loss_angle.ravel()
    if noise:
        rng = np.random.default_rng(seed)
        # 1 % in the fit's metric: 0.01 on ln|K*| and 0.01 rad on the loss angle
        mag = mag * np.exp(noise * rng.standard_normal(mag.size))
        ang = ang + np.degrees(noise * rng.standard_normal(ang.size))
    return StiffnessTable(f.ravel(), a.ravel(), mag, ang)


@pytest.fixture(scope="module")
def truth():
    return yim2002_mount(friction=0.03)


FREQ = np.linspace(4.0, 20.0, 8)
AMPS = [0.2e-3, 1e-3]


def test_noisy_synthetic_data_recovered_within_intervals(truth):
    data = _table(truth, FREQ, AMPS, noise=0.01, seed=2)
    start = dataclasses.replace(truth, k_rubber=4.4e5, k_bulge=1.0e5, track_length=0.14)
    fit = fit_mount(data, start, FREE, harmonics=H)
    assert fit.converged and fit.unidentifiable == ()
    for name in FREE:
        low, high = fit.intervals[name]
        assert low < getattr(truth, name) < high, (name, low, high)
        assert high / low < 1.2  # informative
    assert fit.covariance.shape == (3, 3) and np.allclose(np.diag(fit.correlation), 1)
    # RSS/(n-p) estimates the noise: about 1 % on ln|K| and on the angle
    assert 0.5e-4 < fit.rss / (2 * len(data) - 3) < 2e-4


def test_start_two_times_off_converges(truth):
    data = _table(truth, FREQ[::2], AMPS)
    start = dataclasses.replace(truth, k_rubber=2 * 393e3, k_bulge=55e3, track_length=0.25)
    fit = fit_mount(data, start, FREE, harmonics=H)
    assert fit.converged
    for name in FREE:
        assert getattr(fit.mount, name) == pytest.approx(getattr(truth, name), rel=1e-6)
    assert np.max(abs(fit.residuals)) < 1e-8


def test_track_length_and_area_from_the_linear_response_are_unidentifiable(truth):
    f = np.linspace(2.0, 30.0, 12)
    data = _table(truth, f, None)  # the linear response
    start = dataclasses.replace(truth, track_length=0.15, track_area=8e-6)
    fit = fit_mount(data, start, ["track_length", "track_area", "k_bulge"])
    assert fit.unidentifiable == ("track_area", "track_length")
    assert fit.intervals["track_length"] == (0.0, np.inf)
    assert fit.singular_values[-1] < 1e-6 * fit.singular_values[0]
    # the combination the data do fix, L_t / A_t, is right
    ratio = fit.mount.track_length / fit.mount.track_area
    assert ratio == pytest.approx(truth.track_length / truth.track_area, rel=1e-6)
    assert np.isfinite(fit.intervals["k_bulge"][1])


def test_bad_requests_are_named(truth):
    data = _table(truth, FREQ[:3], AMPS[:1])
    with pytest.raises(ValueError, match="unknown parameter 'k_rubbr'"):
        fit_mount(data, truth, ["k_rubbr"])
    with pytest.raises(ValueError, match="'friction' is the model 'churchill'"):
        fit_mount(data, yim2002_mount(), ["friction"])
    with pytest.raises(ValueError, match="outside its bounds"):
        fit_mount(data, truth, ["k_rubber"], bounds={"k_rubber": (1e6, 2e6)})
    with pytest.raises(ValueError, match="too few"):
        one = StiffnessTable(
            data.freq[:1], data.amplitude[:1], data.magnitude[:1], data.loss_angle[:1]
        )
        fit_mount(one, truth, ["k_rubber", "k_bulge"])


def test_fit_plot_draws_points_and_curves(truth):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data = _table(truth, FREQ[::2], AMPS)
    fit = fit_mount(data, truth, ["k_rubber"], harmonics=H)
    axes = fit_plot(fit, points=20)
    curves = [ln for ln in axes[0].lines if ln.get_marker() != "x"]  # x: cavitating points
    assert len(curves) == 4 and axes[1].get_ylabel() == "loss angle (deg)"
    plt.close("all")


@pytest.fixture(scope="module")
def bounded():
    """1 % noise on the Table 3 mount at three amplitudes; k_rubber (393 kN/m) held below
    350 kN/m by its bounds, so the optimum lies beyond the upper bound."""
    m = yim2002_mount()
    data = _table(m, np.linspace(2.0, 30.0, 10), [0.5e-3, 1e-3, 2e-3], noise=0.01, seed=0)
    start = dataclasses.replace(m, k_rubber=3e5, k_bulge=8e4)
    # k_rubber held 11 % below the truth: the model misses the data beyond their scatter
    with pytest.warns(BoundWarning) as record, pytest.warns(MisfitWarning):
        fit = fit_mount(
            data, start, ["k_rubber", "k_bulge"], bounds={"k_rubber": (2e5, 3.5e5)}, harmonics=H
        )
    return data, m, fit, [str(w.message) for w in record if w.category is BoundWarning]


def test_parameter_on_its_bound_is_named_without_an_interval(bounded):
    _, _, fit, messages = bounded
    assert fit.at_bound == ("k_rubber",)
    assert fit.mount.k_rubber == pytest.approx(3.5e5, rel=1e-9)
    assert all(np.isnan(fit.intervals["k_rubber"]))
    assert np.isnan(fit.covariance[0]).all() and np.isnan(fit.correlation[:, 0]).all()
    assert len(messages) == 1
    assert "k_rubber = 350000 sits on its upper bound 350000" in messages[0]
    assert "interval is not given" in messages[0]


def test_other_intervals_hold_the_bounded_parameter_fixed(bounded):
    """The k_bulge interval is that of a fit of k_bulge alone with k_rubber fixed at the
    bound (an independent fit of one parameter)."""
    data, m, fit, _ = bounded
    fixed = dataclasses.replace(m, k_rubber=3.5e5, k_bulge=8e4)
    with pytest.warns(MisfitWarning):  # k_rubber 11 % below the truth
        alone = fit_mount(data, fixed, ["k_bulge"], harmonics=H)
    assert alone.at_bound == ()
    assert fit.mount.k_bulge == pytest.approx(alone.mount.k_bulge, rel=1e-5)
    np.testing.assert_allclose(fit.intervals["k_bulge"], alone.intervals["k_bulge"], rtol=1e-4)
    assert fit.covariance[1, 1] == pytest.approx(alone.covariance[0, 0], rel=1e-3)
    assert fit.singular_values.shape == (1,)


def test_unbounded_fit_has_nothing_at_a_bound(truth):
    data = _table(truth, FREQ[::2], AMPS)
    fit = fit_mount(data, truth, ["k_rubber"], harmonics=H)
    assert fit.at_bound == () and np.all(np.isfinite(fit.intervals["k_rubber"]))


def test_max_iter_below_one_is_named(truth):
    data = _table(truth, FREQ[:3], AMPS[:1])
    with pytest.raises(ValueError, match="max_iter must be an integer >= 1, got 0"):
        fit_mount(data, truth, ["k_rubber"], max_iter=0)


def test_repr_is_one_screen(bounded):
    _, _, fit, _ = bounded
    text = repr(fit)
    assert len(text) < 400 and text.count("\n") <= 4
    low, high = fit.intervals["k_bulge"]
    d = interval_digits(fit.mount.k_bulge, low, high)  # enough digits to see the interval
    assert f"k_bulge={fit.mount.k_bulge:.{max(6, d)}g} [{low:.{d}g}, {high:.{d}g}]" in text
    assert "k_rubber=350000 [nan, nan]" in text
    assert "converged=True" in text and "at_bound=('k_rubber',)" in text


def test_a_one_sided_bound_far_from_the_optimum_is_not_reported():
    m = yim2002_mount()
    data = _table(m, np.linspace(2.0, 30.0, 8), None)  # the linear response
    start = dataclasses.replace(m, k_rubber=3e5)
    with warnings.catch_warnings():
        warnings.simplefilter("error", BoundWarning)
        fit = fit_mount(data, start, ["k_rubber", "k_bulge"], bounds={"k_rubber": (1e5, math.inf)})
    assert fit.at_bound == ()
    low, high = fit.intervals["k_rubber"]  # exact data: an interval of zero width at 393e3
    assert low == pytest.approx(393e3, rel=1e-8) and high == pytest.approx(393e3, rel=1e-8)
    assert fit.mount.k_rubber == pytest.approx(393e3, rel=1e-8)


def test_the_fit_warns_once_per_model_limit_its_mount_passes_at_the_tables_points():
    m = yim2002_mount()
    f = np.array([2.0, 10.0, 14.0, 30.0])
    data = _table(m, f, None)  # linear rows: only the quasi-steady track's limit can apply
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        fit = fit_mount(data, m, ["k_rubber"])
    flagged = fit.validity["womersley"]
    ref = dynamic_stiffness(fit.mount, f).validity["womersley"][0]  # the closed-form limit
    assert np.array_equal(flagged, ref) and flagged.any()
    qs = [w for w in caught if issubclass(w.category, QuasiSteadyTrackWarning)]
    assert len(qs) == 1 and str(qs[0].message).startswith("fit_mount")
    named = [f"{x:g} Hz" for x in f[flagged]]
    assert all(n in str(qs[0].message) for n in named)


def test_the_optimizers_trial_points_give_no_unit_hints():
    m = yim2002_mount()
    far = [math.log(2.5)]  # a 2.5 m track: a trial value the optimizer may visit
    with pytest.warns(UserWarning, match="track_length"):  # typed by a user: hinted
        dataclasses.replace(m, track_length=2.5)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        trial = mount_at(m, ["track_length"], far)  # chosen by the fit: not hinted
    assert trial.track_length == pytest.approx(2.5)
