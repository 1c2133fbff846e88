"""Harmonic balance against independent oracles: closed-form eq. (7), the linear limit, and a
brute-force time integration of eqs. (5)-(9) written here, independent of the solver."""

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import mountctl
from mountctl.mount.stiffness import nonlinear_dynamic_stiffness
from mountctl.nonlinear.harmonic_balance import HBOptions

F_CONST = 0.03  # constant friction factor for the oracle runs


def _mount_eta0(friction=F_CONST):
    m = mountctl.presets.yim2002_mount(friction=friction)
    return dataclasses.replace(m, eta_rubber=0.0, eta_bulge=0.0)


def _cq(m):
    return (
        (F_CONST * m.track_length / m.track_diameter + m.minor_loss)
        * 0.5
        * m.density
        * (m.track_area * (m.chamber_area / m.track_area) ** 3)
    )


def test_amplitude_to_zero_recovers_linear(mount):
    f = np.linspace(2, 40, 15)
    lin = mountctl.dynamic_stiffness(mount, f)
    # the minor loss K |u| u vanishes faster than the laminar part: relative ~ X
    for amp, rtol in ((1e-9, 3e-5), (1e-11, 3e-7)):
        small = mountctl.dynamic_stiffness(mount, f, amp)
        assert np.abs(small.stiffness / lin.stiffness - 1).max() < rtol
    small5 = mountctl.dynamic_stiffness(mount, f, 1e-11, harmonics=5)
    assert np.abs(small5.stiffness / lin.stiffness - 1).max() < 3e-7
    big = mountctl.dynamic_stiffness(mount, f, 1e-3)
    assert np.abs(big.stiffness / lin.stiffness - 1).max() > 0.1


def test_one_term_matches_closed_form_eq7():
    m = mountctl.presets.yim2002_mount(friction=F_CONST)
    km = m.k_rubber * (1 + 1j * m.eta_rubber)
    kb = m.k_bulge * (1 + 1j * m.eta_bulge)
    me, cq = m.equivalent_fluid_mass, _cq(m)
    freq = np.array([3.0, 8.0, 10.0, 12.0, 25.0])
    amps = np.array([0.1e-3, 1e-3, 2e-3])
    res = mountctl.dynamic_stiffness(m, freq, amps, harmonics=1)
    for i, x in enumerate(amps):
        for j, f in enumerate(freq):
            w = 2 * math.pi * f

            def gap(xc, w=w, x=x):
                ce = (
                    4
                    / (3 * math.pi)
                    * (F_CONST * 125 / 3 + 1.5)
                    * 1040
                    * 9e-6
                    * (1250 / 9) ** 3
                    * xc
                    * w
                )
                return xc - x * abs(kb / (kb - w**2 * me + 1j * w * ce))

            xc = brentq(gap, 1e-12, 10 * x, xtol=1e-16, rtol=1e-14)
            ce = 8 / (3 * math.pi) * cq * xc * w
            z = -(w**2) * me + 1j * w * ce
            k_closed = km + kb * z / (kb + z)
            assert res.stiffness[i, j] == pytest.approx(k_closed, rel=1e-8)
            assert abs(res.chamber_gain[i, j]) * x == pytest.approx(xc, rel=1e-8)


def test_one_term_fast_path_equals_aft_h1(mount):
    f = np.array([4.0, 9.0, 11.0, 30.0])
    a = np.array([0.2e-3, 1.5e-3])
    fast = mountctl.dynamic_stiffness(mount, f, a, 1)
    from mountctl.mount.channels import mount_plant
    from mountctl.nonlinear.aft import _solve_aft

    plant = mount_plant(mount)
    w = 2 * math.pi * f[:, None] * np.arange(2)
    g_yw, g_yu, _, _ = plant.gains(w.ravel())
    r = g_yw.reshape(4, 2, 1)[None] * np.stack([0 * a[:, None] + 0j, -1j * a[:, None]], -1)[
        :, None, :, :
    ].transpose(0, 1, 3, 2).reshape(2, 1, 2, 1)
    r = (
        np.broadcast_to(g_yw.reshape(4, 2, 1)[None], (2, 4, 2, 1))
        * np.stack([np.zeros((2, 4)), -1j * np.repeat(a[:, None], 4, 1)], -1)[..., None]
    )
    for method in ("batched", "batched-vm", "rootfinder"):
        y, _, _ = _solve_aft(plant, r, g_yu.reshape(4, 2, 1, 1), (0, 1), 1024, HBOptions(), method)
        y_fast = fast.chamber_gain * (-1j * a[:, None]) * (1j * 2 * math.pi * f)
        assert np.allclose(y[..., 1, 0], y_fast, rtol=1e-6)


