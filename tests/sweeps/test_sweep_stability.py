"""A sweep's row says whether the design's periodic orbits on the band are stable and which
limits of the model the band passes, against an independent ``dynamic_stiffness`` call on the
same band (its Floquet multipliers and validity masks, reduced here by hand)."""

import dataclasses
import functools
import math
import warnings

import numpy as np
import pytest

import mountctl
from mountctl.mount.presets import assumed_decoupler, yim2002_mount
from mountctl.sweeps import loss_peak, sweep
from mountctl.warnings import UnstableOrbitWarning

PLAIN = yim2002_mount()
DECOUPLER = dataclasses.replace(PLAIN, decoupler=assumed_decoupler())
# at 1 mm and H = 3 the decoupler's cage folds the response above 136 Hz: the balance's
# orbit there is the unstable branch (a real multiplier > 1), below it the stable one
BAND, POINTS, AMP, H = (130.0, 145.0), 16, 1e-3, 3


def _independent(design):
    """Stable, largest |multiplier|, lowest unstable frequency and the kinds passed, from
    the multipliers and masks of a separate call."""
    f = np.linspace(*BAND, POINTS)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = mountctl.dynamic_stiffness(design, f, [AMP], H)
    mods = np.abs(res.floquet_multipliers[0])  # (n_freq, n_x)
    bad = mods.max(axis=1) > 1 + 1e-6
    kinds = [k for k, m in res.validity.items() if k != "cavitation" and np.any(m)]
    lowest = f[bad][0] if bad.any() else math.nan
    return bool(~bad.any()), float(mods.max()), float(lowest), ";".join(kinds), res


def test_sweep_rows_carry_stability_and_model_limits():
    work = functools.partial(loss_peak, amplitude=AMP, freq=BAND, points=POINTS, harmonics=H)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        table = sweep(work, [PLAIN, DECOUPLER], progress=False)
    assert not [w for w in caught if w.category is UnstableOrbitWarning]
    for row, design in zip(table.itertuples(), (PLAIN, DECOUPLER), strict=True):
        stable, top, lowest, kinds, _ = _independent(design)
        assert bool(row.stable) is stable
        assert row.max_multiplier == pytest.approx(top, rel=1e-12)
        assert row.unstable_from_hz == pytest.approx(lowest, nan_ok=True)
        assert row.model_limits == kinds
    plain, dec = table.iloc[0], table.iloc[1]
    assert plain["stable"] == 1 and math.isnan(plain["unstable_from_hz"])
    assert plain["max_multiplier"] < 1
    assert dec["stable"] == 0 and BAND[0] < dec["unstable_from_hz"] < BAND[1]
    assert dec["max_multiplier"] > 1.5
    unstable = table[table["stable"] == 0]  # the table filters on it
    assert unstable["index"].tolist() == [1]


def test_unstable_band_is_a_fold_below_which_the_orbits_are_stable():
    """The decoupler's row: the orbits below ``unstable_from_hz`` are stable, those from it
    lose stability through +1 (a real multiplier beyond 1: the fold's middle branch)."""
    row = loss_peak(DECOUPLER, amplitude=AMP, freq=BAND, points=POINTS, harmonics=H)
    *_, res = _independent(DECOUPLER)
    below = res.freq < row["unstable_from_hz"]
    assert below.any() and res.stable[0, below].all()
    mu = res.floquet_multipliers[0, ~below, 0]
    assert np.all(mu.real > 1) and np.allclose(mu.imag, 0)
    assert (res.instability[0, ~below] == "fold").all()


def test_model_limits_is_the_union_of_the_points_masks():
    """Plain mount at 2 mm over 2-30 Hz: the fluid's stroke passes the track's length on part
    of the band; the row names every kind some point passes, and nothing else."""
    f = np.linspace(2.0, 30.0, 29)
    row = loss_peak(PLAIN, amplitude=2e-3, freq=(2.0, 30.0), points=29, harmonics=3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = mountctl.dynamic_stiffness(PLAIN, f, [2e-3], 3)
    per_point = {k for k, m in res.validity.items() if k != "cavitation" and m.any()}
    assert per_point and set(row["model_limits"].split(";")) == per_point
    assert row["stable"] and row["cavitation"] == bool(res.validity["cavitation"].any())


def test_linear_row_is_stable_without_multipliers():
    row = loss_peak(PLAIN, points=29)
    assert row["stable"] and math.isnan(row["max_multiplier"])
    assert math.isnan(row["unstable_from_hz"])
    res = mountctl.dynamic_stiffness(PLAIN, np.linspace(2.0, 30.0, 29))
    assert row["model_limits"] == ";".join(
        k for k, m in res.validity.items() if k != "cavitation" and m.any()
    )
