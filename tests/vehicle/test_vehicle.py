"""Vehicle models: poles against hand-written M, C, K matrices, statics, transfer functions."""

import dataclasses
import math

import control as ct
import numpy as np
import pytest

import mountctl
from mountctl import road, vehicle

G = 9.81


def _poles(m, c, k):
    n = m.shape[0]
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(m, k), -np.linalg.solve(m, c)]])
    return np.sort_complex(np.linalg.eigvals(a))


def _assemble(n, elements):
    """Sum of k d d^T over elements (k, d): d the deflection's gradient in the coordinates."""
    out = np.zeros((n, n))
    for k, d in elements:
        d = np.asarray(d, dtype=float)
        out += k * np.outer(d, d)
    return out


def _dc_gravity(sys):
    """Static response to gravity (9.81 m/s^2) by output name."""
    gain = ct.dcgain(sys)[:, sys.input_labels.index("gravity")]
    return {name: G * float(v) for name, v in zip(sys.output_labels, gain, strict=True)}


def _same_poles(sys, expected):
    got = np.sort_complex(ct.poles(sys))
    assert got == pytest.approx(expected, rel=1e-9, abs=1e-9)


@pytest.fixture
def qc():
    return vehicle.default_quarter_car()


def test_classic_quarter_car_poles(qc):
    ms, mu, ks, cs, kt = (qc.sprung_mass, qc.unsprung_mass, qc.k_suspension, qc.c_suspension,
                          qc.k_tyre)  # fmt: skip
    m = np.diag([ms, mu])
    k = _assemble(2, [(ks, [1, -1]), (kt, [0, 1])])
    c = _assemble(2, [(cs, [1, -1])])
    _same_poles(vehicle.quarter_car(**dataclasses.asdict(qc)), _poles(m, c, k))


def test_quarter_car_with_engine_on_hydraulic_mount_poles(qc, mount, engine):
    # coordinates (z_body, z_wheel, z_engine, x_chamber); elastic rubber, track damping c
    c_t = mountctl.track_damping(mount, "paper")
    km, kb, me = mount.k_rubber, mount.k_bulge, mount.equivalent_fluid_mass
    m = np.diag([qc.sprung_mass, qc.unsprung_mass, engine.mass, me])
    k = _assemble(
        4,
        [
            (qc.k_suspension, [1, -1, 0, 0]),
            (qc.k_tyre, [0, 1, 0, 0]),
            (km, [-1, 0, 1, 0]),  # main rubber on z_engine - z_body
            (kb, [-1, 0, 1, -1]),  # bulge on z_engine - z_body - x_chamber
        ],
    )
    c = _assemble(4, [(qc.c_suspension, [1, -1, 0, 0]), (c_t, [0, 0, 0, 1])])
    sys = vehicle.quarter_car(
        **dataclasses.asdict(qc), engine=engine, mount=mount, track="paper", rubber="elastic"
    )
    _same_poles(sys, _poles(m, c, k))


def test_quarter_car_with_rubber_mount_poles(qc, rubber, engine):
    c_r = rubber.k_rubber * rubber.eta_rubber / (2 * math.pi * 10.0)  # viscous at 10 Hz
    m = np.diag([qc.sprung_mass, qc.unsprung_mass, engine.mass])
    k = _assemble(3, [(qc.k_suspension, [1, -1, 0]), (qc.k_tyre, [0, 1, 0]),
                      (rubber.k_rubber, [-1, 0, 1])])  # fmt: skip
    c = _assemble(3, [(qc.c_suspension, [1, -1, 0]), (c_r, [-1, 0, 1])])
    sys = vehicle.quarter_car(
        **dataclasses.asdict(qc), engine=engine, mount=rubber, rubber="viscous"
    )
    _same_poles(sys, _poles(m, c, k))


def test_half_car_poles_with_engine_on_three_mounts(rubber):
    p = vehicle.default_half_car()
    e = vehicle.default_half_car_engine()
    a, b = p.cg_to_front, p.cg_to_rear
    # coordinates (z, theta, z_wf, z_wr, z_e, theta_e); a point at x rises by z - x theta
    m = np.diag([p.body_mass, p.pitch_inertia, p.front.unsprung_mass, p.rear.unsprung_mass,
                 e.mass, e.pitch_inertia])  # fmt: skip
    springs = [
        (p.front.k_suspension, [1, -a, -1, 0, 0, 0]),
        (p.rear.k_suspension, [1, b, 0, -1, 0, 0]),
        (p.front.k_tyre, [0, 0, 1, 0, 0, 0]),
        (p.rear.k_tyre, [0, 0, 0, 1, 0, 0]),
    ]
    dampers = [(p.front.c_suspension, springs[0][1]), (p.rear.c_suspension, springs[1][1])]
    k4, c4 = _assemble(6, springs)[:4, :4], _assemble(6, dampers)[:4, :4]
    _same_poles(vehicle.half_car(p), _poles(m[:4, :4], c4, k4))
    for x in e.mount_positions:
        springs.append((rubber.k_rubber, [-1, e.position + x, 0, 0, 1, -x]))
    k = _assemble(6, springs)
    c = _assemble(6, dampers)
    sys = vehicle.half_car(p, e, rubber, rubber="elastic")
    _same_poles(sys, _poles(m, c, k))


