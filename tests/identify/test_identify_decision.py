"""A fit's numbers that a decision rests on, against a known truth: the intervals with the
model's truncation (noise-free data from a DOP853 shooting of the mount's equations), the misfit
of a wrong model, the scatter of noisy data, and the ratio L / A that a track's inertance fixes."""

from __future__ import annotations

import dataclasses
import math
import re
import warnings

import numpy as np
import pytest
from test_identify_oracle import TRUTH, _oracle_table

from mountctl.identify import fit_mount
from mountctl.identify.fit_statistics import MisfitWarning, data_scatter
from mountctl.io import StiffnessTable
from mountctl.mount.presets import yim2002_mount
from mountctl.mount.stiffness import dynamic_stiffness
from mountctl.warnings import CavitationWarning

FREE = ("k_rubber", "k_bulge", "track_length")


@pytest.fixture(scope="module")
def oracle():
    """Noise-free |K*| and loss angle of the true mount, 4-20 Hz at 1 and 2 mm."""
    return _oracle_table(np.linspace(4.0, 20.0, 9), [1e-3, 2e-3])


def _fit(data, start, free, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CavitationWarning)
        return fit_mount(data, start, free, **kw)


def _inside(intervals, name, value):
    lo, hi = intervals[name]
    return lo <= value <= hi


def test_truth_inside_the_intervals_at_the_default_harmonics(oracle):
    """On noise-free data the residual is the truncation at H = 7: the statistical intervals
    alone miss the truth for a parameter, the widened ones hold it for all three."""
    start = dataclasses.replace(TRUTH, **{n: 1.2 * getattr(TRUTH, n) for n in FREE})
    fit = _fit(oracle, start, FREE)
    assert fit.harmonics == 7 and fit.truncation_harmonics == 15
    for n in FREE:
        assert _inside(fit.intervals, n, getattr(TRUTH, n)), (n, fit.intervals[n])
    missed = [n for n in FREE if not _inside(fit.statistical_intervals, n, getattr(TRUTH, n))]
    assert missed, "the oracle should show the statistical intervals overconfident"
    assert set(missed) <= set(fit.truncation_exceeds)
    assert not fit.misfit_exceeds_scatter


def test_repr_shows_the_interval_apart(oracle):
    start = dataclasses.replace(TRUTH, **{n: 1.2 * getattr(TRUTH, n) for n in FREE})
    text = repr(_fit(oracle, start, FREE))
    pairs = re.findall(r"\[([^,\]]+), ([^\]]+)\]", text.splitlines()[0])
    assert len(pairs) == 3
    for lo, hi in pairs:
        assert lo != hi and float(lo) < float(hi)


def test_wrong_model_reports_its_misfit(oracle):
    """Churchill friction and eta = 0.077 against data without them: the misfit, recomputed
    here from a fresh evaluation of the fitted mount, is warned about with its % and deg."""
    start = dataclasses.replace(yim2002_mount(), **{n: 1.2 * getattr(TRUTH, n) for n in FREE})
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        fit = fit_mount(oracle, start, FREE)
    misfits = [w for w in caught if issubclass(w.category, MisfitWarning)]
    assert len(misfits) == 1 and fit.misfit_exceeds_scatter
    assert "% of |K*|" in str(misfits[0].message) and "deg" in str(misfits[0].message)
    k = np.empty(len(oracle), complex)
    for amp in oracle.amplitudes:
        rows = oracle.amplitude == amp
        k[rows] = dynamic_stiffness(fit.mount, oracle.freq[rows], [amp], 7).stiffness[0]
    rms_k = 100 * np.sqrt(np.mean(np.log(np.abs(k) / oracle.magnitude) ** 2))
    dd = np.degrees(np.angle(k)) - oracle.loss_angle
    rms_d = np.sqrt(np.mean(dd**2))
    assert fit.rms_stiffness_percent == pytest.approx(rms_k, rel=1e-6)
    assert fit.rms_loss_angle_deg == pytest.approx(rms_d, rel=1e-6)
    assert fit.rms_stiffness_percent > 1.0


