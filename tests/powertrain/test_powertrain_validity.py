"""Stability and the model's limits of the powertrain's order response.

Oracles: the Floquet multipliers and the periodic orbit of an amplitude-dependent point
against a brute-force DOP853 integration of the powertrain's Lur'e system (shooting for the
orbit, finite differences of the one-period flow for the monodromy matrix); the chamber
velocity of the one-term balance against the single mount's balance driven by its own axial
deflection; the validity numbers against their closed forms written out here; the linear
chamber velocity against the closed-form chamber gain of the paper's two-port.
"""

import csv
import dataclasses
import math
import warnings

import matplotlib
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.special import jv

from mountctl.mount.stiffness import dynamic_stiffness
from mountctl.powertrain import (
    engine_excitation,
    order_response,
    order_response_plot,
    powertrain_block,
    powertrain_channels,
    yim2002_powertrain,
)
from mountctl.powertrain.response import _warn
from mountctl.presets import yim2002_mount, yim2002_rubber_mount
from mountctl.warnings import (
    VALIDITY_WARNINGS,
    CavitationWarning,
    FluidStrokeWarning,
    ModelValidityWarning,
    QuasiSteadyTrackWarning,
    UnstableOrbitWarning,
    limits_expected,
)

matplotlib.use("Agg")

# order 2 at 445 rpm drives the Table 3 mounts near their track resonance: the linear chamber
# strokes past the track length and below the vapour pressure; 250-350 rpm is where the
# quasi-steady track is off by more than 5 % (Womersley number about 7)
RPM = np.array([250.0, 300.0, 350.0, 445.0, 900.0, 1800.0])
CG = ["fx", "fy", "fz", "mx", "my", "mz"]
SAMPLED = 1 - math.cos(math.pi / 512)  # the cycle's minimum from 512 samples of it, per |P|


@pytest.fixture(scope="module")
def hydraulic():
    return yim2002_powertrain("hydraulic")


@pytest.fixture(scope="module")
def balanced(hydraulic):
    with limits_expected():
        return order_response(
            hydraulic, RPM, engine_excitation(hydraulic, orders=(2, 4)), amplitude_dependent=True
        )


@pytest.fixture(scope="module")
def linear(hydraulic):
    with limits_expected():
        return order_response(hydraulic, RPM, engine_excitation(hydraulic, orders=(2, 4)))


def _lure_flow(pt, load, freq):
    """The one-period flow of the causal powertrain block (viscous rubber matched at ``freq``)
    with its tracks' loss laws closed, under the CG load Re(load e^{i omega t}): DOP853,
    rtol 1e-10, many initial states at once (columns)."""
    blk = powertrain_block(pt, track="open", rubber="viscous", reference_frequency=freq)
    a, b, c, d = (np.asarray(m, float) for m in (blk.A, blk.B, blk.C, blk.D))
    ins, outs = list(blk.input_labels), list(blk.output_labels)
    chans = [ch for _, ch in powertrain_channels(pt)]
    iu = [ins.index(ch.input) for ch in chans]
    iy = [outs.index(ch.output) for ch in chans]
    assert not d[np.ix_(iy, iu)].any()  # the chamber velocities are states
    b_q, b_u, c_y = b[:, [ins.index(s) for s in CG]], b[:, iu], c[iy]
    omega, period, n = 2 * math.pi * freq, 1.0 / freq, a.shape[0]

    def rhs(t, flat):
        x = flat.reshape(n, -1)
        y = c_y @ x
        u = np.stack([ch.law(y[k]) for k, ch in enumerate(chans)])
        q = np.real(load * np.exp(1j * omega * t))
        return (a @ x + b_u @ u + (b_q @ q)[:, None]).ravel()

    def flow(x0, dense=False):
        x0 = x0.reshape(n, -1)
        sol = solve_ivp(rhs, (0.0, period), x0.ravel(), method="DOP853", rtol=1e-10,
                        atol=1e-13, dense_output=dense)  # fmt: skip
        assert sol.success
        return sol.y[:, -1].reshape(x0.shape), sol

    coords = c[[outs.index(s) for s in ("x", "y", "z", "rx", "ry", "rz")]]
    return flow, c_y, coords, period, (a, b_q, b_u)


