"""The monodromy's fast paths against the reference ones: the one-term orbit's quarter-period
product against the full period's, the laws' table slopes against their compiled kernel, the
closed-form 2 x 2 exponentials and eigenvalues against scipy and LAPACK, the balanced
exponentials of larger plants against the plain ones, and the one-term multipliers against
DOP853 on the variational equation."""

import dataclasses
import math

import numpy as np
import pytest
import scipy.linalg
from scipy.integrate import solve_ivp

from mountctl.mount.channels import mount_plant
from mountctl.mount.presets import assumed_decoupler, yim2002_mount
from mountctl.mount.stiffness import causal_plant
from mountctl.nonlinear import HBOptions, solve_periodic
from mountctl.nonlinear import floquet as fq
from mountctl.nonlinear.kernels import law_kernel, law_params

FREQ = np.linspace(1.0, 50.0, 40)
AMPS = [0.1e-3, 1e-3, 3e-3]


def _forcing(amps, n_f):
    w = np.zeros((len(amps), n_f, 2), complex)
    w[..., 1] = -1j * np.asarray(amps)[:, None]
    return w


def _orbits(mount, h):
    sol = solve_periodic(mount_plant(mount), FREQ, _forcing(AMPS, FREQ.size), h,
                         HBOptions(stability=False))  # fmt: skip
    return sol.y.reshape(-1, *sol.y.shape[2:]), np.tile(np.arange(FREQ.size), len(AMPS))


def test_quarter_period_product_equals_the_full_period():
    """H = 1, one channel: the quarter-period path (a quarter of the slopes and exponentials)
    against the product over the whole period with the same sub-intervals (no symmetry
    used): equal to rounding, 1e-10 on every multiplier."""
    m = yim2002_mount()
    y, fi = _orbits(m, 1)
    lin, ch = causal_plant(m).channel_matrices, mount_plant(m).channels
    fast = fq.floquet_multipliers(lin, ch, y, FREQ, fi, 64, half_wave=True)
    ref = fq.floquet_multipliers(lin, ch, y, FREQ, fi, 64, half_wave=False)
    assert np.abs(fast - ref).max() <= 1e-10


@pytest.mark.parametrize("friction", ["churchill", "blasius", "laminar", 0.03])
def test_table_slopes_equal_the_kernel(friction):
    """Similarity laws' slopes from the unit law's table against the law's own compiled
    kernel (exact CasADi derivative) over eight decades of chamber velocity, both signs."""
    ch = mount_plant(yim2002_mount(friction=friction)).channels[0]
    v = np.concatenate([np.geomspace(1e-7, 10.0, 2001), -np.geomspace(1e-7, 10.0, 1999)])
    fast = fq.law_slopes([ch], v[:, None])[:, 0]
    _, ref = law_kernel(ch.law)(v, law_params(ch.law), slope=True)
    assert np.abs(fast - ref).max() <= 1e-9 * np.abs(ref).max()
    assert np.all(np.abs(fast - ref) <= 1e-8 * np.abs(ref) + 1e-12 * np.abs(ref).max())


@pytest.mark.parametrize("top", [3.0, 30.0, 200.0])  # the series and doublings; closed forms
def test_expm2_against_scipy_in_every_regime(top):
    rng = np.random.default_rng(3)
    m = rng.normal(size=(200, 2, 2)) * np.geomspace(1e-6, top, 200)[:, None, None]
    if top > 64:  # |delta^2| beyond the series: stiff decaying modes (no overflow), closed forms
        m -= np.abs(m).max(axis=(1, 2))[:, None, None] * np.eye(2)
        assert np.abs(0.25 * (m[:, 0, 0] - m[:, 1, 1]) ** 2 + m[:, 0, 1] * m[:, 1, 0]).max() > 4096
    m[:5] = [[[0, 1], [0, 0]], [[2, 0], [0, 2]], [[-4, 1], [0, -4.0]], [[0, 1], [-1e-12, 0]],
             [[-0.7, 0], [0, 0.5]]]  # fmt: skip
    out = fq._expm2(m[:, 0, 0], m[:, 0, 1], m[:, 1, 0], m[:, 1, 1])
    got = np.stack([np.stack(out[:2], -1), np.stack(out[2:], -1)], -2)
    ref = np.array([scipy.linalg.expm(x) for x in m])
    scale = np.abs(ref).max(axis=(1, 2)) * np.maximum(1.0, np.abs(m).max(axis=(1, 2)))
    assert np.all(np.abs(got - ref).max(axis=(1, 2)) <= 1e-12 * scale)  # exp's own condition
    mixed = (0.25 * (m[:, 0, 0] - m[:, 1, 1]) ** 2 + m[:, 0, 1] * m[:, 1, 0]) > 0
    assert 0.2 < mixed.mean() < 0.8  # both regimes in one call


