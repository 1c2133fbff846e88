"""Time simulation: CasADi against python-control, linear limits, frequency-domain RMS."""

import dataclasses
import math

import control as ct
import numpy as np
import pytest

import mountctl
from mountctl import road, vehicle
from mountctl.vehicle import comfort

TIGHT = vehicle.SimulationOptions(integrator="cvodes", reltol=1e-10, abstol=1e-13)
SOLVE_IVP = {"method": "LSODA", "rtol": 1e-10, "atol": 1e-13}


@pytest.fixture
def qc_kw():
    return dataclasses.asdict(vehicle.default_quarter_car())


def _rough(t, length=60.0, **kw):
    return road.road_inputs(road.paper_rough_road(length), t, road.PAPER_SPEED, **kw)


def _compare_with_nlsys(sys, mounts, t, z, drive, outputs):
    ref_sys = vehicle.nonlinear_iosys(sys, t, mounts=mounts, road=z, engine=drive)
    ref = ct.input_output_response(ref_sys, t - t[0], 0, solve_ivp_kwargs=SOLVE_IVP)
    res = vehicle.simulate_nonlinear(sys, t, mounts=mounts, road=z, engine=drive, options=TIGHT)
    for name in outputs:
        y = ref.outputs[sys.output_labels.index(name)]
        assert np.max(np.abs(res.outputs[name] - y)) < 1e-6 * np.max(np.abs(y)), name
    return res


def test_casadi_matches_input_output_response_quarter_car(qc_kw, mount, engine):
    sys = vehicle.quarter_car(**qc_kw, engine=engine, mount=mount, track="open")
    t = np.arange(0.0, 0.4, 1e-3)
    drive = vehicle.EngineDrive(engine, 1500.0)
    res = _compare_with_nlsys(
        sys, {"mount": mount}, t, _rough(t + 0.8), drive, ["a_engine", "a_body", "v_chamber_mount"]
    )
    assert res.method == "nonlinear" and res.options["steps"] > 0
    # the applied engine force is the paper's 4 M_p w^2 R^2/L cos(2 w t)
    w = 2 * math.pi * 1500.0 / 60
    assert res.inputs["f_engine"] == pytest.approx(
        engine.shaking_force_amplitude(1500.0) * np.cos(2 * w * t), abs=1e-9
    )


def test_casadi_matches_input_output_response_full_vehicle():
    from mountctl.powertrain import yim2002_powertrain

    v = vehicle.default_full_vehicle()
    pt = yim2002_powertrain("hydraulic")
    sys = vehicle.full_vehicle(v, pt, track="open")
    t = np.arange(0.0, 0.08, 1e-3)
    z = {k: 0.05 * np.sin(2 * math.pi * (9 + i) * t) * t for i, (k) in enumerate(
        ["z_road_fl", "z_road_fr", "z_road_rl", "z_road_rr"])}  # fmt: skip
    drive = vehicle.EngineDrive(mountctl.presets.yim2002_engine(), 900.0)
    _compare_with_nlsys(
        sys, {m.name: m.stiffness for m in pt.mounts}, t, z, drive, ["a_engine", "a_body"]
    )


def test_casadi_matches_input_output_response_with_a_decoupler(qc_kw, mount, engine):
    dec = dataclasses.replace(mount, decoupler=mountctl.presets.assumed_decoupler())
    sys = vehicle.quarter_car(**qc_kw, engine=engine, mount=dec, track="open")
    assert "f_cage_mount" in sys.input_labels
    t = np.arange(0.0, 0.1, 1e-3)
    res = _compare_with_nlsys(
        sys, {"mount": dec}, t, _rough(t + 0.8), vehicle.EngineDrive(engine, 1500.0),
        ["x_plate_mount", "a_engine"],
    )  # fmt: skip
    assert res.peak("x_plate_mount") > dec.decoupler.gap  # the cage is reached
    closed = vehicle.quarter_car(**qc_kw, engine=engine, mount=dec)
    assert "x_plate_mount" in closed.output_labels