def _noisy_table(sigma_k, sigma_deg, seed=3):
    truth = yim2002_mount()
    f = np.linspace(3.0, 30.0, 28)
    amps = [0.5e-3, 1e-3]
    res = dynamic_stiffness(truth, f, amps, harmonics=15)
    rng = np.random.default_rng(seed)
    shape = res.magnitude.shape
    mag = res.magnitude * np.exp(sigma_k * rng.standard_normal(shape))
    ang = res.loss_angle + sigma_deg * rng.standard_normal(shape)
    freq = np.tile(f, len(amps))
    amp = np.repeat(amps, f.size)
    return truth, StiffnessTable(freq, amp, mag.ravel(), ang.ravel())


def test_scatter_of_noisy_data_and_no_misfit_warning():
    """1 % and 0.3 deg of Gaussian scatter on the true mount's response: the scatter estimate
    finds them (within a factor 1.6), the right model's misfit is that scatter, and no
    misfit is warned about."""
    truth, data = _noisy_table(0.01, 0.3)
    sk, sd = data_scatter(data.freq, data.amplitude, np.log(data.magnitude), data.loss_angle)
    assert 1 / 1.6 < sk / 1.0 < 1.6 and 1 / 1.6 < sd / 0.3 < 1.6
    start = dataclasses.replace(truth, k_rubber=1.2 * truth.k_rubber, k_bulge=0.9 * truth.k_bulge)
    with warnings.catch_warnings():
        warnings.simplefilter("error", MisfitWarning)
        warnings.simplefilter("ignore", CavitationWarning)
        fit = fit_mount(data, start, ["k_rubber", "k_bulge"])
    assert 0.7 < fit.rms_stiffness_percent < 1.3 and 0.2 < fit.rms_loss_angle_deg < 0.4
    for n in ("k_rubber", "k_bulge"):
        assert _inside(fit.intervals, n, getattr(truth, n))


def test_only_the_track_ratio_is_named():
    """Without friction and minor loss the track enters through its inertance rho L A_c^2 / A
    alone: L and A are unidentifiable, the data determine L / A, and its interval holds the
    true ratio."""
    truth = dataclasses.replace(yim2002_mount(friction=0.0), minor_loss=0.0, eta_rubber=0.0)
    f = np.linspace(2.0, 30.0, 15)
    k = dynamic_stiffness(truth, f, [1e-3], harmonics=7)
    data = StiffnessTable(f, 0 * f + 1e-3, k.magnitude[0], k.loss_angle[0])
    start = dataclasses.replace(truth, track_length=0.15, k_rubber=1.1 * truth.k_rubber)
    fit = _fit(data, start, ["k_rubber", "track_length", "track_area"])
    assert set(fit.unidentifiable) == {"track_length", "track_area"}
    (text, value, (lo, hi)), *rest = fit.combinations
    assert text == "track_length / track_area" and not rest
    ratio = truth.track_length / truth.track_area
    assert value == pytest.approx(ratio, rel=1e-6)
    assert lo <= ratio * (1 + 1e-9) and ratio * (1 - 1e-9) <= hi


def test_fit_cavitation_warned_once_naming_fit_mount(oracle):
    """The true mount cavitates at 2 mm near its resonance: one warning, from fit_mount, at
    the table's points in mm and Hz, pointing at the caller; its count is the fitted mount's."""
    start = dataclasses.replace(TRUTH, **{n: 1.2 * getattr(TRUTH, n) for n in FREE})
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        fit = fit_mount(oracle, start, FREE)
    cav = [w for w in caught if issubclass(w.category, CavitationWarning)]
    count = int(fit.cavitation.sum())
    assert count > 0
    assert len(cav) == 1, [str(w.message)[:80] for w in cav]
    msg = str(cav[0].message)
    assert msg.startswith("fit_mount") and f"at {count} point(s)" in msg and " mm, " in msg
    assert cav[0].filename == __file__
    assert not math.isnan(fit.rms_stiffness_percent)


def test_truncation_check_can_be_left_out_and_must_exceed_h(oracle):
    start = dataclasses.replace(TRUTH, **{n: 1.2 * getattr(TRUTH, n) for n in FREE})
    fit = _fit(oracle, start, FREE, truncation_harmonics=0)
    assert fit.truncation_harmonics == 0 and fit.intervals == fit.statistical_intervals
    with pytest.raises(ValueError, match="truncation_harmonics must exceed harmonics = 7"):
        _fit(oracle, start, FREE, truncation_harmonics=7)
