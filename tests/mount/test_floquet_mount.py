"""Stability of the mount's periodic orbits: the Floquet multipliers against an integration of
the variational equation by scipy (DOP853) along the balance's orbit, and against time
integrations of the nonlinear causal block from rest."""

import dataclasses
import math
import warnings

import matplotlib
import numpy as np
import pytest
from scipy.integrate import solve_ivp

import mountctl
from mountctl import presets
from mountctl.mount.channels import mount_plant
from mountctl.mount.stiffness import _warn, causal_plant
from mountctl.nonlinear import LurePlant, solve_periodic
from mountctl.warnings import CavitationWarning, UnstableOrbitWarning

matplotlib.use("Agg")


def _decoupler():
    return dataclasses.replace(presets.yim2002_mount(), decoupler=presets.assumed_decoupler())


def _forcing(amps, n_f):
    w = np.zeros((len(amps), n_f, 2), complex)
    w[..., 1] = -1j * np.asarray(amps)[:, None]
    return w


def _variational_multipliers(mount, sol, ia, jf, method="DOP853", rtol=1e-11):
    """Monodromy by DOP853 (or an implicit method, given the Jacobian kron(J, I) of the
    variational system: a steep cage law makes it stiff) on dx' = J(t) dx, J from the orbit's
    channel outputs at any t and central differences of the NumPy laws (independent of the
    solver's exponential product)."""
    cp = causal_plant(mount)
    a, bu, cy, dyu = cp.channel_matrices(float(sol.freq[jf]))
    assert not np.any(dyu)
    y = sol.y[ia, jf]  # (H + 1, nc)
    k = np.arange(y.shape[0])
    w = 2 * math.pi * sol.freq[jf]
    laws = [c.law for c in cp.channels]

    n = a.shape[0]

    def jac(t):
        yt = np.real(np.exp(1j * k * w * t) @ y)
        sl = [(law(v * (1 + 1e-7) + 1e-12) - law(v * (1 - 1e-7) - 1e-12)) / (2e-7 * v + 2e-12)
              for law, v in zip(laws, yt, strict=True)]  # fmt: skip
        return a + bu @ np.diag(sl) @ cy

    def rhs(t, s):
        return (jac(t) @ s.reshape(n, n)).ravel()

    kw = {} if method == "DOP853" else {"jac": lambda t, s: np.kron(jac(t), np.eye(n))}
    s = solve_ivp(rhs, (0, 1 / sol.freq[jf]), np.eye(n).ravel(), method, rtol=rtol,
                  atol=1e-13, **kw)  # fmt: skip
    mu = np.linalg.eigvals(s.y[:, -1].reshape(n, n))
    return mu[np.argsort(-np.abs(mu))]


@pytest.mark.parametrize(("amp", "freq"), [(0.1e-3, 50.0), (1e-3, 9.0), (3e-3, 2.0)])
def test_hydraulic_multipliers_against_variational_integration(amp, freq):
    m = presets.yim2002_mount()
    sol = solve_periodic(mount_plant(m), [freq], _forcing([amp], 1), 7, linear=causal_plant(m))
    mu = sol.floquet_multipliers[0, 0]
    ref = _variational_multipliers(m, sol, 0, 0)
    assert np.abs(mu) == pytest.approx(np.abs(ref), rel=0, abs=2e-4)  # against the unit circle


@pytest.mark.slow
def test_decoupler_multipliers_against_variational_integration():
    m = _decoupler()
    sol = solve_periodic(mount_plant(m), [45.0], _forcing([1e-3, 2e-3], 1), 11,
                         linear=causal_plant(m))  # fmt: skip
    for ia in range(2):
        mu = sol.floquet_multipliers[ia, 0]
        ref = _variational_multipliers(m, sol, ia, 0, "Radau", rtol=1e-9)
        assert abs(mu[0]) == pytest.approx(abs(ref[0]), rel=1e-2)


def test_hydraulic_preset_stable_everywhere():
    """The plain mount's orbits are stable on the whole map (largest multiplier ~0.91, at
    0.1 mm and 50 Hz where one period is shortest against the fluid's decay time)."""
    f = np.linspace(1.0, 50.0, 50)
    a = [0.1e-3, 0.5e-3, 1e-3, 2e-3, 3e-3]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CavitationWarning)
        res = mountctl.dynamic_stiffness(presets.yim2002_mount(), f, a, 7)
    assert res.stable.all()
    assert 0.85 < res.max_multiplier.max() < 0.95
    assert (res.instability == "").all()


def test_linear_result_is_stable():
    res = mountctl.dynamic_stiffness(presets.yim2002_mount(), [1.0, 10.0])
    assert res.stable.all() and np.isnan(res.max_multiplier).all()