def test_multipliers_and_orbit_match_a_brute_force_integration(hydraulic):
    h = 7
    with limits_expected():
        res = order_response(hydraulic, [400.0], engine_excitation(hydraulic, orders=(2,)),
                             amplitude_dependent=True, harmonics=h)  # fmt: skip
    freq = res.freq[0, 0]
    flow, c_y, c_q, period, (a, b_q, b_u) = _lure_flow(hydraulic, res.load[0, 0], freq)
    n = c_y.shape[1]
    # first guess: the states of the balance's harmonics (its track forces U_k and the load)
    u_k = res.solutions[0].u[0, 0]
    x_k = [np.linalg.solve(2j * math.pi * freq * k * np.eye(n) - a,
                           b_u @ u_k[k] + (b_q @ res.load[0, 0] if k == 1 else 0))
           for k in range(h + 1)]  # fmt: skip
    x = np.real(np.sum(x_k, axis=0))
    size = np.sum(np.abs(x_k), axis=0)
    eps = 1e-5 * np.maximum(size, 1e-3 * size.max())
    for _ in range(6):  # shooting: Newton on x(T) - x(0) with the finite-difference monodromy
        ends, _ = flow(
            np.hstack([x[:, None], x[:, None] + np.diag(eps), x[:, None] - np.diag(eps)])
        )
        monodromy = (ends[:, 1 : n + 1] - ends[:, n + 1 :]) / (2 * eps)
        miss = ends[:, 0] - x
        if np.all(np.abs(miss) <= 1e-9 * size):
            break
        x = x - np.linalg.solve(monodromy - np.eye(n), miss)
    assert np.all(np.abs(miss) <= 1e-9 * size)
    # the orbit: first harmonics of the chamber velocities and the CG coordinates
    _, sol = flow(x, dense=True)
    samples = sol.sol(np.arange(256) * period / 256)
    first = lambda s: 2 * np.fft.fft(s, axis=1)[:, 1] / 256  # noqa: E731
    v_c = first(c_y @ samples)
    np.testing.assert_allclose(res.chamber_velocity[0, 0], v_c, rtol=0, atol=2e-4 * abs(v_c).max())
    q = first(c_q @ samples)
    np.testing.assert_allclose(res.displacement[0, 0], q, rtol=0, atol=2e-4 * abs(q).max())
    # the multipliers: the eigenvalues of the one-period perturbation map
    mu = np.linalg.eigvals(monodromy)
    mu = mu[np.argsort(-np.abs(mu))]
    got = res.floquet_multipliers[0, 0]
    assert got.shape == (n,) and np.all(np.diff(np.abs(got)) <= 1e-12)
    np.testing.assert_allclose(np.abs(got[:6]), np.abs(mu[:6]), atol=2e-5)
    # a perturbation decays per period at the largest multiplier's rate, below one
    # (the slope of log |Phi^k| over many periods: a complex pair's beat averages out)
    k, power, grown = np.arange(400, 1201), np.linalg.matrix_power(monodromy, 399), []
    for _ in k:
        power = power @ monodromy
        grown.append(np.log(np.linalg.norm(power, 2)))
    rate = math.exp(np.polyfit(k, grown, 1)[0])
    assert abs(rate - res.max_multiplier[0, 0]) < 1e-4
    assert res.stable[0, 0] and res.max_multiplier[0, 0] < 0.99
    assert res.instability[0, 0] == ""


def test_chamber_velocity_is_the_single_mount_balance_at_its_own_deflection(balanced):
    res = balanced
    assert res.harmonics == 1 and res.floquet_multipliers.shape[:2] == res.freq.shape
    for m, mt in enumerate(res.powertrain.mounts):
        for o in range(len(res.orders)):
            for j, f in enumerate(res.freq[o]):
                # the mount's axial deflection, R^T T(r) q along w
                x_w = (np.asarray(mt.orientation).T @ _point_jacobian(mt.position)
                       @ res.displacement[o, j])[2]  # fmt: skip
                with limits_expected():
                    one = dynamic_stiffness(mt.stiffness, [f], amplitude=abs(x_w), harmonics=1)
                v_c = 2j * math.pi * f * one.chamber_gain[0, 0] * x_w
                got = res.chamber_velocity[o, j, m]
                assert abs(got - v_c) <= 1e-7 * abs(v_c), (m, o, j)
                p = abs(one.pressure_gain[0, 0]) * abs(x_w)
                np.testing.assert_allclose(res.chamber_pressure[o, j, m], p, rtol=1e-7)
                p_min = mt.stiffness.static_pressure - p  # one harmonic: p_s - |P|
                assert abs(res.min_pressure[o, j, m] - p_min) <= p * SAMPLED + 1e-9


