"""Cavitation as a chamber law (``cavitation="model"``): the law in closed form, the flag limit,
the harmonic balance against a brute-force time integration of the same law written here, and
the engine, decoupler, vehicle and TOML paths."""

import dataclasses
import math
import warnings
from dataclasses import asdict

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from mountctl import road, vehicle
from mountctl.engine.on_mount import engine_response
from mountctl.io.toml import load_toml, save_toml
from mountctl.mount.cavitation import cavitation_law, chamber_pressure
from mountctl.mount.channels import mount_plant
from mountctl.mount.stiffness import dynamic_stiffness
from mountctl.nonlinear.harmonic_balance import solve_periodic
from mountctl.presets import assumed_decoupler, yim2002_engine, yim2002_mount
from mountctl.studies.beyond_paper import cavitation as cavitation_study
from mountctl.warnings import CavitationWarning

F_CONST = 0.03  # constant friction factor of the oracle runs


def _model(m=None, **kw):
    return dataclasses.replace(m or yim2002_mount(), cavitation="model", **kw)


def _g(s, w):
    """The floor in closed form, written independently of the package: p_abs = p_v + g(s)."""
    if s <= 0.0:
        return 0.0
    if s >= w:
        return s
    return s * s * (2.0 * w - s) / (w * w)


# --- the law ------------------------------------------------------------------------------


def test_law_is_the_closed_form_floor_exactly_linear_above_pv_plus_w():
    m = _model()
    ps, pv, w = m.static_pressure, m.vapour_pressure, m.cavitation_smoothing
    law = cavitation_law(m)
    s = np.concatenate([np.linspace(-3e5, 3 * w, 4001), [0.0, 0.3 * w, w, 1.5 * w]])
    p_lin = pv + s - ps  # gauge linear pressure with excess s over p_v
    p_abs = ps + p_lin + law(p_lin)
    closed = pv + np.array([_g(v, w) for v in s])
    assert np.abs(p_abs - closed).max() < 2e-4  # the 0.1 mPa guard above p_v, and round-off
    above = s >= w + 1e-6
    assert np.all(law(p_lin[above]) == 0.0)  # exactly linear, not approximately
    assert np.all(p_abs >= pv)  # never below the vapour pressure
    assert np.all(np.diff(p_abs[:4001]) >= -1e-9)  # monotone in the volume


def test_law_is_c1_at_both_ends_of_the_smoothing():
    m = _model()
    ps, pv, w = m.static_pressure, m.vapour_pressure, m.cavitation_smoothing
    law = cavitation_law(m)
    h = 1e-3 * w

    def slope(s0, side):  # one-sided slopes of p_abs(s)
        p = pv + np.array([s0, s0 + side * h]) - ps
        v = p + law(p)
        return (v[1] - v[0]) / (side * h)

    for s0, expected in ((0.0, 0.0), (w, 1.0)):
        left, right = slope(s0, -1), slope(s0, +1)
        assert left == pytest.approx(expected, abs=5e-3)
        assert right == pytest.approx(expected, abs=5e-3)


def test_law_runs_on_casadi_symbols_with_the_same_values():
    m = _model()
    law = cavitation_law(m)
    u = ca.SX.sym("u")
    fn = ca.Function("f", [u], [law(u), ca.jacobian(law(u), u)])
    p = np.array([-150e3, -99.0e3, -98.5e3, -50e3, 0.0])
    vals = np.array([float(fn(v)[0]) for v in p])
    assert np.allclose(vals, law(p), rtol=0, atol=1e-9)
    assert float(fn(-150e3)[1]) == -1.0 and float(fn(0.0)[1]) == 0.0  # slopes below/above


# --- below the threshold: the paper's model -----------------------------------------------