def test_converges_with_harmonics(mount):
    f = np.array([5.0, 10.0, 20.0])
    k = [mountctl.dynamic_stiffness(mount, f, 2e-3, h).stiffness for h in (3, 7, 11, 15)]
    d1 = np.abs(k[1] / k[0] - 1).max()
    d2 = np.abs(k[2] / k[1] - 1).max()
    d3 = np.abs(k[3] / k[2] - 1).max()
    assert d3 < d2 < d1 and d3 < 1e-5


def test_sample_count_converged(mount):
    f, a = [3.0, 8.0, 15.0], [3e-3]
    base = nonlinear_dynamic_stiffness(mount, f, a, 11)
    n = HBOptions().n_samples(11)
    double = nonlinear_dynamic_stiffness(mount, f, a, 11, HBOptions(samples=2 * n))
    f1, f2 = base.force_harmonics[..., 1], double.force_harmonics[..., 1]
    assert np.abs(f2 / f1 - 1).max() < 1e-8


# --- brute-force time integration of eqs. (5)-(9), eta = 0, constant friction -------------


def _steady_first_harmonic(rhs, y0, omega, out, periods, tail=4):
    period = 2 * math.pi / omega
    sol = solve_ivp(
        rhs, (0, periods * period), y0, method="DOP853", rtol=1e-11, atol=1e-14, dense_output=True
    )
    assert sol.success
    coeffs = []
    for p in (periods - tail, periods - 1):  # first harmonic over two late periods
        t = p * period + period * np.arange(2048) / 2048
        x = out(t, sol.sol(t))
        coeffs.append(2 * np.mean(x * np.exp(-1j * omega * t)))
    assert abs(coeffs[1] / coeffs[0] - 1) < 2e-6, "time integration not yet periodic"
    return coeffs[1]


def _mount_oracle(m, x_amp, f, periods):
    w = 2 * math.pi * f
    km, kb, me, cq = m.k_rubber, m.k_bulge, m.equivalent_fluid_mass, _cq(m)

    def rhs(t, y):
        xr = x_amp * math.sin(w * t)
        return [y[1], (kb * (xr - y[0]) - cq * abs(y[1]) * y[1]) / me]

    def force(t, y):
        xr = x_amp * np.sin(w * t)
        return km * xr + kb * (xr - y[0])

    f1 = _steady_first_harmonic(rhs, [0.0, 0.0], w, force, periods)
    return f1 / (-1j * x_amp)


def _engine_oracle(m, e, rpm, periods):
    wc = 2 * math.pi * rpm / 60
    w = 2 * wc
    f0 = 4 * e.reciprocating_mass * wc**2 * e.crank_radius**2 / e.rod_length
    km, kb, me, cq, mm = m.k_rubber, m.k_bulge, m.equivalent_fluid_mass, _cq(m), e.mass

    def rhs(t, y):
        x, xc, v, vc = y
        return [
            v,
            vc,
            (-(km + kb) * x + kb * xc + f0 * math.cos(w * t)) / mm,
            (kb * (x - xc) - cq * abs(vc) * vc) / me,
        ]

    def force(t, y):
        return (km + kb) * y[0] - kb * y[1]

    return _steady_first_harmonic(rhs, [0, 0, 0, 0], w, force, periods)


@pytest.mark.parametrize(("amp", "freq"), [(1e-3, 10.0), (3e-3, 5.0)])
def test_dynamic_stiffness_vs_time_integration(amp, freq):
    m = _mount_eta0()
    k_ref = _mount_oracle(m, amp, freq, periods=60)
    k_hb = mountctl.dynamic_stiffness(m, [freq], amp, harmonics=11).stiffness[0, 0]
    assert k_hb == pytest.approx(k_ref, rel=1e-4)
    k_one = mountctl.dynamic_stiffness(m, [freq], amp, harmonics=1).stiffness[0, 0]
    assert abs(k_one / k_ref - 1) > 1e-4  # the one-term error is real, and reported