def _point_jacobian(r):
    """u = x + theta x r: 3 x 6 map from (x, y, z, rx, ry, rz) to a point's displacement."""
    rx, ry, rz = r
    skew = np.array([[0.0, -rz, ry], [rz, 0.0, -rx], [-ry, rx, 0.0]])
    return np.hstack([np.eye(3), -skew])


def _closed_forms(res, m):
    """Reynolds, stroke, Stokes-layer Reynolds and quasi-steady error of mount ``m`` from the
    result's chamber velocity, deflection and force, written out."""
    mt = res.powertrain.mounts[m].stiffness
    w = 2 * math.pi * res.freq
    u_t = mt.chamber_area / mt.track_area * np.abs(res.chamber_velocity[..., m])
    nu = mt.viscosity
    reynolds = u_t * mt.track_diameter / nu
    stroke = 2 * u_t / w / mt.track_length
    stokes = u_t * np.sqrt(2 * nu / w) / nu
    # Womersley's impedance of the duct of radius D_h / 2 against the plug and Poiseuille
    a = mt.track_diameter / 2
    ka = np.sqrt(-1j * w / nu) * a
    z = 1j * w * mt.density * mt.track_length / mt.track_area
    z = z / (1 - 2 * jv(1, ka) / (ka * jv(0, ka)))
    m_e = mt.density * mt.track_length * mt.chamber_area**2 / mt.track_area
    c0 = 32 * mt.density * nu * mt.track_length * mt.chamber_area**2 / (
        mt.track_diameter**2 * mt.track_area)  # fmt: skip
    dz = 1j * w * mt.chamber_area**2 * z + w**2 * m_e - 1j * w * c0
    x = np.abs(res.mount_deflection[..., m, 2])
    f = np.abs(res.mount_force[..., m, 2])
    error = (u_t / (mt.chamber_area / mt.track_area) / w) ** 2 * np.abs(dz) / (x * f)
    return reynolds, stroke, stokes, error


@pytest.mark.parametrize("which", ["balanced", "linear"])
def test_validity_numbers_are_their_closed_forms(which, request):
    res = request.getfixturevalue(which)
    assert res.reynolds.shape == (*res.freq.shape, 3)
    for m, name in enumerate(res.mount_names):
        mt = res.powertrain.mounts[m].stiffness
        assert mt.friction == "churchill" and mt.track_flow == "quasi_steady"
        reynolds, stroke, stokes, error = _closed_forms(res, m)
        np.testing.assert_allclose(res.reynolds[..., m], reynolds, rtol=1e-12)
        np.testing.assert_allclose(res.stroke_ratio[..., m], stroke, rtol=1e-12)
        np.testing.assert_allclose(res.stokes_reynolds[..., m], stokes, rtol=1e-12)
        np.testing.assert_allclose(res.quasi_steady_error[..., m], error, rtol=1e-8)
        v = res.validity
        assert sorted(v) == sorted(["womersley", "transition", "stokes_layer", "stroke",
                                    "cavitation"])  # fmt: skip
        np.testing.assert_array_equal(v["womersley"][..., m], error > 0.05)
        np.testing.assert_array_equal(v["stroke"][..., m], stroke > 1.0)
        np.testing.assert_array_equal(
            v["cavitation"][..., m], res.min_pressure[..., m] < mt.vapour_pressure
        )
        assert not v["transition"].any() and not v["stokes_layer"].any()  # churchill, quasi-steady
        one = res.validity_numbers(name)
        np.testing.assert_array_equal(one.reynolds, res.reynolds[..., m])
    assert res.validity["womersley"].any()
    if which == "linear":  # the linear chamber strokes past its track and cavitates at 445 rpm
        j = list(RPM).index(445.0)
        assert res.validity["stroke"][0, j].all() and res.validity["cavitation"][0, j].all()


