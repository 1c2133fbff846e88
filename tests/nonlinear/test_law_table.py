"""The tabulated laws of the batched harmonic balance against the exact compiled kernels, and
the batched solve with and without tables, chord and Newton fine stages, against the per-point
CasADi rootfinder (the previous solver, run here)."""

import dataclasses
import math

import numpy as np
import pytest

import mountctl
from mountctl.mount.channels import mount_plant
from mountctl.mount.laws import cage_law, track_law
from mountctl.nonlinear import batched
from mountctl.nonlinear.aft import _solve_aft
from mountctl.nonlinear.harmonic_balance import HBOptions
from mountctl.nonlinear.kernels import law_kernel, law_params
from mountctl.nonlinear.law_table import REL_TOL, LawTable, cached_table
from mountctl.nonlinear.static_law import StaticLaw

FREQ = np.array([2.0, 8.0, 10.5, 13.0, 30.0])
AMPS = np.array([0.1e-3, 1e-3, 2e-3])


def _problem(mount, h):
    plant = mount_plant(mount)
    w = 2 * math.pi * FREQ[:, None] * np.arange(h + 1)
    g_yw, g_yu, _, _ = plant.gains(w.ravel())
    forcing = np.zeros((AMPS.size, FREQ.size, h + 1), complex)
    forcing[..., 1] = -1j * AMPS[:, None]
    r = g_yw.reshape(FREQ.size, h + 1, -1)[None] * forcing[..., None]
    return plant, r, g_yu.reshape(FREQ.size, h + 1, plant.n_channels, plant.n_channels)


def _one_sided(kind, u, p):
    """A law that is not odd (a stiffer side for u > 0), smooth: log(1 + exp(u/p0)) p0 u."""
    return p[1] * u + p[2] * u * u / (1.0 + (p[0] / (u * u + p[0])))


def _kinked(kind, u, p):
    """A law with a kink at u = p0 inside an octave: no polynomial piece fits it to 1e-13."""
    return u + p[1] * ((u - p[0]) ** 2) ** 0.5


def _laws(mount):
    yield track_law(mount), True
    yield track_law(dataclasses.replace(mount, friction="blasius")), True
    yield track_law(dataclasses.replace(mount, friction=0.03)), True
    yield StaticLaw(_one_sided, "test", (1e-4, 2.0, 50.0)), False


def test_table_matches_the_kernel(mount):
    rng = np.random.default_rng(3)
    for law, odd in _laws(mount):
        ker, par = law_kernel(law), law_params(law)
        u = np.concatenate([rng.uniform(-0.3, 0.3, 20000), [0.0, 1e-30, -1e-12, 0.3, -0.3]])
        tab = LawTable(ker, par, odd)
        val, slope = tab(u)
        ref, dref = ker(u, par)
        scale = np.abs(ref).max()
        assert np.abs(val - ref).max() <= 4 * REL_TOL * scale, law.kind
        assert np.abs(slope - dref).max() <= 1e-9 * np.abs(dref).max(), law.kind
        assert np.array_equal(tab(u[:7], slope=False), tab(u[:7])[0])
        # outside the tabulated octaves (zero, non-finite) the kernel answers
        odd_pts = np.array([0.0, np.nan, np.inf, 5.0])
        v2 = tab(odd_pts, slope=False)
        r2 = ker(odd_pts, par, slope=False)
        assert np.allclose(v2, r2, rtol=1e-12, equal_nan=True)


def test_table_refuses_a_law_it_cannot_fit():
    law = StaticLaw(_kinked, "test", (0.0123, 0.5))
    tab = LawTable(law_kernel(law), law_params(law), False)
    assert tab(np.linspace(-0.05, 0.05, 101)) is None
    assert not tab.ok
    # the cage's dead zone: inside the gap its force is a difference of two nearly equal
    # terms, round-off noise far above 1e-13 of the small force, which no polynomial fits
    cage = cage_law(mountctl.presets.assumed_decoupler())
    assert LawTable(law_kernel(cage), law_params(cage), True)(np.linspace(-3e-3, 3e-3, 11)) is None


@pytest.mark.parametrize(
    ("friction", "h", "decoupler"), [("churchill", 7, False), ("churchill", 3, True)]
)
def test_table_and_fine_stages_equal_rootfinder(mount, monkeypatch, friction, h, decoupler):
    m = dataclasses.replace(mount, friction=friction)
    if decoupler:
        m = dataclasses.replace(m, decoupler=mountctl.presets.assumed_decoupler())
    plant, r, g_yu = _problem(m, h)
    ks = tuple(range(1, h + 1, 2))
    ref, _, _ = _solve_aft(plant, r, g_yu, ks, 512, HBOptions(), "rootfinder")
    scale = np.abs(ref).max()
    monkeypatch.setattr(batched, "TABLE_MIN_SAMPLES", 0)  # tabulate even this small map
    built = []
    orig = batched._Problem.__init__

    def spy(self, *args, **kw):
        orig(self, *args, **kw)
        built.append(self)

    monkeypatch.setattr(batched._Problem, "__init__", spy)
    y, resid, _ = _solve_aft(plant, r, g_yu, ks, 512, HBOptions())
    assert built[-1].tables[0] is not None  # the Churchill law ran from its table
    assert np.all(resid <= 1e-10)
    assert np.abs(y - ref).max() < 1e-9 * scale
    # no coarse stage: Newton with the Jacobian on the requested samples from the guess
    monkeypatch.setattr(batched, "_COARSE", 10**6)
    y2, resid2, _ = _solve_aft(plant, r, g_yu, ks, 512, HBOptions(threads=1))
    assert np.all(resid2 <= 1e-10)
    assert np.abs(y2 - ref).max() < 1e-9 * scale


def test_chord_stalls_to_newton(mount, monkeypatch):
    """A chord that does not contract (a useless coarse Jacobian) still converges."""
    plant, r, g_yu = _problem(mount, 5)
    ks = (1, 3, 5)
    ref, _, _ = _solve_aft(plant, r, g_yu, ks, 512, HBOptions(), "rootfinder")
    orig = batched._newton

    def bad_chord(prob, x, r_, g, svec, n, tol, max_iter, accept):
        out = orig(prob, x, r_, g, svec, n, tol, max_iter, accept)
        if not accept:
            jac, fresh = prob.chord
            prob.chord = (np.broadcast_to(np.eye(jac.shape[1]), jac.shape).copy(), fresh)
        return out

    monkeypatch.setattr(batched, "_newton", bad_chord)
    y, resid, _ = _solve_aft(plant, r, g_yu, ks, 512, HBOptions())
    assert np.all(resid <= 1e-10)
    assert np.abs(y - ref).max() < 1e-9 * np.abs(ref).max()
    assert math.isfinite(float(np.abs(y).max()))


def test_tables_are_kept_per_design(mount):
    law = track_law(mount)
    ker, par = law_kernel(law), law_params(law)
    assert cached_table(ker, par, True) is cached_table(ker, par, True)
    other = law_params(track_law(dataclasses.replace(mount, track_length=0.2)))
    assert cached_table(ker, other, True) is not cached_table(ker, par, True)