def test_engine_response_vs_time_integration():
    m = _mount_eta0()
    e = mountctl.presets.yim2002_engine()
    f_ref = _engine_oracle(m, e, 300.0, periods=80)
    res = mountctl.engine_response(m, e, [300.0], harmonics=11)
    assert res.transmitted_force[0] == pytest.approx(abs(f_ref), rel=1e-4)


@pytest.mark.slow
@pytest.mark.parametrize("amp", [0.1e-3, 0.5e-3, 1e-3, 2e-3, 3e-3])
@pytest.mark.parametrize("freq", [5.0, 8.0, 11.0, 14.0, 20.0])
def test_dynamic_stiffness_vs_time_integration_long(amp, freq):
    m = _mount_eta0()
    k_ref = _mount_oracle(m, amp, freq, periods=120)
    k_hb = mountctl.dynamic_stiffness(m, [freq], amp, harmonics=11).stiffness[0, 0]
    assert k_hb == pytest.approx(k_ref, rel=1e-4)


@pytest.mark.slow
@pytest.mark.parametrize("rpm", [200.0, 300.0, 350.0, 400.0, 500.0, 600.0])
def test_engine_response_vs_time_integration_long(rpm):
    m = _mount_eta0()
    e = mountctl.presets.yim2002_engine()
    f_ref = _engine_oracle(m, e, rpm, periods=200)
    res = mountctl.engine_response(m, e, [rpm], harmonics=11)
    assert res.transmitted_force[0] == pytest.approx(abs(f_ref), rel=1e-4)


def test_paper_headline_near_300_rpm(mount, rubber, engine):
    # the paper: "the displacement of the engine and the transmitted force are decreased
    # near the 300 rpm" with the hydraulic mount
    rpm = np.linspace(270.0, 330.0, 7)
    h = mountctl.engine_response(mount, engine, rpm)
    r = mountctl.engine_response(rubber, engine, rpm)
    assert np.all(h.displacement < r.displacement)
    assert np.all(h.transmitted_force < r.transmitted_force)
    assert h.displacement[3] < 0.5 * r.displacement[3]
    assert h.transmitted_force[3] < 0.6 * r.transmitted_force[3]
    # and the rubber mount's resonance is sqrt(K_m / M_en) (as an engine order 2)
    rpm = np.linspace(250, 450, 801)
    r = mountctl.engine_response(rubber, engine, rpm)
    f_n = math.sqrt(rubber.k_rubber / engine.mass) / (2 * math.pi)
    assert rpm[np.argmax(r.displacement)] == pytest.approx(f_n * 60 / 2, rel=0.01)


def test_non_convergence_raises_with_context(mount, monkeypatch):
    with pytest.raises(
        mountctl.ConvergenceError, match=r"did not converge at X = 2 mm, 10 Hz .*residual"
    ) as err:
        nonlinear_dynamic_stiffness(mount, [10.0], [2e-3], 1, HBOptions(max_iter=1, tol=1e-14))
    assert isinstance(err.value, RuntimeError) and isinstance(err.value, ValueError)
    # the batched AFT Newton: a point whose residual stays large, even after continuation
    from mountctl.nonlinear import batched

    def stalled(prob, x, r, g, svec, n, tol, max_iter, accept):
        return np.full(x.shape[0], 1.0), np.zeros_like(x), np.zeros(x.shape[0], bool)

    monkeypatch.setattr(batched, "_newton", stalled)
    where = r"at X = 2 mm, 10 Hz \(harmonics=5\).*residual 1"
    with pytest.raises(ValueError, match=where):
        nonlinear_dynamic_stiffness(mount, [10.0], [2e-3], 5)


def test_bad_inputs(mount, engine):
    with pytest.raises(ValueError, match="amplitude"):
        mountctl.dynamic_stiffness(mount, [10.0], -1e-3)
    with pytest.raises(ValueError, match="freq"):
        mountctl.dynamic_stiffness(mount, [], 1e-3)
    with pytest.raises(ValueError, match="freq"):
        mountctl.dynamic_stiffness(mount, [np.inf], 1e-3)
    with pytest.raises(ValueError, match="harmonics"):
        mountctl.dynamic_stiffness(mount, [10.0], 1e-3, harmonics=0)
    with pytest.raises(ValueError, match="rpm"):
        mountctl.engine_response(mount, engine, [-100.0])
    with pytest.raises(ValueError, match="force model"):
        mountctl.engine_response(mount, engine, [300.0], force="gas")