def test_linear_chamber_velocity_is_the_two_port_chamber_gain(hydraulic):
    """A rubber mount in place of the rear one: zero chamber numbers there; the others from
    X_c / X = K_b* / (K_b* - omega^2 M_e + i omega c_t) at their own axial deflection."""
    rear = dataclasses.replace(hydraulic.mounts[2], stiffness=yim2002_rubber_mount())
    pt = dataclasses.replace(hydraulic, mounts=(*hydraulic.mounts[:2], rear))
    with limits_expected():
        res = order_response(pt, RPM, engine_excitation(pt, orders=(2,)))
    assert res.hydraulic_mounts == ["engine", "transmission"]
    w = 2 * math.pi * res.freq[0]
    for m, mt in enumerate(pt.mounts[:2]):
        s = mt.stiffness
        kb = s.k_bulge * (1 + 1j * s.eta_bulge)
        m_e = s.density * s.track_length * s.chamber_area**2 / s.track_area
        c_t = (
            32
            * s.density
            * s.viscosity
            * s.track_length
            * s.chamber_area**2
            / (s.track_diameter**2 * s.track_area)
        )  # fmt: skip  laminar: the small-amplitude slope
        z_f = -(w**2) * m_e + 1j * w * c_t
        x_w = np.array([(np.asarray(mt.orientation).T @ _point_jacobian(mt.position) @ q)[2]
                        for q in res.displacement[0]])  # fmt: skip
        x_c = kb / (kb + z_f) * x_w
        np.testing.assert_allclose(res.chamber_velocity[0, :, m], 1j * w * x_c, rtol=1e-9)
        p = np.abs(z_f * x_c) / s.chamber_area  # the bulge force over the chamber area
        np.testing.assert_allclose(res.chamber_pressure[0, :, m], p, rtol=1e-9)
        p_min = s.static_pressure - p
        assert np.all(np.abs(res.min_pressure[0, :, m] - p_min) <= p * SAMPLED + 1e-9)
    assert not res.chamber_velocity[..., 2].any() and not res.reynolds[..., 2].any()
    assert np.isnan(res.min_pressure[..., 2]).all()
    assert not any(mask[..., 2].any() for mask in res.validity.values())
    assert res.floquet_multipliers is None and res.stable.all()
    with pytest.raises(ValueError, match="no hydraulic mount 'rear'"):
        res.validity_numbers("rear")


def _caught(call):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        out = call()
    return out, caught


def test_warnings_fire_once_per_kind_and_name_the_points(hydraulic):
    exc = engine_excitation(hydraulic, orders=(2,))
    _, caught = _caught(lambda: order_response(hydraulic, RPM, exc))
    kinds = [w.category for w in caught if issubclass(w.category, ModelValidityWarning)]
    assert sorted(k.__name__ for k in kinds) == sorted(
        ["QuasiSteadyTrackWarning", "FluidStrokeWarning", "CavitationWarning"]
    )
    text = {w.category: str(w.message) for w in caught}
    assert text[FluidStrokeWarning].startswith("order_response: the fluid stroke")
    # the count is of the (mount, speed, order) points the runs list: 1 + 1 + 2 + 1
    assert text[FluidStrokeWarning].endswith(
        "at 5 (mount, speed, order) point(s): mount 'engine' at 445 rpm (order 2), "
        "mount 'transmission' at 445 rpm (order 2), mount 'rear' at 250-300 rpm (order 2), "
        "mount 'rear' at 445 rpm (order 2)"
    )
    assert text[CavitationWarning].endswith(
        "at 3 (mount, speed, order) point(s): mount 'engine' at 445 rpm (order 2), "
        "mount 'transmission' at 445 rpm (order 2), mount 'rear' at 445 rpm (order 2)"
    )
    assert text[QuasiSteadyTrackWarning].endswith(
        "at 12 (mount, speed, order) point(s): mount 'engine' at 250-445 rpm (order 2), "
        "mount 'transmission' at 250-445 rpm (order 2), mount 'rear' at 250-445 rpm (order 2)"
    )
    assert all(w.filename == __file__ for w in caught)  # at the caller's line
    _, quiet = _caught(lambda: _limits_expected_call(hydraulic, exc))
    assert quiet == []
    # the balance flags no cavitation where the linear chamber did, and warns once per kind
    _, caught = _caught(lambda: order_response(hydraulic, RPM, exc, amplitude_dependent=True))
    assert [w.category for w in caught] == [QuasiSteadyTrackWarning]
    assert "9 (mount, speed, order) point(s): mount 'engine' at 250-350 rpm (order 2), " in str(
        caught[0].message
    )