def test_below_the_threshold_the_model_is_the_flag_result():
    f = np.array([2.0, 8.0, 11.0, 15.0, 30.0])
    a = [0.1e-3, 0.4e-3]
    for h in (1, 3):
        flag = dynamic_stiffness(yim2002_mount(), f, a, h)
        with warnings.catch_warnings():
            warnings.simplefilter("error", CavitationWarning)
            model = dynamic_stiffness(_model(), f, a, h)
        assert not flag.cavitation.any() and not model.cavitation.any()
        assert np.abs(model.stiffness / flag.stiffness - 1).max() < 1e-9
        assert np.abs(model.min_pressure / flag.min_pressure - 1).max() < 1e-9
    # and the flag solution is a root of the balance with the floor's channel in the loop:
    plant = mount_plant(_model())
    forcing = np.zeros((2, f.size, 2), complex)
    forcing[..., 1] = -1j * np.array(a)[:, None]
    sol = solve_periodic(plant, f, forcing, 3)
    assert (
        np.abs(sol.z[..., 1, 0] / (-1j * np.array(a)[:, None]) / flag.stiffness - 1).max() < 1e-9
    )


# --- brute-force time integration of the same law -----------------------------------------


def _oracle(m, x_amp, freq, periods=12):
    """First harmonic of f_base / X of the mount driven x_top = X sin(wt), base fixed, the law
    integrated in time (DOP853) to the periodic steady state; eta_bulge = 0, constant f."""
    w = 2 * math.pi * freq
    km, kb, me, ac = m.k_rubber, m.k_bulge, m.equivalent_fluid_mass, m.chamber_area
    cq = (F_CONST * m.track_length / m.track_diameter + m.minor_loss) * 0.5 * m.density
    cq *= m.track_area * (ac / m.track_area) ** 3
    ps, pv, wd = m.static_pressure, m.vapour_pressure, m.cavitation_smoothing

    def bulge(xr, xc):  # -A_c times the floored gauge pressure
        return -ac * (pv + _g(ps - kb * (xr - xc) / ac - pv, wd) - ps)

    def rhs(t, y):
        return [y[1], (bulge(x_amp * math.sin(w * t), y[0]) - cq * abs(y[1]) * y[1]) / me]

    period = 2 * math.pi / w
    sol = solve_ivp(rhs, (0, periods * period), [0.0, 0.0], method="DOP853", rtol=1e-10,
                    atol=1e-14, dense_output=True)  # fmt: skip
    assert sol.success
    coeffs = []
    for p in (periods - 3, periods - 1):
        t = p * period + period * np.arange(2048) / 2048
        xc = sol.sol(t)[0]
        xr = x_amp * np.sin(w * t)
        f = km * xr + km * m.eta_rubber * x_amp * np.cos(w * t)  # hysteretic = viscous at w
        f += np.array([bulge(a, b) for a, b in zip(xr, xc, strict=True)])
        coeffs.append(2 * np.mean(f * np.exp(-1j * w * t)))
    assert abs(coeffs[1] / coeffs[0] - 1) < 1e-8, "time integration not yet periodic"
    return coeffs[1] / (-1j * x_amp)


def _oracle_mount():
    return _model(yim2002_mount(friction=F_CONST), eta_bulge=0.0)


def _check_against_oracle(points):
    """The balance (H = 11) against the time integration; returns where the floor acts."""
    m = _oracle_mount()
    flag = dataclasses.replace(m, cavitation="flag")
    floor = []
    for x_amp, freq in points:
        k_time = _oracle(m, x_amp, freq)
        res = dynamic_stiffness(m, [freq], [x_amp], 11)
        assert abs(res.stiffness[0, 0] / k_time - 1) < 1e-4, (x_amp, freq)
        floor.append(bool(res.cavitation[0, 0]))
        if floor[-1]:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", CavitationWarning)
                k_flag = dynamic_stiffness(flag, [freq], [x_amp], 11).stiffness[0, 0]
            assert abs(k_flag / k_time - 1) > 1e-3  # the floor matters at these points
    return floor


def test_harmonic_balance_matches_time_integration_of_the_law():
    assert _check_against_oracle([(3e-3, 11.0), (1e-3, 14.0)]) == [True, True]


@pytest.mark.slow
def test_harmonic_balance_matches_time_integration_of_the_law_full():
    floor = _check_against_oracle([(x, f) for x in (1e-3, 3e-3) for f in (8.0, 10.0, 12.0, 14.0)])
    assert sum(floor) >= 6


