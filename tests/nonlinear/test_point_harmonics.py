"""Per-point harmonic convergence (solve_periodic(harmonics="auto")): against a brute-force time
integration of the mount (scipy DOP853, rtol 1e-10, to a periodic steady state, first harmonic
by FFT) within each point's reported truncation estimate, and against fixed-H solves."""

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from mountctl.mount.block_matrices import hydraulic_matrices
from mountctl.mount.channels import mount_plant
from mountctl.mount.presets import yim2002_mount
from mountctl.mount.stiffness import causal_plant
from mountctl.nonlinear import HBOptions, solve_periodic
from mountctl.nonlinear import harmonic_balance as hb
from mountctl.warnings import HarmonicTruncationWarning

# eta = 0: the elastic rubber has a time-domain form, so an integration is the exact oracle
MOUNT = dataclasses.replace(yim2002_mount(), eta_rubber=0.0, eta_bulge=0.0)


def _forcing(amps, n_f):
    w = np.zeros((len(amps), n_f, 2), complex)
    w[..., 1] = -1j * np.asarray(amps)[:, None]
    return w


def _integrated_stiffness(amp, freq, x0, periods=40, n=1024):
    """K* = F_1 / X of the causal block driven x_top = X sin(omega t), from (x_c, v_c) = x0,
    integrated until the state repeats period after period, F_1 by FFT of the last period."""
    sys = hydraulic_matrices(MOUNT, track="open", rubber="elastic", base="fixed")
    a, b, c, d = (np.asarray(m, float) for m in (sys.A, sys.B, sys.C, sys.D))
    ins, outs = list(sys.input_labels), list(sys.output_labels)
    assert list(sys.state_labels) == ["x_chamber", "v_chamber"]
    ix, iv, iu = ins.index("x_top"), ins.index("v_top"), ins.index("f_track")
    iy, i_f = outs.index("v_chamber"), outs.index("f_base")
    law = mount_plant(MOUNT).channels[0].law
    w = 2 * math.pi * freq

    def drive(t):
        return amp * np.sin(w * t), amp * w * np.cos(w * t)

    def rhs(t, s):
        xt, vt = drive(t)
        u = float(law(c[iy] @ s + d[iy, ix] * xt + d[iy, iv] * vt))
        return a @ s + b[:, ix] * xt + b[:, iv] * vt + b[:, iu] * u

    t = np.arange(periods * n + 1) / (n * freq)
    s = solve_ivp(rhs, (0, t[-1]), x0, "DOP853", t_eval=t, rtol=1e-10, atol=1e-14)
    strobe = s.y[:, ::n]
    assert np.allclose(strobe[:, -1], strobe[:, -2], rtol=1e-8, atol=0)  # periodic
    last = slice(-n - 1, -1)
    xt, vt = drive(t[last])
    u = np.array([float(law(v)) for v in c[iy] @ s.y[:, last] + d[iy, ix] * xt + d[iy, iv] * vt])
    fb = c[i_f] @ s.y[:, last] + d[i_f, ix] * xt + d[i_f, iv] * vt + d[i_f, iu] * u
    f1 = 2 * np.mean(fb * np.exp(-2j * math.pi * np.arange(n) / n))
    return f1 / (-1j * amp)


@pytest.mark.parametrize(("amp", "freq"), [(2e-3, 9.0), (0.5e-3, 20.0)])
def test_auto_against_time_integration(amp, freq):
    """The auto result's K* is within the reported truncation estimate of the integration."""
    sol = solve_periodic(mount_plant(MOUNT), [freq], _forcing([amp], 1), "auto")
    k_hb = sol.z[0, 0, 1, 0] / (-1j * amp)
    est = sol.truncation[0, 0]
    assert 0 < est < sol.options.harmonic_tolerance and sol.point_harmonics[0, 0] >= 3
    zc, yc = sol.z[0, 0, :, 2], sol.y[0, 0, :, 0]  # x_chamber, v_chamber phasors
    x0 = [float(np.real(zc.sum())), float(np.real(yc.sum()))]  # the orbit at t = 0
    k_ref = _integrated_stiffness(amp, freq, x0)
    assert abs(k_hb / k_ref - 1) <= est


def test_each_point_stops_at_its_first_converged_h():
    """Each point's H and change are those of fixed-H grid solves: the change from H - 2 to H
    is below the tolerance, from H - 4 to H - 2 it is not, and the harmonics are the fixed-H
    solve's at that point."""
    plant, f, a = mount_plant(MOUNT), np.array([2.0, 9.0, 14.0, 30.0, 50.0]), [0.1e-3, 2e-3]
    opts = HBOptions(harmonic_tolerance=1e-5)
    auto = solve_periodic(plant, f, _forcing(a, f.size), "auto", opts)
    hs = np.unique(auto.point_harmonics)
    assert hs.size >= 2  # the points do differ
    fixed = {
        h: solve_periodic(plant, f, _forcing(a, f.size), h, opts) for h in range(1, hs[-1] + 1, 2)
    }
    z1 = {h: s.z[..., 1, 0] for h, s in fixed.items()}
    for (ia, jf), h in np.ndenumerate(auto.point_harmonics):
        change = abs(z1[h][ia, jf] - z1[h - 2][ia, jf]) / abs(z1[h][ia, jf])
        assert auto.truncation[ia, jf] == pytest.approx(change, rel=1e-9)
        assert change < 1e-5
        if h > 3:
            assert abs(z1[h - 2][ia, jf] - z1[h - 4][ia, jf]) / abs(z1[h - 2][ia, jf]) >= 1e-5
        np.testing.assert_allclose(auto.z[ia, jf, : h + 1], fixed[h].z[ia, jf], rtol=1e-12, atol=0)
        assert not np.any(auto.z[ia, jf, h + 1 :])
    assert auto.harmonics == hs[-1] and auto.z.shape[2] == hs[-1] + 1


