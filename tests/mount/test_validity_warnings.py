"""One warning per kind of model limit passed, at exactly the points the closed forms name.

Oracles written here: Womersley's impedance from scipy's complex Bessel J_n (not the package's
scaled I_n), the track Reynolds number U D_h / nu, the stroke 2 (A_c/A_t) |X_c| / L_t, and the
unsteady track's own harmonic balance for the size of the quasi-steady track's error.
"""

import dataclasses
import math
import re
import warnings

import matplotlib.pyplot as plt
import numpy as np
import pytest
from scipy.special import jv

import mountctl
from mountctl import presets
from mountctl.mount.plots import VALIDITY_MARKS, dynamic_stiffness_plot
from mountctl.warnings import (
    CavitationWarning,
    FluidStrokeWarning,
    LaminarTransitionWarning,
    ModelValidityWarning,
    QuasiSteadyTrackWarning,
    StokesLayerWarning,
)

M = presets.yim2002_mount()
FREQ = [2.0, 8.0, 11.0, 30.0]
AMPS = [0.1e-3, 1e-3, 2e-3]


def _run(mount, freq=FREQ, amps=AMPS, h=1):
    """The result and the warnings it raised (every one recorded)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = mountctl.dynamic_stiffness(mount, freq, amps, h)
    return res, caught


def _womersley_z(m, w):
    """Womersley's impedance of a round duct of radius D_h / 2, area A_t, Pa s/m^3."""
    a = m.track_diameter / 2
    k = np.sqrt(-1j * w / m.viscosity)
    ka = k * a
    return (
        1j
        * w
        * m.density
        * m.track_length
        / (m.track_area * (1 - 2 * jv(1, ka) / (ka * jv(0, ka))))
    )


def _closed_masks(m, res):
    w = 2 * math.pi * res.freq
    xc = np.abs(res.chamber_gain) * res.amplitude[:, None]
    c0 = (
        32
        * m.density
        * m.viscosity
        * m.track_length
        * m.chamber_area**2
        / (m.track_diameter**2 * m.track_area)
    )
    dz = (
        1j * w * m.chamber_area**2 * _womersley_z(m, w)
        + w**2 * (m.density * m.track_length * m.chamber_area**2 / m.track_area)
        - 1j * w * c0
    )
    error = np.abs(res.chamber_gain**2 * dz / res.stiffness)
    u = m.chamber_area / m.track_area * xc * w  # track velocity amplitude
    return {
        "womersley": error > 0.05,
        "transition": u * m.track_diameter / m.viscosity > 2300,
        "stroke": 2 * m.chamber_area / m.track_area * xc / m.track_length > 1,
    }, error


def _named(caught, category):
    """(count, [(X mm, f_lo Hz, f_hi Hz), ...]) of the one warning of ``category``: the runs
    of neighbouring frequencies it names."""
    mine = [c for c in caught if c.category is category]
    assert len(mine) == 1, [str(c.message) for c in caught]
    text = str(mine[0].message)
    count = int(re.search(r"at (\d+) point\(s\)", text).group(1))
    runs = re.findall(r"X = ([\d.e-]+) mm at ([\d.e+-]+?)(?:-([\d.e+]+))? Hz", text)
    return count, [(float(x), float(lo), float(hi or lo)) for x, lo, hi in runs]


def _points(mask, res):
    """The runs of ``mask`` along frequency at each amplitude, (X mm, f_lo, f_hi), to 3
    digits as the warning writes them (the first five)."""
    out = []
    for i, row in enumerate(mask):
        j = np.flatnonzero(row)
        for run in np.split(j, np.flatnonzero(np.diff(j) > 1) + 1) if j.size else []:
            lo, hi = (float(f"{res.freq[k]:.3g}") for k in (run[0], run[-1]))
            out.append((round(1e3 * res.amplitude[i], 9), lo, hi))
    return out[:5]


def test_quasi_steady_error_is_the_womersley_closed_form():
    res, _ = _run(M)
    closed, error = _closed_masks(M, res)
    assert res.quasi_steady_error == pytest.approx(error, rel=1e-9)
    assert np.array_equal(res.validity["womersley"], closed["womersley"])
    assert closed["womersley"].any() and not closed["womersley"].all()


def test_the_estimate_is_the_unsteady_tracks_own_change_of_k():
    """Where the estimate passes 5 %, the unsteady track's harmonic balance moves K* by > 4 %;
    where it stays below 2 %, by < 2.5 %."""
    res, _ = _run(M, [11.0, 30.0], [0.1e-3, 2e-3])
    uns, _ = _run(dataclasses.replace(M, track_flow="unsteady"), [11.0, 30.0], [0.1e-3, 2e-3])
    change = np.abs(uns.stiffness / res.stiffness - 1)
    est = res.quasi_steady_error
    assert est[0, 0] > 0.05 and change[0, 0] > 0.04
    low = est < 0.02
    assert low.sum() == 3 and np.all(change[low] < 0.025)
    assert np.all(np.abs(est - change) < 0.35 * change + 2e-3)  # first order, near a resonance