def _simulate(plant, f, x_amp, periods, n=64):
    """DOP853 of the causal block (rubber matched at f) driven x_top = X sin(omega t) from rest;
    returns the channel outputs (n_c, periods n + 1) at n samples per period."""
    a, b, c, d = plant.state_matrices(f)
    iw, iu, iy = plant._iw, plant._iu, plant._iy
    laws = [ch.law for ch in plant.channels]
    w = 2 * math.pi * f

    def ex(t):
        return np.array([x_amp * np.sin(w * t), x_amp * w * np.cos(w * t)])

    def rhs(t, s):
        y = c[iy] @ s + d[np.ix_(iy, iw)] @ ex(t)
        u = np.array([float(law(v)) for law, v in zip(laws, y, strict=True)])
        return a @ s + b[:, iw] @ ex(t) + b[:, iu] @ u

    t = np.arange(periods * n + 1) / (n * f)
    s = solve_ivp(rhs, (0, t[-1]), np.zeros(a.shape[0]), "DOP853", t_eval=t, rtol=1e-9,
                  atol=1e-12)  # fmt: skip
    return s.y, c[iy] @ s.y + d[np.ix_(iy, iw)] @ np.vstack([ex(tt) for tt in t]).T


@pytest.mark.slow
@pytest.mark.parametrize("amp", [1e-3, 2e-3])
def test_decoupler_time_integration_settles_on_the_stable_orbit(amp):
    """At 45 Hz the balance's period-1 orbit is stable (largest |multiplier| 0.74 at 1 mm,
    0.52 at 2 mm); from rest the causal block settles on a period-1 orbit (equal states
    period after period) whose first harmonic is the balance's on the same causal block."""
    m, f, n = _decoupler(), 45.0, 64
    cp = causal_plant(m)
    fixed = LurePlant(cp._build(f), excitation={"x_top": 0, "v_top": 1}, channels=cp.channels,
                      outputs=["f_base"])  # fmt: skip
    sol = solve_periodic(fixed, [f], _forcing([amp], 1), 21)
    assert sol.stable[0, 0]
    states, y = _simulate(cp, f, amp, 80, n)
    strobe = states[:, ::n][:, -6:]
    assert np.allclose(strobe, strobe[:, -1:], rtol=0, atol=1e-9)  # period 1
    last = y[:, -n - 1 : -1]
    theta = 2 * math.pi * np.arange(n) / n
    y1 = 2 * np.mean(last * np.exp(-1j * theta), axis=1)
    assert y1[0] == pytest.approx(sol.y[0, 0, 1, 0], rel=2e-2)  # chamber velocity


def test_unstable_orbit_warns_and_is_marked(monkeypatch):
    """An unstable orbit is named in one warning (point, kind, multiplier) and ringed."""
    m = presets.yim2002_mount()
    res = mountctl.dynamic_stiffness(m, [5.0, 10.0], [0.1e-3], 3)
    mu = res.floquet_multipliers.copy()
    mu[0, 1, 0] = -1.5
    bad = dataclasses.replace(res, floquet_multipliers=mu)
    assert bad.stable.tolist() == [[True, False]]
    assert bad.instability[0, 1] == "period doubling"
    with pytest.warns(UnstableOrbitWarning, match=r"X = 0.1 mm, 10 Hz \(period doubling"):
        _warn(bad, "dynamic_stiffness")
    axs = bad.plot()
    labels = [t.get_text() for t in axs[0].get_legend().get_texts()]
    assert "unstable periodic orbit (Floquet)" in labels


def test_engine_response_carries_stability_and_tail():
    """The engine on the mount: stable orbits, and multipliers inside the unit circle that
    approach 1 as the period shortens (exp(lambda T) of the lightly damped modes)."""
    m, e = presets.yim2002_mount(), presets.yim2002_engine()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CavitationWarning)
        res = mountctl.engine_response(m, e, [1000.0, 3000.0, 6000.0], 5)
    assert res.stable.all() and np.all(np.diff(res.max_multiplier) > 0)
    assert res.harmonic_tail.shape == (3,) and res.harmonic_tail.max() < 0.05


@pytest.mark.parametrize(
    ("freq", "unstable"),
    [(130.0, False), (140.0, True),
     pytest.param(145.0, True, marks=pytest.mark.slow)],
)  # fmt: skip
def test_decoupler_fold_above_130_hz_against_variational_integration(freq, unstable):
    """The decoupler preset at 1 mm, H = 3 (the point the sweeps', tuning's and fit's stability
    tests rely on): its orbit loses stability through +1 (a fold) between 130 and 140 Hz; the
    largest multiplier equals an implicit (Radau) integration of the variational equation
    along the same orbit. The cage law turns within a small part of the period, so the
    exponential product refines its sub-intervals there (64 would give 1.427 at 140 Hz
    against 1.4723)."""
    m = _decoupler()
    sol = solve_periodic(mount_plant(m), [freq], _forcing([1e-3], 1), 3, linear=causal_plant(m))
    mu = sol.floquet_multipliers[0, 0]
    ref = _variational_multipliers(m, sol, 0, 0, "Radau", rtol=1e-9)
    assert abs(mu[0]) == pytest.approx(abs(ref[0]), rel=2e-3)
    assert (abs(ref[0]) > 1.0) == unstable and bool(sol.stable[0, 0]) == (not unstable)
    if unstable:
        assert ref[0].real > 1.0 and abs(ref[0].imag) < 1e-6  # through +1: a fold