def test_nonlinear_tends_to_the_small_amplitude_linear_model(qc_kw, mount, engine):
    kw = {"engine": engine, "mount": mount, "rubber": "viscous"}
    lin = vehicle.quarter_car(**qc_kw, **kw)  # small_amplitude track
    nl = vehicle.quarter_car(**qc_kw, **kw, track="open")
    t = np.arange(0.0, 4.0, 1e-3)
    z = _rough(t)

    def gap(scale):
        zs = {k: scale * v for k, v in z.items()}
        a = vehicle.simulate_linear(lin, t, road=zs)
        b = vehicle.simulate_nonlinear(nl, t, mounts={"mount": mount}, road=zs)
        return a.rms("f_mount", transient=1.0) / b.rms("f_mount", transient=1.0) - 1.0, a, b

    small, a, b = gap(1e-4)
    assert abs(small) < 2e-3
    assert np.max(np.abs(a.outputs["a_engine"] - b.outputs["a_engine"])) < 0.01 * a.peak(
        "a_engine"
    )
    large, _, _ = gap(2.0)
    assert abs(large) > 0.05  # the turbulent and minor losses enter at 10 cm road range


def test_linear_engine_response_is_the_frequency_response(qc_kw, rubber, engine):
    sys = vehicle.quarter_car(**qc_kw, engine=engine, mount=rubber)
    rpm = 1200.0
    t = np.arange(0.0, 6.0, 2e-3)  # coarse output grid; the force is refined internally
    res = vehicle.simulate_linear(sys, t, engine=vehicle.EngineDrive(engine, rpm))
    assert res.options["refine"] >= 8
    h = vehicle.frequency_response(sys, "f_engine", "a_engine", [2 * rpm / 60])
    # least-squares phasor of the steady state at the force frequency
    tail = t > 4.0
    w = 2 * 2 * math.pi * rpm / 60
    basis = np.column_stack([np.cos(w * t[tail]), np.sin(w * t[tail])])
    (ca, sa), *_ = np.linalg.lstsq(basis, res.outputs["a_engine"][tail], rcond=None)
    expected = h.complex[0] * engine.shaking_force_amplitude(rpm)  # a = Re(H F e^{iwt})
    assert ca - 1j * sa == pytest.approx(expected, rel=1e-3)


def test_rms_from_psd_equals_rms_of_a_long_simulation(qc_kw):
    # ISO class C at 18 mph: sqrt(int |H|^2 G/v df) against the time history (line spectrum)
    sys = vehicle.quarter_car(**qc_kw)
    length, band = 330.0, (0.011, 2.83)
    prof = road.iso8608_road("C", length, seed=5, band=band, fade_in=1.0)
    t = np.arange(0.0, 40.0, 2e-3)
    res = vehicle.simulate_linear(sys, t, road=road.road_inputs(prof, t, road.PAPER_SPEED))
    f = np.linspace(0.01, 30.0, 6000)
    ff, psd = vehicle.road_psd_response(sys, "a_body", f, road.PAPER_SPEED, "C", band=band)
    assert res.rms("a_body", transient=3.0) == pytest.approx(
        math.sqrt(np.trapezoid(psd, ff)), rel=0.04
    )
    assert res.weighted_rms("a_body", "Wk", transient=5.0) == pytest.approx(
        comfort.weighted_rms_psd(ff, psd, "Wk"), rel=0.04
    )


@pytest.mark.slow
def test_rms_from_psd_long_simulation_slow(qc_kw):
    sys = vehicle.quarter_car(**qc_kw)
    length, band = 1650.0, (0.011, 2.83)
    prof = road.iso8608_road("C", length, seed=5, band=band, fade_in=1.0)
    t = np.arange(0.0, 200.0, 2e-3)
    res = vehicle.simulate_linear(sys, t, road=road.road_inputs(prof, t, road.PAPER_SPEED))
    f = np.linspace(0.01, 30.0, 12000)
    ff, psd = vehicle.road_psd_response(sys, "a_body", f, road.PAPER_SPEED, "C", band=band)
    assert res.rms("a_body", transient=5.0) == pytest.approx(
        math.sqrt(np.trapezoid(psd, ff)), rel=0.015
    )