def test_eig2_against_lapack():
    rng = np.random.default_rng(4)
    m = rng.normal(size=(3000, 2, 2)) * np.geomspace(1e-8, 1e3, 3000)[:, None, None]
    m[:3] = [[[1, 1], [0, 1]], [[0.5, 0], [0, 0.5]], [[0, 1], [-1, 0]]]
    got = fq._eig2(m[:, 0, 0], m[:, 0, 1], m[:, 1, 0], m[:, 1, 1])
    ref = np.linalg.eigvals(m)
    ref = np.take_along_axis(ref, np.argsort(-np.abs(ref), axis=-1), axis=-1)
    scale = np.abs(m).max(axis=(1, 2))[:, None]
    assert np.all(np.abs(np.abs(got) - np.abs(ref)) <= 1e-9 * scale)
    assert np.all(np.abs(np.sort_complex(got) - np.sort_complex(ref)) <= 1e-7 * scale)


def test_balanced_exponentials_of_a_decoupler_equal_the_plain_product():
    """Four states (chamber and plate): the balanced coordinates' multipliers against scipy's
    expm of each sub-interval (no balancing) multiplied in order, on the same sub-intervals."""
    m = dataclasses.replace(yim2002_mount(), decoupler=assumed_decoupler())
    y, fi = _orbits(m, 3)
    cp = causal_plant(m)
    ch = mount_plant(m).channels
    fast = fq.floquet_multipliers(
        cp.channel_matrices, ch, y, FREQ, fi, 64, half_wave=True, max_samples=64
    )  # the product at M = 64 itself
    a, bu, cy, _ = (np.asarray(x)[fi] for x in cp.channel_matrices(FREQ))
    slopes = fq.orbit_slopes(ch, fq._aligned(y), 32, math.pi)
    jac = a[:, None] + np.einsum("pmc,pic,pcj->pmij", slopes, bu, cy)
    h = 0.5 / FREQ[fi] / 32
    phi = np.broadcast_to(np.eye(4), (fi.size, 4, 4))
    for i in range(32):
        phi = (
            np.array([scipy.linalg.expm(j * hh) for j, hh in zip(jac[:, i], h, strict=True)]) @ phi
        )
    ref = np.linalg.eigvals(phi @ phi)
    ref = np.take_along_axis(ref, np.argsort(-np.abs(ref), axis=-1), axis=-1)
    assert np.abs(np.abs(fast) - np.abs(ref)).max() <= 1e-8  # the unbalanced product: 3e-8


