"""Extreme but valid inputs: a finite answer, or a ValueError that names the point.

Where double precision can hold the answer it is computed (and checked against an independent
property: the RMS of a constant, the homogeneity of a PSD integral, the power law of a
weighting far above its band, the linearity of rubber in G); where it cannot, the error names
the input point instead of passing NaN or inf on.
"""

import dataclasses
import math
import warnings

import numpy as np
import pytest

import mountctl
from mountctl import fe, road, vehicle
from mountctl._validate import finite_output
from mountctl.presets import yim2002_mount
from mountctl.vehicle import comfort


def test_finite_output_names_the_first_bad_point():
    with pytest.raises(ValueError, match=r"force is not finite \(inf\) at rpm = 2000 rev/min"):
        finite_output(np.array([1.0, np.inf]), "force", [("rpm", [1000.0, 2000.0], "rev/min")])
    with pytest.raises(ValueError, match=r"'b' is not finite \(nan\) at state = x_body"):
        finite_output({"a": [[1.0]], "b": [[np.nan]]}, "outputs", [("state", ["x_body"], "")])
    with pytest.raises(ValueError, match=r"at amplitude = 0.002 m, index \[1, 0\]"):
        finite_output(
            np.array([[1.0], [complex(0, np.inf)]]), "k", [("amplitude", [1, 2e-3], "m")]
        )
    ok = np.arange(3.0)
    assert finite_output(ok, "x") is ok


def test_road_psd_beyond_double_precision_names_the_spatial_frequency():
    with pytest.raises(ValueError, match=r"n = 1e-300 cycle/m"):
        road.iso8608_psd([1.0, 1e-300], "C")
    # far above: the exact power law, G_d(n0) (n/n0)^-2
    g = road.iso8608_psd(1e300, "C")
    assert g == pytest.approx(256e-6 * (1e300 / 0.1) ** -2, rel=1e-12)
    qc = vehicle.quarter_car(**dataclasses.asdict(vehicle.default_quarter_car()))
    with pytest.raises(ValueError, match=r"ISO 8608 PSD.*n = "):
        vehicle.road_psd_response(qc, qc.output_labels[0], [1e-300, 1.0], 10.0)


def test_road_delays_and_profiles_beyond_double_precision():
    with pytest.raises(ValueError, match=r"axle delay.*wheelbase 1e\+300 m, speed 1e-300"):
        road.axle_delay(1e300, 1e-300)
    with pytest.raises(ValueError, match="amplitude sums to inf"):
        road.HarmonicRoad(np.ones(2), np.full(2, 1e308), np.zeros(2))
    with pytest.raises(ValueError, match=r"time = 1e\+300 s"):
        road.road_inputs(road.Bump(0.05, 1.0), [0.0, 1e300], 1e10)


def test_comfort_of_huge_signals_and_frequencies():
    t = np.arange(1000) * 1e-3
    assert comfort.rms(t, np.full(1000, -1e300)) == pytest.approx(1e300, rel=1e-12)
    s = np.array([1.0, 2.0, 3.0])
    f = np.array([2.0, 5.0, 8.0])
    ref = comfort.weighted_rms_psd(f, s)
    assert comfort.weighted_rms_psd(f, 1e300 * s) == pytest.approx(1e150 * ref, rel=1e-12)
    # far above the band the weighting falls as a power of f (degrees of its polynomials),
    # through the frequencies where the polynomials overflow
    for name in ("Wk", "Wd"):
        w = comfort.weighting(name)
        slope = len(w.num[0][0]) - len(w.den[0][0])
        lo, mid, hi = comfort.weighting_magnitude(name, [1e20, 1e60, 1e90])
        assert math.log10(mid / lo) == pytest.approx(slope * 40, rel=1e-9), name
        assert math.log10(hi / lo) == pytest.approx(slope * 70, rel=1e-9), name
    with pytest.raises(ValueError, match=r"weighted signal.*time = "):
        comfort.weighted_signal(np.arange(100) * 1e300, np.ones(100), "Wk")


def test_fe_beyond_double_precision():
    geom, mat = fe.AnnularBush(0.01, 0.02, 0.02), fe.RubberMaterial(1e6, 0.45, 1100.0, 0.1)
    with pytest.raises(ValueError, match=r"frequency = 1e\+300 Hz"):
        fe.solve(geom, mat, "axial", mesh_size=0.004, frequency=1e300)
    # rubber at fixed Poisson ratio is linear in G: a stiff one is not an overflow
    k = fe.solve(geom, mat, "axial", mesh_size=0.004).stiffness
    with pytest.warns(UserWarning, match="shear_modulus"):  # valid, and far from plausible
        stiff = dataclasses.replace(mat, shear_modulus=1e300)
    assert fe.solve(geom, stiff, "axial", mesh_size=0.004).stiffness == pytest.approx(
        k * 1e294, rel=1e-9
    )


def test_a_simulation_beyond_double_precision_names_the_state_and_time():
    qc = vehicle.quarter_car(**dataclasses.asdict(vehicle.default_quarter_car()))
    t = np.array([0.0, 1e300])
    z = road.road_inputs(road.Bump(0.05, 0.5), t, 10.0)
    with pytest.raises(ValueError, match=r"linear simulation.*state = .*time = 1e\+300 s"):
        vehicle.simulate_linear(qc, t, road=z)


def test_a_block_passes_the_frequency_only_to_a_track_method_that_reads_it():
    m = mountctl.presets.yim2002_mount()
    # the frequency still sets the rubber's reference (the block at an operating point)
    a = mountctl.hydraulic_mount(m, track="paper", frequency=30.0)
    b = mountctl.hydraulic_mount(m, track="paper", reference_frequency=30.0)
    assert np.array_equal(a.A, b.A) and np.array_equal(a.D, b.D)
    c_eq = mountctl.track_damping(m, "equivalent", chamber_amplitude=1e-3, frequency=10.0)
    eq = mountctl.hydraulic_mount(m, track="equivalent", chamber_amplitude=1e-3, frequency=10.0)
    assert np.array_equal(eq.A, mountctl.hydraulic_mount(m, track=c_eq, frequency=10.0).A)


@pytest.mark.parametrize(
    ("fields", "derived"),
    [
        ({"chamber_area": 1e300, "track_area": 1e-300}, "equivalent_fluid_mass"),
        ({"track_length": 1e300, "density": 1e300}, "equivalent_fluid_mass"),
        ({"density": 1e-300, "track_length": 1e-300}, "equivalent_fluid_mass"),
        ({"k_bulge": 1e-300, "density": 1e300}, "fluid_resonance_hz"),
    ],
)
def test_fields_that_combine_into_overflow_are_named(fields, derived):
    with pytest.raises(ValueError, match=derived) as info:
        dataclasses.replace(yim2002_mount(), **fields)
    assert any(name in str(info.value) for name in fields)


@pytest.mark.parametrize("harmonics", [1, 7])
def test_an_overflowing_point_is_named_without_numpy_warnings_first(harmonics):
    with warnings.catch_warnings():
        warnings.filterwarnings("error")  # a RuntimeWarning of numpy would fail here
        warnings.filterwarnings("ignore", message="amplitude", category=UserWarning)
        with pytest.raises(ValueError, match=r"did not converge at X = 1e\+103 mm, 10 Hz"):
            mountctl.dynamic_stiffness(yim2002_mount(), [10.0], 1e100, harmonics)
