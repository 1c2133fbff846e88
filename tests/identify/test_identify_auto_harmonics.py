"""fit_mount(harmonics="auto"): each table row at its own H. The grouped residuals equal a
fixed-H model row by row; the fit recovers the mount from a table computed at a high fixed H."""

import dataclasses
import warnings

import numpy as np
import pytest

from mountctl.identify import fit_mount
from mountctl.identify.fit import _RowGroups, row_harmonics
from mountctl.identify.residuals import TableResiduals
from mountctl.io import StiffnessTable
from mountctl.mount.presets import yim2002_mount
from mountctl.mount.stiffness import dynamic_stiffness
from mountctl.nonlinear import HBOptions
from mountctl.warnings import CavitationWarning

FREE = ("k_rubber", "k_bulge", "track_length")
TRUTH = yim2002_mount(friction=0.03)


def _table(freq, amps, h, pressure=False):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CavitationWarning)
        res = dynamic_stiffness(TRUTH, freq, amps, harmonics=h)
    a, f = np.meshgrid(res.amplitude, res.freq, indexing="ij")
    p = res.chamber_pressure.ravel() if pressure else None
    return StiffnessTable(f.ravel(), a.ravel(), res.magnitude.ravel(), res.loss_angle.ravel(), p)


def test_grouped_residuals_are_each_rows_fixed_h_residuals():
    data = _table(np.array([3.0, 9.0, 14.0, 40.0]), [0.2e-3, 2e-3], 15, pressure=True)
    hrow = row_harmonics(TRUTH, data, HBOptions(harmonic_tolerance=1e-6))
    assert np.unique(hrow).size >= 2
    start = dataclasses.replace(TRUTH, k_rubber=4.4e5)
    theta = np.log([getattr(start, n) for n in FREE])
    grouped = _RowGroups(TRUTH, FREE, data, hrow, None, "auto", 1.0)
    r, jac = grouped(theta), grouped.jacobian(theta)
    n = len(data)
    assert r.shape == (3 * n,) and grouped.n_pressure == n
    for h in np.unique(hrow):
        ref = TableResiduals(TRUTH, FREE, data, int(h), None, "auto", 1.0)
        rows = np.flatnonzero(hrow == h)
        place = np.concatenate([rows, n + rows, 2 * n + rows])
        np.testing.assert_allclose(r[place], ref(theta)[place], rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(jac[place], ref.jacobian(theta)[place], rtol=1e-10, atol=1e-13)


def test_auto_fit_recovers_the_mount_from_a_high_h_table():
    """A table of the truth at H = 15 (beyond every row's H): the per-row fit lands on the
    truth within the truncation it allows (tolerance 1e-4 on K*; measured 2e-5, against
    1.1e-3 with H = 3 for every row), each row's H the one its own convergence picks on the
    fitted mount."""
    data = _table(np.linspace(4.0, 20.0, 6), [0.2e-3, 2e-3], 15)
    start = dataclasses.replace(TRUTH, k_rubber=4.4e5, k_bulge=1.0e5, track_length=0.14)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CavitationWarning)  # 2 mm: the table's own truth
        fit = fit_mount(data, start, FREE, harmonics="auto", truncation_harmonics=0)
    assert fit.converged
    assert fit.point_harmonics.shape == (len(data),) and fit.harmonics == fit.point_harmonics.max()
    assert np.all(fit.point_harmonics >= row_harmonics(fit.mount, data))
    for name in FREE:
        assert getattr(fit.mount, name) == pytest.approx(getattr(TRUTH, name), rel=1e-4), name
    assert fit.rms_stiffness_percent < 5e-3  # H = 3 for every row: 1.1e-3 and 0.05 %


def test_auto_fit_refuses_a_fixed_truncation_h():
    data = _table(np.linspace(4.0, 20.0, 4), [1e-3], 3)
    with pytest.raises(ValueError, match="2 H \\+ 1 per row"):
        fit_mount(data, TRUTH, ["k_rubber"], harmonics="auto", truncation_harmonics=9)