def test_each_kind_warns_once_naming_exactly_its_points():
    res, caught = _run(M)
    closed, _ = _closed_masks(M, res)
    for kind, category in (("womersley", QuasiSteadyTrackWarning), ("stroke", FluidStrokeWarning)):
        count, pts = _named(caught, category)
        assert count == closed[kind].sum() > 0
        assert pts == _points(closed[kind], res)
    # no laminar-only friction, no unsteady track: no transition or Stokes-layer warning
    assert not [c for c in caught if issubclass(c.category, LaminarTransitionWarning)]
    assert len([c for c in caught if c.category is CavitationWarning]) == 1
    assert "dynamic_stiffness: " in str(caught[0].message)


def test_laminar_friction_warns_past_the_transition():
    m = dataclasses.replace(M, friction="laminar")
    res, caught = _run(m)
    closed, _ = _closed_masks(m, res)
    count, pts = _named(caught, LaminarTransitionWarning)
    assert count == closed["transition"].sum() > 0
    assert pts == _points(closed["transition"], res)
    assert np.array_equal(res.validity["transition"], closed["transition"])


def test_unsteady_track_warns_past_its_stokes_layer_and_not_as_quasi_steady():
    m = dataclasses.replace(M, track_flow="unsteady")
    res, caught = _run(m)
    assert not [c for c in caught if c.category is QuasiSteadyTrackWarning]
    count, _ = _named(caught, StokesLayerWarning)
    w = 2 * math.pi * res.freq
    u = M.chamber_area / M.track_area * np.abs(res.chamber_gain) * res.amplitude[:, None] * w
    closed = u * np.sqrt(2 * M.viscosity / w) / M.viscosity > 500
    assert count == closed.sum() > 0


def test_a_linear_result_warns_of_the_quasi_steady_track_only():
    f = np.linspace(1.0, 50.0, 50)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = mountctl.dynamic_stiffness(M, f)
    closed, _ = _closed_masks(M, res)
    assert [c.category for c in caught] == [QuasiSteadyTrackWarning]
    lo, hi = (
        float(x) for x in re.search(r": ([\d.]+)-([\d.]+) Hz", str(caught[0].message)).groups()
    )
    flagged = f[closed["womersley"][0]]
    assert (lo, hi) == (flagged[0], flagged[-1])
    assert np.all(np.diff(np.flatnonzero(closed["womersley"][0])) == 1)  # one run
    assert 5.0 < lo < 8.0  # near the track resonance, not everywhere above it


def test_filtering_one_category_silences_that_kind_only():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        warnings.filterwarnings("ignore", category=FluidStrokeWarning)
        mountctl.dynamic_stiffness(M, FREQ, AMPS, 1)
    kinds = {c.category for c in caught}
    assert FluidStrokeWarning not in kinds
    assert {QuasiSteadyTrackWarning, CavitationWarning} <= kinds
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        warnings.filterwarnings("ignore", category=ModelValidityWarning)
        mountctl.dynamic_stiffness(M, FREQ, AMPS, 1)
    assert not caught


def test_the_papers_figure_grid_is_not_drowned():
    """Figs. 7-8 (1-50 Hz, 0.1-2 mm): the quasi-steady track is flagged at the smaller
    amplitudes near the resonance only, the stroke at the larger ones only."""
    f = np.linspace(1.0, 50.0, 50)
    res, _ = _run(M, f, [0.1e-3, 0.5e-3, 1e-3, 2e-3])
    v = res.validity
    assert not v["transition"].any() and not v["stokes_layer"].any()
    assert not v["womersley"][2:].any() and v["womersley"][0].sum() < 12
    assert f[v["womersley"][0]].min() > 5.0 and f[v["womersley"][0]].max() < 17.0
    assert not v["stroke"][0].any() and v["stroke"][3].sum() < 30


def test_the_figure_marks_each_kind_at_its_points_with_one_legend_entry():
    res, _ = _run(M)
    axs = dynamic_stiffness_plot(res, validity=True, cavitation=True)
    labels = axs[0].get_legend_handles_labels()[1]
    for kind, (marker, label) in VALIDITY_MARKS.items():
        on = res.validity[kind]
        assert (label in labels) == bool(on.any())
        drawn = [ln for ln in axs[0].lines if ln.get_marker() == marker and ln.get_xdata().size]
        assert sum(ln.get_xdata().size for ln in drawn) == on.sum()
    curves = [ln for ln in axs[0].lines if ln.get_linestyle() == "-"]
    assert len(curves) == len(AMPS) and all(c.get_xdata().size == len(FREQ) for c in curves)
    with pytest.raises(ValueError, match="validity must be True, False or kinds"):
        dynamic_stiffness_plot(res, validity=["cavitation"])
    plt.close("all")