def test_auto_multipliers_are_those_at_each_points_h():
    plant, lin = mount_plant(MOUNT), causal_plant(MOUNT)
    f, a = np.array([5.0, 45.0]), [1e-3]
    auto = solve_periodic(plant, f, _forcing(a, 2), "auto", linear=lin)
    for j, h in enumerate(auto.point_harmonics[0]):
        ref = solve_periodic(plant, f[j : j + 1], _forcing(a, 1), int(h), linear=lin)
        np.testing.assert_allclose(auto.floquet_multipliers[0, j], ref.floquet_multipliers[0, 0],
                                   rtol=1e-10, atol=1e-12)  # fmt: skip


def test_unsettled_point_is_named_and_kept():
    """A point still changing at max_harmonics keeps that H and its change, named in one
    warning; the other points are returned as usual."""
    opts = HBOptions(harmonic_tolerance=1e-12, max_harmonics=5)
    with pytest.warns(HarmonicTruncationWarning, match=r"still changes by harmonic_tolerance = "
                      r"1e-12 or more at H = 5 .* 9 Hz, amplitude 0\.002 m \(change [0-9.e-]+"
                      ):  # fmt: skip
        sol = solve_periodic(mount_plant(MOUNT), [9.0], _forcing([2e-3], 1), "auto", opts,
                             labels=[2e-3])  # fmt: skip
    ref = solve_periodic(mount_plant(MOUNT), [9.0], _forcing([2e-3], 1), 5, opts)
    assert sol.point_harmonics.tolist() == [[5]]
    np.testing.assert_allclose(sol.z[0, 0, :6], ref.z[0, 0], rtol=1e-12, atol=1e-15)
    three = solve_periodic(mount_plant(MOUNT), [9.0], _forcing([2e-3], 1), 3, opts)
    z1, z3 = ref.z[0, 0, 1, 0], three.z[0, 0, 1, 0]
    assert sol.truncation[0, 0] == pytest.approx(abs(z1 - z3) / abs(z1), rel=1e-9)


def test_a_point_that_does_not_converge_at_a_higher_h_keeps_its_last_h(monkeypatch):
    """The decoupler near its fold: where the balance does not converge at a higher H the
    point keeps its last converged H (truncation NaN at H = 1), named in one warning; the
    rest of the grid is returned."""
    solve = hb._solve_fixed

    def failing_above_3(plant, freq, forcing, h, opts, labels, describe, linear, check=True):
        sol = solve(plant, freq, forcing, h, opts, labels, describe, linear, check)
        if h > 3:  # the second point's balance fails above H = 3
            r = sol.residual.copy()
            r[0, np.isclose(freq, 20.0)] = 1.0
            sol = dataclasses.replace(sol, residual=r)
        return sol

    monkeypatch.setattr(hb, "_solve_fixed", failing_above_3)
    opts = HBOptions(harmonic_tolerance=1e-9)
    with pytest.warns(HarmonicTruncationWarning, match=r"did not converge at a higher H at 1 "
                      r"point\(s\): 20 Hz, amplitude 0\.001 m \(kept H = 3\)"):  # fmt: skip
        sol = solve_periodic(mount_plant(MOUNT), [9.0, 20.0], _forcing([1e-3], 2), "auto", opts,
                             labels=[1e-3])  # fmt: skip
    assert sol.point_harmonics[0, 1] == 3 and sol.point_harmonics[0, 0] > 3
    three = solve(mount_plant(MOUNT), np.array([20.0]), _forcing([1e-3], 1), 3, opts, None, None,
                  None)  # fmt: skip
    np.testing.assert_allclose(sol.z[0, 1, :4], three.z[0, 0], rtol=1e-12, atol=1e-15)
    assert np.all(sol.z[0, 1, 4:] == 0) and np.isfinite(sol.truncation[0, 1])


def test_fixed_h_reports_its_h_and_no_truncation():
    sol = solve_periodic(mount_plant(MOUNT), [9.0, 20.0], _forcing([1e-3], 2), 5)
    assert sol.point_harmonics.tolist() == [[5, 5]] and sol.truncation is None


@pytest.mark.parametrize(
    ("kw", "match"),
    [({"harmonic_tolerance": 0.0}, "harmonic_tolerance"), ({"harmonic_tolerance": True},
     "harmonic_tolerance"), ({"max_harmonics": 4}, "odd"), ({"max_harmonics": 1}, "odd")],
)  # fmt: skip
def test_bad_auto_options(kw, match):
    with pytest.raises(ValueError, match=match):
        HBOptions(**kw)