def _limits_expected_call(pt, exc):
    with limits_expected():
        return order_response(pt, RPM, exc, amplitude_dependent=True)


def test_unstable_orbits_are_named_with_speed_order_and_multiplier(balanced):
    mu = np.array(balanced.floquet_multipliers)
    mu[1, 2, 0] = 1.2  # order 4 at 350 rpm past a fold
    mu[0, 5, :2] = [-1.31, 0.5]  # order 2 at 1800 rpm past a period doubling
    res = dataclasses.replace(balanced, floquet_multipliers=mu)
    assert res.stable.sum() == res.stable.size - 2
    _, caught = _caught(lambda: _warn(res, True))
    unstable = [str(w.message) for w in caught if w.category is UnstableOrbitWarning]
    assert len(unstable) == 1
    assert unstable[0].endswith(
        "at 2 point(s): 1800 rpm, order 2 (period doubling, |multiplier| 1.31), "
        "350 rpm, order 4 (fold, |multiplier| 1.2)"
    )


def test_csv_has_each_mount_model_limits_and_stability(tmp_path, balanced, linear):
    for res, stable in ((balanced, True), (linear, False)):
        with open(res.to_csv(tmp_path / "order.csv"), newline="", encoding="utf-8") as fh:
            rows = list(csv.DictReader(fh))
        assert len(rows) == res.freq.size
        for m, name in enumerate(res.mount_names):
            limits = {k: v[..., m].ravel() for k, v in res.validity.items() if k != "cavitation"}
            passed = [";".join(k for k, v in limits.items() if v[i]) for i in range(len(rows))]
            assert [r[f"model_limits_{name}"] for r in rows] == passed
            cav = [int(r[f"cavitation_{name}"]) for r in rows]
            assert cav == res.cavitation[..., m].ravel().astype(int).tolist()
            p = [float(r[f"min_pressure_{name}_kpa"]) for r in rows]
            np.testing.assert_allclose(p, 1e-3 * res.min_pressure[..., m].ravel(), rtol=1e-15)
        assert any(r["model_limits_engine"] for r in rows)
        assert ("stable" in rows[0]) is stable and ("max_multiplier" in rows[0]) is stable
        assert "harmonics" not in rows[0] and "truncation" not in rows[0]  # one H for all
        if stable:
            assert [int(r["stable"]) for r in rows] == [1] * res.freq.size
            top = [float(r["max_multiplier"]) for r in rows]
            np.testing.assert_array_equal(top, np.abs(res.floquet_multipliers[..., 0]).ravel())


def test_each_warning_counts_the_mount_speed_order_points_its_runs_list(linear):
    """Two orders: the count of each kind's warning is its mask's count, and the runs it names
    cover exactly that many grid points."""
    _, caught = _caught(lambda: _warn(linear, False))
    by_kind = {w.category: str(w.message) for w in caught}
    assert FluidStrokeWarning in by_kind
    for kind, (category, _) in VALIDITY_WARNINGS.items():
        mask = linear.validity[kind]
        if not mask.any():
            assert category not in by_kind
            continue
        head, listed = by_kind[category].rsplit(" (mount, speed, order) point(s): ", 1)
        assert int(head.rsplit(" at ", 1)[1]) == mask.sum()
        assert " and " not in listed  # every run named
        covered = 0
        for entry in listed.split("), "):
            speeds = entry.split(" at ")[1].split(" rpm")[0].split("-")
            lo, hi = float(speeds[0]), float(speeds[-1])
            covered += int(np.count_nonzero((RPM >= lo) & (RPM <= hi)))
        assert covered == mask.sum()