def test_run_up_follows_the_harmonic_balance(engine):
    engine_mod = mountctl.engine.on_mount
    if not hasattr(engine_mod, "engine_response"):
        pytest.skip("engine_response not available")
    # loss-free rubber: the only damping is the nonlinear track, the same law in both solvers
    mount = dataclasses.replace(mountctl.presets.yim2002_mount(), eta_rubber=0.0, eta_bulge=0.0)
    sys = vehicle.engine_on_mount(engine, mount, track="open", rubber="elastic")
    ru = vehicle.run_up(sys, engine, 300.0, 500.0, 20.0, mounts={"mount": mount})
    hb = engine_mod.engine_response(mount, engine, ru.rpm, harmonics=3)
    rpm_pk, amp_pk = ru.peak("z_engine")
    i = int(np.argmax(hb.displacement))
    assert amp_pk == pytest.approx(hb.displacement[i], rel=0.03)
    assert rpm_pk == pytest.approx(ru.rpm[i], rel=0.03)
    assert ru.peak("f_mount")[1] == pytest.approx(hb.transmitted_force.max(), rel=0.03)


def test_linear_run_up_follows_the_steady_state(qc_kw, rubber, engine):
    sys = vehicle.quarter_car(**qc_kw, engine=engine, mount=rubber)
    ru = vehicle.run_up(sys, engine, 280.0, 480.0, 20.0)
    ss = vehicle.linear_steady_state(sys, engine, ru.rpm, "z_engine")
    rpm_pk, amp_pk = ru.peak("z_engine")
    assert amp_pk == pytest.approx(ss.max(), rel=0.02)
    assert rpm_pk == pytest.approx(ru.rpm[np.argmax(ss)], rel=0.02)
    assert 300 < rpm_pk < 420  # the 300-400 rpm engine-bounce resonance


def test_a_short_bump_is_not_stepped_over(qc_kw, mount, engine):
    sys = vehicle.quarter_car(**qc_kw, engine=engine, mount=mount, track="open")
    t = np.arange(0.0, 2.0, 1e-3)
    z = road.road_inputs(road.Bump(0.02, 0.3, position=6.0), t, road.PAPER_SPEED)
    res = vehicle.simulate_nonlinear(sys, t, mounts={"mount": mount}, road=z)
    lin = vehicle.simulate_linear(vehicle.quarter_car(**qc_kw, engine=engine, mount=mount), t,
                                  road=z)  # fmt: skip
    assert res.peak("a_body") == pytest.approx(lin.peak("a_body"), rel=0.1)
    assert res.peak("a_body") > 1.0


def test_simulation_input_validation(qc_kw, mount, engine):
    open_sys = vehicle.quarter_car(**qc_kw, engine=engine, mount=mount, track="open")
    t = np.arange(0.0, 0.1, 1e-3)
    with pytest.raises(ValueError, match="open nonlinear channels"):
        vehicle.simulate_linear(open_sys, t)
    with pytest.raises(ValueError, match="mount parameters"):
        vehicle.simulate_nonlinear(open_sys, t, mounts={})
    with pytest.raises(ValueError, match="no open channel"):
        vehicle.simulate_nonlinear(open_sys, t, mounts={"mount2": mount})
    with pytest.raises(ValueError, match="no input"):
        vehicle.simulate_nonlinear(
            open_sys, t, mounts={"mount": mount}, road={"z_road_front": 0 * t}
        )
    with pytest.raises(ValueError, match="uniformly"):
        vehicle.simulate_nonlinear(open_sys, np.r_[t, 0.5], mounts={"mount": mount})
    with pytest.raises(ValueError, match="shape"):
        vehicle.simulate_nonlinear(open_sys, t, mounts={"mount": mount}, road={"z_road": [0.0]})
    with pytest.raises(ValueError, match="negative speed"):
        vehicle.simulate_nonlinear(
            open_sys, t, mounts={"mount": mount}, engine=vehicle.EngineDrive(engine, 10.0, -1e3)
        )
    with pytest.raises(ValueError, match="integrator"):
        vehicle.SimulationOptions(integrator="rk4")
    with pytest.raises(RuntimeError, match="failed"):
        vehicle.simulate_nonlinear(
            open_sys,
            t,
            mounts={"mount": mount},
            engine=vehicle.EngineDrive(engine, 3000.0),
            options=vehicle.SimulationOptions(integrator="cvodes", max_num_steps=1, max_step=1e-6),
        )