@pytest.mark.parametrize(("amp", "freq"), [(0.1e-3, 50.0), (2e-3, 9.0)])
def test_one_term_multipliers_against_variational_integration(amp, freq):
    """The quarter-period path at H = 1 against DOP853 on dx' = J(t) dx along the orbit, J
    from the causal block and central differences of the NumPy law."""
    m = yim2002_mount()
    sol = solve_periodic(mount_plant(m), [freq], _forcing([amp], 1), 1, linear=causal_plant(m))
    a, bu, cy, _ = causal_plant(m).channel_matrices(freq)
    y = sol.y[0, 0, :, 0]
    k = np.arange(y.size)
    law = mount_plant(m).channels[0].law

    def rhs(t, s):
        v = float(np.real(np.exp(2j * math.pi * freq * k * t) @ y))
        dv = 1e-7 * abs(v) + 1e-12
        jac = a + (law(v + dv) - law(v - dv)) / (2 * dv) * (bu @ cy)
        return (jac @ s.reshape(2, 2)).ravel()

    s = solve_ivp(rhs, (0, 1 / freq), np.eye(2).ravel(), "DOP853", rtol=1e-11, atol=1e-13)
    ref = np.linalg.eigvals(s.y[:, -1].reshape(2, 2))
    ref = ref[np.argsort(-np.abs(ref))]
    assert np.abs(sol.floquet_multipliers[0, 0]) == pytest.approx(np.abs(ref), rel=0, abs=2e-4)


@pytest.mark.parametrize("singular", [False, True])
def test_quarter_product_from_the_transpose_similarity(singular):
    """(E_0 ... E_{q-1}) (E_{q-1} ... E_0) of J_i = A + l_i b c^T: through S^-1 Q^T S (S J S^-1
    = J^T), or the reversed product where no invertible S exists (S A and S b c^T symmetric
    have only a singular S for A = [[-1, 2], [0, -1]], b c^T = [[0, 1], [0, 0]]), against the
    public product of the palindromic sequence."""
    rng = np.random.default_rng(5)
    p, q = 6, 8
    a = rng.normal(size=(p, 2, 2)) * 3.0
    bu, cy = rng.normal(size=(p, 2, 1)), rng.normal(size=(p, 1, 2))
    if singular:
        a[:] = [[-1.0, 2.0], [0.0, -1.0]]
        bu[:], cy[:] = [[1.0], [0.0]], [[0.0, 1.0]]
    assert (fq._transposer(a, bu * cy) is None) is singular
    slopes = rng.uniform(0.0, 2.0, size=(p, q, 1))
    h = rng.uniform(0.01, 0.05, size=p)
    fast = fq._stack2(*fq._monodromy2(a, bu, cy, slopes, h, quarter=True)[0])
    full = np.concatenate([slopes, slopes[:, ::-1]], axis=1)
    jac = a[:, None] + full[..., None] * (bu * cy)[:, None]
    ref = fq.monodromy(jac, h * 2 * q)
    assert np.abs(fast - ref).max() <= 1e-12 * np.abs(ref).max()


def test_smooth_laws_are_not_refined_and_a_cage_is():
    """The track's loss law is resolved by 64 sub-intervals on the whole map (the product is
    not computed again: the same multipliers as with ``max_samples=64``); the decoupler's cage
    law is not, and its refined multipliers move towards M = 4096's."""
    m = yim2002_mount()
    y, fi = _orbits(m, 3)
    cp, ch = causal_plant(m), mount_plant(m).channels
    once = fq.floquet_multipliers(cp.channel_matrices, ch, y, FREQ, fi, 64, max_samples=64)
    auto = fq.floquet_multipliers(cp.channel_matrices, ch, y, FREQ, fi, 64)
    assert np.array_equal(once, auto)
    d = dataclasses.replace(m, decoupler=assumed_decoupler())
    y, fi = _orbits(d, 3)
    cp, ch = causal_plant(d), mount_plant(d).channels
    once = fq.floquet_multipliers(cp.channel_matrices, ch, y, FREQ, fi, 64, max_samples=64)
    auto = fq.floquet_multipliers(cp.channel_matrices, ch, y, FREQ, fi, 64)
    fine = fq.floquet_multipliers(cp.channel_matrices, ch, y, FREQ, fi, 4096, max_samples=4096)
    err_once = np.abs(np.abs(once[:, 0]) - np.abs(fine[:, 0]))
    err_auto = np.abs(np.abs(auto[:, 0]) - np.abs(fine[:, 0]))
    assert err_once.max() > 5e-3 and err_auto.max() < 2e-3
