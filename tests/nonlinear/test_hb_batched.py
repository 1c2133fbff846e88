"""The batched harmonic balance against the per-point CasADi rootfinder (the previous solver,
run here), compiled against VM kernels, chunking, warm and cold starts, one kernel per law
structure, and the options' validation."""

import dataclasses
import math

import numpy as np
import pytest

import mountctl
from mountctl.mount.channels import mount_plant
from mountctl.nonlinear import batched, kernels
from mountctl.nonlinear.aft import _solve_aft
from mountctl.nonlinear.harmonic_balance import HBOptions

FREQ = np.array([2.0, 8.0, 10.5, 13.0, 30.0])
AMPS = np.array([0.1e-3, 1e-3, 2e-3])


def _problem(mount, h, freq=FREQ, amps=AMPS):
    plant = mount_plant(mount)
    w = 2 * math.pi * freq[:, None] * np.arange(h + 1)
    g_yw, g_yu, _, _ = plant.gains(w.ravel())
    nc = plant.n_channels
    g_yw = g_yw.reshape(freq.size, h + 1, nc)
    forcing = np.zeros((amps.size, freq.size, h + 1), complex)
    forcing[..., 1] = -1j * amps[:, None]
    r = g_yw[None] * forcing[..., None]
    return plant, r, g_yu.reshape(freq.size, h + 1, nc, nc)


@pytest.mark.parametrize(
    ("friction", "h", "decoupler"),
    [("churchill", 7, False), (0.03, 5, False), ("churchill", 3, True)],
)
def test_batched_equals_rootfinder(mount, friction, h, decoupler):
    m = dataclasses.replace(mount, friction=friction)
    if decoupler:
        m = dataclasses.replace(m, decoupler=mountctl.presets.assumed_decoupler())
    plant, r, g_yu = _problem(m, h)
    ks = tuple(range(1, h + 1, 2))
    ref, _, _ = _solve_aft(plant, r, g_yu, ks, 512, HBOptions(), "rootfinder")
    scale = np.abs(ref).max()
    for method in ("batched", "batched-vm"):
        y, resid, u = _solve_aft(plant, r, g_yu, ks, 512, HBOptions(), method)
        assert np.all(resid <= 1e-10)
        assert np.abs(y - ref).max() < 1e-9 * scale, method
    # the returned channel inputs are the law's harmonics of the returned outputs
    from mountctl.nonlinear.aft import _law_harmonics

    assert np.abs(u - _law_harmonics(plant.channels, y, 512)).max() < 1e-9 * np.abs(u).max()


def test_full_balance_and_chunks_and_threads(mount, monkeypatch):
    plant, r, g_yu = _problem(mount, 3)
    ks = (0, 1, 2, 3)
    ref, _, _ = _solve_aft(plant, r, g_yu, ks, 256, HBOptions(), "rootfinder")
    monkeypatch.setattr(batched, "CHUNK", 4)  # several chunks, the last one partial
    for threads in (1, 2):
        y, resid, _ = _solve_aft(plant, r, g_yu, ks, 256, HBOptions(threads=threads))
        assert np.all(resid <= 1e-10)
        assert np.abs(y - ref).max() < 1e-9 * np.abs(ref).max()


def test_cold_start_and_continuation_reach_the_same_answer(mount):
    plant, r, g_yu = _problem(mount, 5)
    ks = (1, 3, 5)
    y, _, _ = _solve_aft(plant, r, g_yu, ks, 512, HBOptions())
    prob = batched._Problem(plant.channels, ks, math.pi, 1, True)
    npts, m = r.shape[0] * r.shape[1], len(ks) * 2
    from mountctl.nonlinear.fourier import _to_coef

    rc = _to_coef(np.moveaxis(r[:, :, list(ks)], -1, -2), ks).reshape(npts, -1)
    scale = np.maximum(np.abs(r).max(axis=2), 1e-30).reshape(npts, 1)
    g = batched._g_blocks(g_yu[:, list(ks)], ks)[np.tile(np.arange(FREQ.size), AMPS.size)]
    x0 = np.zeros((npts, m))  # cold: no one-term guess
    x, resid, _ = batched.solve_chunk(prob, x0, rc, g, np.repeat(scale, m, 1), 256, 1e-10, 60)
    assert np.all(resid <= 1e-10)
    coef = x.reshape(AMPS.size, FREQ.size, 1, m) * scale.reshape(AMPS.size, FREQ.size, 1, 1)
    from mountctl.nonlinear.fourier import _to_phasor

    yc = np.moveaxis(_to_phasor(coef, ks), -1, -2)
    assert np.abs(yc - y[:, :, list(ks)]).max() < 1e-9 * np.abs(y).max()


def test_one_kernel_per_structure(mount):
    designs = [
        dataclasses.replace(mount, track_length=mount.track_length * s, viscosity=1e-6 * s)
        for s in np.linspace(0.8, 1.2, 3)
    ]
    mountctl.dynamic_stiffness(designs[0], [10.0], 1e-3, 5)
    before = dict(kernels.BUILDS)
    ks = [mountctl.dynamic_stiffness(d, [10.0], 1e-3, 5).stiffness[0, 0] for d in designs[1:]]
    assert kernels.BUILDS == before  # nothing built, nothing compiled
    assert len({round(abs(k), 3) for k in ks}) == len(ks)  # and the designs do differ


def test_kernel_slope_is_the_law_derivative(mount):
    from mountctl.mount.laws import loss_force, track_law

    law = track_law(mount)
    u = np.linspace(-0.3, 0.3, 3001)
    for compiled in (True, False):
        ker = kernels.law_kernel(law, compiled)
        val, slope = ker(u, kernels.law_params(law))
        assert np.array_equal(val, loss_force(mount, u)) or np.allclose(val, loss_force(mount, u))
        h = 1e-7
        fd = (loss_force(mount, u + h) - loss_force(mount, u - h)) / (2 * h)
        assert np.abs(slope - fd).max() < 1e-6 * np.abs(fd).max()


def test_cache_dir_override(monkeypatch, tmp_path):
    monkeypatch.setenv("MOUNTCTL_CACHE_DIR", str(tmp_path))
    assert kernels.cache_dir() == str(tmp_path)
    monkeypatch.delenv("MOUNTCTL_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert kernels.cache_dir() == str(tmp_path / "mountctl")


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("tol", 0.0),
        ("tol", math.nan),
        ("tol", "1e-8"),
        ("max_iter", 0),
        ("max_iter", 2.5),
        ("threads", 0),
        ("threads", True),
        ("samples", 100.0),
        ("samples", 2),
        ("symmetry", 1),
    ],
)
def test_options_validated_by_name(field, value):
    with pytest.raises(ValueError, match=field):
        HBOptions(**{field: value})


def test_guess_from_the_coarse_describing_table(mount, monkeypatch):
    """H > 1 starts from the coarse one-term table; H = 1 keeps the exact one (its answer)."""
    from mountctl.nonlinear import describing

    calls = []
    orig = describing._evaluator

    def spy(channel, coarse=False):
        calls.append(coarse)
        return orig(channel, coarse)

    monkeypatch.setattr(describing, "_evaluator", spy)
    d = dataclasses.replace(mount, track_length=mount.track_length * 1.13)
    mountctl.dynamic_stiffness(d, [10.0], 1e-3, 5)
    assert calls and all(calls)
    calls.clear()
    mountctl.dynamic_stiffness(d, [10.0], 1e-3, 1)
    assert calls and not any(calls)