def test_plot_marks_limits_unstable_orbits_and_cavitation(linear, balanced):
    ax = order_response_plot(linear, validity=True, cavitation=True)
    labels = ax.get_legend_handles_labels()[1]
    assert "fluid stroke longer than the track" in labels
    assert "quasi-steady track off by > 5 % (Womersley)" in labels
    assert "chamber cavitates (p_min < p_vapour)" in labels
    stroke = [list(ln.get_xdata()) for ln in ax.lines if ln.get_marker() == "D"
              and len(ln.get_xdata())]  # fmt: skip
    assert stroke == [[445.0], [445.0], [250.0, 300.0, 445.0]]  # engine, transmission, rear
    mu = np.array(balanced.floquet_multipliers)
    mu[0, 4, 0] = 1.2
    ax = order_response_plot(dataclasses.replace(balanced, floquet_multipliers=mu),
                             quantity="displacement")  # fmt: skip
    rings = [ln for ln in ax.lines if ln.get_marker() == "o" and len(ln.get_xdata())]
    assert len(rings) == 1 and list(rings[0].get_xdata()) == [900.0]
    assert "unstable periodic orbit (Floquet)" in ax.get_legend_handles_labels()[1]
    with pytest.raises(ValueError, match="validity must be"):
        order_response_plot(linear, validity=["cavitation"])


def test_vapour_floor_balanced_where_it_does_not_act_is_the_linear_chamber(
    hydraulic, balanced, tmp_path
):
    """Under cavitation="model" the balance carries each chamber's linear-law minimum; at
    these speeds the floor never acts (p_lin > p_v + w), so the orbits are the flagged ones."""
    mounts = tuple(dataclasses.replace(m, stiffness=dataclasses.replace(m.stiffness,
                   cavitation="model")) for m in hydraulic.mounts)  # fmt: skip
    pt = dataclasses.replace(hydraulic, mounts=mounts)
    with limits_expected():
        res = order_response(pt, RPM, engine_excitation(pt, orders=(2, 4)),
                             amplitude_dependent=True)  # fmt: skip
    s = mounts[0].stiffness
    assert np.all(res.min_linear_pressure > s.vapour_pressure + s.cavitation_smoothing)
    assert not res.cavitation.any()
    np.testing.assert_allclose(res.min_pressure, res.min_linear_pressure, rtol=1e-12)
    np.testing.assert_allclose(res.chamber_velocity, balanced.chamber_velocity, rtol=1e-8)
    np.testing.assert_allclose(res.min_pressure, balanced.min_pressure, rtol=1e-8)
    with open(res.to_csv(tmp_path / "floor.csv"), newline="", encoding="utf-8") as fh:
        header = next(csv.reader(fh))
    assert {"min_linear_pressure_rear_kpa", "cavitation_rear", "stable"} <= set(header)


def test_an_unsteady_track_balances_with_its_exact_impedance():
    """With ``track_flow="unsteady"`` each mount's chamber velocity is the single mount's
    balance (exact Womersley impedance at every harmonic) at its own deflection, not the
    blocks' rational fit of it (2.7 % off in |K*| near the track resonance)."""
    unsteady = dataclasses.replace(yim2002_mount(), track_flow="unsteady")
    pt = yim2002_powertrain(unsteady)
    rpm = np.array([250.0, 300.0, 350.0, 1200.0])  # order 2 near the track resonance
    with limits_expected():
        res = order_response(pt, rpm, engine_excitation(pt, orders=(2,)), amplitude_dependent=True)
    assert res.floquet_multipliers is not None and np.all(res.stable)
    for m, mt in enumerate(pt.mounts):
        for j, f in enumerate(res.freq[0]):
            x_w = (np.asarray(mt.orientation).T @ _point_jacobian(mt.position)
                   @ res.displacement[0, j])[2]  # fmt: skip
            with limits_expected():
                one = dynamic_stiffness(mt.stiffness, [f], amplitude=abs(x_w), harmonics=1)
            v_c = 2j * math.pi * f * one.chamber_gain[0, 0] * x_w
            assert abs(res.chamber_velocity[0, j, m] - v_c) <= 1e-7 * abs(v_c), (m, j)