def test_half_car_nonlinear_small_road_is_linear(mount):
    p, e = vehicle.default_half_car(), vehicle.default_half_car_engine()
    names = vehicle.mount_names(len(e.mount_positions))
    t = np.arange(0.0, 2.0, 1e-3)
    z = {k: 1e-4 * v for k, v in _rough(t, wheelbase=p.wheelbase).items()}
    nl = vehicle.simulate_nonlinear(
        vehicle.half_car(p, e, mount, track="open", rubber="viscous"),
        t,
        mounts=dict.fromkeys(names, mount),
        road=z,
    )
    lin = vehicle.simulate_linear(vehicle.half_car(p, e, mount, rubber="viscous"), t, road=z)
    for name in ("a_engine", "a_body", "f_mount2"):
        assert np.max(np.abs(nl.outputs[name] - lin.outputs[name])) < 5e-3 * lin.peak(name), name


def test_compiled_rhs_equals_the_virtual_machine(qc_kw, mount, engine, monkeypatch):
    from mountctl.vehicle import implicit

    sys = vehicle.quarter_car(**qc_kw, engine=engine, mount=mount, track="open")
    t = np.arange(0.0, 0.3, 1e-3)
    kw = {"mounts": mount, "road": _rough(t + 0.8), "engine": vehicle.EngineDrive(engine, 1500.0)}
    for integrator in ("dopri5", "cvodes"):
        opts = vehicle.SimulationOptions(integrator=integrator)
        monkeypatch.delenv("MOUNTCTL_NO_COMPILE", raising=False)
        fast = vehicle.simulate_nonlinear(sys, t, **kw, options=opts)
        monkeypatch.setenv("MOUNTCTL_NO_COMPILE", "1")
        ref = vehicle.simulate_nonlinear(sys, t, **kw, options=opts)
        for name in ("a_engine", "a_body", "v_chamber_mount"):
            assert fast.rms(name) == pytest.approx(ref.rms(name), rel=1e-9), name
            assert np.max(np.abs(fast.outputs[name] - ref.outputs[name])) < 1e-9 * np.max(
                np.abs(ref.outputs[name])
            )
    # another linear solver for CVODES's Newton matrix: the same answer to the tolerance
    monkeypatch.setattr(implicit, "LINEAR_SOLVER", "lapacklu")
    kw["options"] = opts
    lu = vehicle.simulate_nonlinear(sys, t, **kw)
    assert lu.rms("a_engine") == pytest.approx(ref.rms("a_engine"), rel=1e-5)


def test_a_short_grid_with_a_sampled_road_and_a_closed_track(qc_kw, mount, engine):
    sys = vehicle.quarter_car(**qc_kw, engine=engine, mount=mount, track="open")
    t = np.linspace(0.0, 0.01, 3)
    z = _rough(t + 0.8)
    cvodes = vehicle.SimulationOptions(integrator="cvodes")
    with pytest.raises(ValueError, match=r"need at least 4 time points .* got 3"):
        vehicle.simulate_nonlinear(sys, t, mounts=mount, road=z, options=cvodes)
    # the explicit scheme's not-a-knot spline of 3 points is the parabola through them
    res = vehicle.simulate_nonlinear(sys, t, mounts=mount, road=z)
    assert res.options["solver"].startswith("dopri5") and np.all(
        np.isfinite(res.outputs["a_engine"])
    )
    # one hydraulic parameter set for a system whose track is closed: named, not ignored
    closed = vehicle.quarter_car(**qc_kw, engine=engine, mount=mount, track="paper")
    t = np.arange(0.0, 0.05, 1e-3)
    with pytest.raises(ValueError, match=r"no open mount channel .* track='open'"):
        vehicle.simulate_nonlinear(closed, t, mounts=mount, road=_rough(t))


def test_a_signal_name_on_the_response_names_where_it_is(qc_kw, mount, engine):
    qc = vehicle.quarter_car(**qc_kw, engine=engine, mount=mount)
    t = np.linspace(0.0, 0.1, 101)
    res = vehicle.simulate_linear(qc, t)
    time, y = res  # python-control's unpacking still works
    assert time is res.time and y.shape == (len(qc.output_labels), t.size)
    with pytest.raises(KeyError, match=r"response\.outputs\['a_body'\]"):
        res["a_body"]
    with pytest.raises(KeyError, match=r"response\.inputs\['z_road'\]"):
        res["z_road"]
    with pytest.raises(KeyError, match="no signal 'a_bdy'"):
        res["a_bdy"]