def test_rubber_mount_same_call(rubber):
    f = np.linspace(1, 40, 5)
    res = mountctl.dynamic_stiffness(rubber, f, [1e-3, 2e-3], harmonics=3)
    assert np.allclose(res.stiffness, rubber.k_rubber * (1 + 1j * rubber.eta_rubber))


@pytest.mark.parametrize("half", [False, True])
@pytest.mark.parametrize("decoupler", [False, True])
def test_aft_jacobians_match_finite_differences(mount, decoupler, half):
    import casadi as ca

    from mountctl.mount.channels import nonlinear_channels
    from mountctl.nonlinear.aft import _aft_solver
    from mountctl.nonlinear.describing import _law_key

    m = mount
    if decoupler:
        m = dataclasses.replace(mount, decoupler=mountctl.presets.assumed_decoupler())
    keys = tuple(_law_key(c.law) for c in nonlinear_channels(m))
    ks, n, span = ((1, 3, 5), 64, math.pi) if half else ((0, 1, 2, 3), 128, 2 * math.pi)
    _, resf = _aft_solver(keys, ks, n, 1e-10, 60, span)
    nx, n_p = resf.size1_in(0), resf.size1_in(1)
    rng = np.random.default_rng(1)
    xv = rng.normal(size=nx) * 0.3
    pv = rng.normal(size=n_p)
    pv[: len(keys)] = np.abs(pv[: len(keys)]) + 0.5  # positive scales
    pv[: len(keys)] *= [0.05, 1e-3][: len(keys)]
    xs, ps = ca.MX.sym("x", nx), ca.MX.sym("p", n_p)
    jac = ca.Function(
        "j", [xs, ps], [ca.jacobian(resf(xs, ps), xs), ca.jacobian(resf(xs, ps), ps)]
    )
    jx, jp = (np.array(v) for v in jac(xv, pv))

    # central differences, steps relative to each entry (the scales are ~1e-3)
    def central(fun, v):
        cols = []
        for i in range(v.size):
            step = 1e-6 * max(abs(v[i]), 1e-3)
            e = np.zeros(v.size)
            e[i] = step
            cols.append((np.array(fun(v + e)).ravel() - np.array(fun(v - e)).ravel()) / (2 * step))
        return np.column_stack(cols)

    fd_x = central(lambda x: resf(x, pv), xv)
    fd_p = central(lambda q: resf(xv, q), pv)
    assert np.abs(jx - fd_x).max() < 1e-6 * np.abs(fd_x).max()
    assert np.abs(jp - fd_p).max() < 1e-6 * np.abs(fd_p).max()


def test_half_wave_symmetry_is_exact(mount, engine):
    f = np.array([4.0, 9.0, 12.0, 30.0])
    a = [0.3e-3, 2e-3]
    full = HBOptions(symmetry=False)
    sym = nonlinear_dynamic_stiffness(mount, f, a, 7)
    ref = nonlinear_dynamic_stiffness(mount, f, a, 7, full)
    assert np.allclose(sym.stiffness, ref.stiffness, rtol=1e-9)
    # the full balance finds the mean and even harmonics zero, as symmetry says
    assert np.abs(ref.force_harmonics[..., 0::2]).max() < 1e-9 * np.abs(ref.force_harmonics).max()
    dec = dataclasses.replace(mount, decoupler=mountctl.presets.assumed_decoupler())
    s2 = nonlinear_dynamic_stiffness(dec, f[:2], a, 5)
    r2 = nonlinear_dynamic_stiffness(dec, f[:2], a, 5, full)
    assert np.allclose(s2.stiffness, r2.stiffness, rtol=1e-8)
    e1 = mountctl.engine_response(mount, engine, [250.0, 420.0], harmonics=5)
    e2 = mountctl.engine_response(mount, engine, [250.0, 420.0], harmonics=5, options=full)
    assert np.allclose(e1.transmitted_force, e2.transmitted_force, rtol=1e-9)
    # the exact crank-slider force has even harmonics: they are balanced, not dropped
    ex = mountctl.engine_response(mount, engine, [420.0], harmonics=4, force="exact")
    assert abs(ex.force_harmonics[0, 2]) > 1e-3 * abs(ex.force_harmonics[0, 1])