def test_clipping_brings_the_mean_and_even_harmonics():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CavitationWarning)
        flag = dynamic_stiffness(yim2002_mount(), [11.0], [3e-3], 5)
    model = dynamic_stiffness(_model(), [11.0], [3e-3], 5)
    f_flag, f_model = flag.force_harmonics[0, 0], model.force_harmonics[0, 0]
    assert np.all(np.abs(f_flag[[0, 2, 4]]) < 1e-9 * abs(f_flag[1]))  # half-wave symmetric
    assert np.all(np.abs(f_model[[0, 2]]) > 1e-2 * abs(f_model[1]))
    assert model.cavitation[0, 0] and model.min_pressure[0, 0] >= model.mount.vapour_pressure
    assert model.min_linear_pressure[0, 0] < model.mount.vapour_pressure
    assert flag.min_pressure[0, 0] < flag.mount.vapour_pressure  # the flag goes below p_v


# --- the other paths ----------------------------------------------------------------------


def test_decoupler_and_every_harmonic_count_run_with_the_floor():
    m = _model(decoupler=assumed_decoupler())
    for h in (1, 2, 4):
        res = dynamic_stiffness(m, [10.0, 12.0], [2e-3], h)
        assert res.cavitation.all() and np.all(res.min_pressure >= m.vapour_pressure)


def test_engine_response_with_the_floor_and_no_warning():
    m = _model()
    with warnings.catch_warnings():
        warnings.simplefilter("error", CavitationWarning)
        res = engine_response(m, yim2002_engine(), [400.0, 3000.0], 3)
    assert res.cavitation.tolist() == [True, False]
    assert np.all(res.min_pressure >= m.vapour_pressure)
    with pytest.warns(CavitationWarning):
        flag = engine_response(yim2002_mount(), yim2002_engine(), [400.0, 3000.0], 3)
    assert res.transmitted_force[1] == pytest.approx(flag.transmitted_force[1], rel=1e-12)
    assert abs(res.transmitted_force[0] / flag.transmitted_force[0] - 1) > 0.05


def test_vehicle_time_simulation_with_the_floor():
    m = _model()
    qc = vehicle.quarter_car(
        **asdict(vehicle.default_quarter_car()), engine=yim2002_engine(), mount=m, track="open"
    )
    t = np.arange(0.0, 0.8, 2e-3)
    z = road.road_inputs(road.Bump(0.05, 0.5), t, road.PAPER_SPEED)
    with warnings.catch_warnings():
        warnings.simplefilter("error", CavitationWarning)
        res = vehicle.simulate_nonlinear(qc, t, mounts=m, road=z)
    p_abs = m.static_pressure + res.outputs["p_chamber"]
    assert np.all(p_abs >= m.vapour_pressure)
    assert np.min(m.static_pressure + res.outputs["p_linear_mount"]) < m.vapour_pressure  # floored
    assert np.allclose(
        p_abs, chamber_pressure(m, res.outputs["p_linear_mount"]), rtol=0, atol=1e-6
    )


def test_toml_round_trip_keeps_the_chamber_law(tmp_path):
    m = _model(cavitation_smoothing=500.0)
    back = load_toml(save_toml(m, tmp_path / "m.toml"))
    assert back == m and back.cavitation == "model" and back.cavitation_smoothing == 500.0


# --- the study ----------------------------------------------------------------------------


@pytest.fixture(scope="module")
def study():
    return cavitation_study.compute(quick=True)


def test_study_quick_runs_with_a_finite_summary(study):
    s = cavitation_study.summary(study)
    assert s and all(k.startswith("beyond_paper.cavitation.") for k in s)
    for k, v in s.items():
        assert np.all(np.isfinite(np.asarray(v, dtype=float))), k
    pv = study.mount.vapour_pressure
    assert s["beyond_paper.cavitation.engine.model.min_pressure_pa"] >= pv - 1e-6
    assert s["beyond_paper.cavitation.waveform.model_min_pressure_pa"] >= pv - 1e-6
    assert s["beyond_paper.cavitation.engine.flag.min_pressure_pa"] < pv  # the paper's goes below
    assert np.all(study.stiffness["model"].min_pressure >= pv - 1e-6)
    text = "\n".join(cavitation_study.report(study))
    assert all(name in text for name in cavitation_study.FIGURES)


@pytest.mark.slow
def test_study_figures(study):
    import matplotlib.pyplot as plt

    figs = cavitation_study.plot(study)
    assert sorted(figs) == sorted(cavitation_study.FIGURES)
    assert all(n.startswith("beyond_cavitation_") for n in figs)
    for f in figs.values():
        plt.close(f)