def test_static_deflections_under_gravity(qc, mount, rubber, engine):
    ms, mu, me = qc.sprung_mass, qc.unsprung_mass, engine.mass
    for mnt in (mount, rubber):
        sys = vehicle.quarter_car(  # static stiffness K: the ladder's is below it
            **dataclasses.asdict(qc), engine=engine, mount=mnt, rubber="viscous"
        )
        dc = _dc_gravity(sys)
        assert dc["tyre_deflection"] == pytest.approx(-(ms + mu + me) * G / qc.k_tyre, rel=1e-9)
        assert dc["suspension_travel"] == pytest.approx(-(ms + me) * G / qc.k_suspension, rel=1e-9)
        # rubber and hydraulic mounts share the static stiffness K_m
        assert dc["mount_deflection"] == pytest.approx(-me * G / mnt.k_rubber, rel=1e-9)
        assert dc["f_mount"] == pytest.approx(-me * G, rel=1e-9)
    classic = vehicle.quarter_car(**dataclasses.asdict(qc))
    dc = ct.dcgain(classic)[:, 1] * G
    assert dc[classic.output_labels.index("z_wheel")] == pytest.approx(-(ms + mu) * G / qc.k_tyre)


def test_half_and_full_vehicle_statics(mount):
    h = vehicle.default_half_car()
    e = vehicle.default_half_car_engine()
    sys = vehicle.half_car(h, e, mount)
    dc = _dc_gravity(sys)
    wb = h.wheelbase
    front = (h.body_mass * h.cg_to_rear + e.mass * (h.cg_to_rear + e.position)) / wb
    rear = h.body_mass + e.mass - front
    assert dc["f_tyre_front"] == pytest.approx((front + h.front.unsprung_mass) * G, rel=1e-9)
    assert dc["f_tyre_rear"] == pytest.approx((rear + h.rear.unsprung_mass) * G, rel=1e-9)
    assert dc["f_mount"] == pytest.approx(-e.mass * G, rel=1e-9)
    from mountctl.powertrain import yim2002_powertrain

    v = vehicle.default_full_vehicle()
    pt = yim2002_powertrain("hydraulic")
    full = vehicle.full_vehicle(v, pt)
    dc = _dc_gravity(full)
    x_pt = v.powertrain_position[0]
    front = (v.body_mass * v.cg_to_rear + pt.mass * (v.cg_to_rear + x_pt)) / v.wheelbase / 2
    assert dc["f_tyre_fl"] == pytest.approx((front + v.front.unsprung_mass) * G, rel=1e-9)
    assert dc["f_tyre_fr"] == pytest.approx(dc["f_tyre_fl"], rel=1e-9)
    total = sum(dc[f"f_tyre_{c}"] for c in vehicle.CORNERS)
    mass = v.body_mass + pt.mass + 2 * v.front.unsprung_mass + 2 * v.rear.unsprung_mass
    assert total == pytest.approx(mass * G, rel=1e-9)
    for m in pt.mounts:  # the default layout shares the weight equally (75 kg each)
        assert dc[f"f_mount_{m.name}"] == pytest.approx(-75.0 * G, rel=1e-6)


def test_full_vehicle_without_powertrain_matches_two_quarter_cars_in_heave():
    # identical front/rear corners and a CG in the middle: heave, pitch and roll uncouple
    c = vehicle.Corner(20e3, 1500.0, 40.0, 200e3)
    v = vehicle.FullVehicleParams(1200.0, 400.0, 1500.0, 1.35, 1.35, 1.5, 1.5, c, c)
    full = vehicle.full_vehicle(v, powertrain=None)
    qc = vehicle.quarter_car(300.0, 40.0, 20e3, 1500.0, 200e3)
    heave = np.sort_complex(ct.poles(qc))
    got = ct.poles(full)
    for p in heave:
        assert np.min(np.abs(got - p)) < 1e-8 * abs(p)


def test_transfer_functions(qc, mount, engine):
    sys = vehicle.quarter_car(**dataclasses.asdict(qc), engine=engine, mount=mount)
    low = vehicle.frequency_response(sys, "z_road", "z_body", [0.0, 100.0])
    assert low.magnitude[0] == pytest.approx(1.0, rel=1e-12)
    assert low.magnitude[1] < 1e-3
    tr = vehicle.vehicle_transfers(sys, [0.0, 1.0, 50.0], road.PAPER_SPEED)
    assert tr["engine_force_to_body_force"].magnitude[0] == pytest.approx(1.0, rel=1e-12)
    # 0 at DC up to round-off: 3e-12 when python-control evaluates through slycot (tb05ad)
    assert tr["road_to_body_acceleration"].magnitude[0] == pytest.approx(0.0, abs=1e-11)
    with pytest.raises(ValueError, match="no output"):
        vehicle.frequency_response(sys, "z_road", "a_nothing", [1.0])
    with pytest.raises(ValueError, match="freq"):
        vehicle.frequency_response(sys, "z_road", "a_body", [-1.0])


def test_road_transfer_against_a_delayed_sine_simulation():
    # steady-state amplitude of the half car on a sinusoidal road (time domain, with the
    # wheelbase delay of road_inputs) vs |H_front + H_rear e^{-i w tau}|
    p = vehicle.default_half_car()
    sys = vehicle.half_car(p)
    f, speed = 1.3, 10.0
    prof = road.HarmonicRoad([f / speed], [0.01], [0.0])
    t = np.arange(0.0, 25.0, 2e-3)
    z = road.road_inputs(prof, t, speed, wheelbase=p.wheelbase)
    res = vehicle.simulate_linear(sys, t, road=z)
    tail = t > 15.0
    amp = 0.5 * np.ptp(res.outputs["a_body"][tail])
    h = vehicle.road_transfer(sys, "a_body", [f], speed, wheelbase=p.wheelbase)
    assert amp == pytest.approx(0.01 * h.magnitude[0], rel=2e-3)


def test_builders_validate_their_input(qc, engine, mount):
    kw = dataclasses.asdict(qc)
    with pytest.raises(ValueError, match="both engine and mount"):
        vehicle.quarter_car(**kw, engine=engine)
    with pytest.raises(ValueError, match="HydraulicMount or RubberMount"):
        vehicle.quarter_car(**kw, engine=engine, mount="soft")
    with pytest.raises(ValueError, match="mass"):
        vehicle.quarter_car(**{**kw, "sprung_mass": -1.0})
    with pytest.raises(ValueError, match="HalfCarParams"):
        vehicle.half_car(qc)
    with pytest.raises(ValueError, match="3 mounts"):
        vehicle.half_car(
            vehicle.default_half_car(), vehicle.default_half_car_engine(), [mount, mount]
        )
    with pytest.raises(ValueError, match="mount_positions"):
        vehicle.PitchPlaneEngine(100.0, 5.0, 1.0, (0.0,))
    with pytest.raises(ValueError, match="k_tyre"):
        vehicle.QuarterCarParams(300.0, 40.0, 2e4, 1e3, 0.0)


def test_open_track_exposes_channels(qc, engine, mount):
    sys = vehicle.quarter_car(**dataclasses.asdict(qc), engine=engine, mount=mount, track="open")
    assert "f_track_mount" in sys.input_labels
    assert "v_chamber_mount" in sys.output_labels
    half = vehicle.half_car(
        vehicle.default_half_car(), vehicle.default_half_car_engine(), mount, track="open"
    )
    assert [s for s in half.input_labels if s.startswith("f_track")] == [
        "f_track_mount1",
        "f_track_mount2",
        "f_track_mount3",
    ]


def test_full_vehicle_records_its_wheelbase_for_the_road_functions():
    v = vehicle.default_full_vehicle()
    sys = vehicle.full_vehicle(v, powertrain=None)
    f = [0.5, 1.0, 2.0]
    given = vehicle.road_psd_response(sys, "a_body", f, 10.0, wheelbase=v.wheelbase)
    own = vehicle.road_psd_response(sys, "a_body", f, 10.0)
    np.testing.assert_array_equal(own[1], given[1])
    h = vehicle.road_transfer(sys, "z_body", f, 10.0)
    np.testing.assert_array_equal(
        h.complex, vehicle.road_transfer(sys, "z_body", f, 10.0, wheelbase=v.wheelbase).complex
    )


def test_half_car_records_its_wheelbase_for_the_road_functions():
    p = vehicle.default_half_car()
    sys = vehicle.half_car(p, vehicle.default_half_car_engine(), mountctl.presets.yim2002_mount())
    assert sys.params["wheelbase"] == p.wheelbase
    f = [0.5, 1.0, 2.0, 5.0]
    given = vehicle.road_psd_response(sys, "a_body", f, 10.0, wheelbase=p.wheelbase)
    own = vehicle.road_psd_response(sys, "a_body", f, 10.0)
    np.testing.assert_array_equal(own[1], given[1])
    other = vehicle.road_psd_response(sys, "a_body", f, 10.0, wheelbase=2 * p.wheelbase)
    assert not np.allclose(other[1], own[1])  # the recorded wheelbase is the one used


def test_full_vehicle_without_a_powertrain_says_so():
    v = vehicle.default_full_vehicle()
    with pytest.warns(UserWarning, match="without a powertrain"):
        sys = vehicle.full_vehicle(v)
    assert "f_engine" not in sys.input_labels
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        vehicle.full_vehicle(v, powertrain=None)  # on purpose: no warning


def test_two_axles_without_wheelbase_raise_a_plain_message():
    p = vehicle.default_half_car()
    sys = vehicle.half_car(p)
    sys.params = {}  # a two-axle system that does not record its wheelbase
    with pytest.raises(ValueError, match="no wheelbase"):
        vehicle.road_transfer(sys, "z_body", [1.0], 10.0)
