"""Bad input gets a clear error naming the parameter and the value in every wing."""

import dataclasses
import subprocess
import sys

import numpy as np
import pytest

import mountctl
import mountctl.cli


@pytest.mark.parametrize("bad", [0, -2, 1.7, "3", True])
def test_harmonics_validated(mount, engine, bad):
    with pytest.raises(ValueError, match="harmonics"):
        mountctl.dynamic_stiffness(mount, [10.0], 1e-3, harmonics=bad)
    with pytest.raises(ValueError, match="harmonics"):
        mountctl.dynamic_stiffness(mount, [10.0], harmonics=bad)
    with pytest.raises(ValueError, match="harmonics"):
        mountctl.engine_response(mount, engine, [300.0], harmonics=bad)


@pytest.mark.parametrize("bad", ["393", True, None, [1.0]])
def test_numbers_only(mount, bad):
    with pytest.raises(ValueError, match="k_rubber"):
        dataclasses.replace(mount, k_rubber=bad)


def test_undamped_resonance_raises_not_nan(mount, rubber):
    m = dataclasses.replace(mount, eta_rubber=0.0, eta_bulge=0.0, friction=0.0)
    with pytest.raises(ValueError, match=r"unbounded at 11\.11"):
        mountctl.dynamic_stiffness(m, [m.fluid_resonance_hz])
    r0 = dataclasses.replace(rubber, eta_rubber=0.0)
    f_n = np.sqrt(r0.k_rubber / 75.0) / (2 * np.pi)
    with pytest.raises(ValueError, match="unbounded"):
        mountctl.transmissibility(r0, 75.0, [f_n])


def test_an_overflowing_frequency_is_named_as_such(mount):
    # omega^2 M_e overflows: a floating-point limit, not a resonance of the mount
    with pytest.raises(ValueError, match=r"1e\+300 Hz: the frequency is too high"):
        mountctl.linear_dynamic_stiffness(mount, [10.0, 1e300])
    k = mountctl.linear_dynamic_stiffness(mount, [1e150]).stiffness
    assert np.all(np.isfinite(k))


def test_parameter_consistency(mount):
    d = mountctl.presets.assumed_decoupler()
    with pytest.raises(ValueError, match="vapour_pressure"):
        dataclasses.replace(mount, vapour_pressure=2e5)
    with pytest.raises(ValueError, match=r"decoupler\.area"):
        dataclasses.replace(mount, decoupler=dataclasses.replace(d, area=2e-3))
    with pytest.raises(ValueError, match="smoothing"):
        dataclasses.replace(d, smoothing=d.gap)
    with pytest.raises(ValueError, match="rubber model"):
        mountctl.rubber_mount(
            dataclasses.replace(mountctl.presets.yim2002_rubber_mount(), eta_rubber=0.0),
            rubber="bogus",
        )
    with pytest.raises(ValueError, match="method"):
        mountctl.transmissibility(mount, 75.0, [1.0], track="bogus")
    assert mountctl.track_damping(mount, np.int64(100)) == 100.0
    with pytest.raises(ValueError, match="scalar"):
        mountctl.track_damping(mount, "equivalent", chamber_amplitude=[1e-3, 2e-3], frequency=10)


def test_clear_messages(mount, engine):
    with pytest.raises(ValueError, match="freq must be real numbers in Hz"):
        mountctl.dynamic_stiffness(mount, "abc")
    with pytest.raises(ValueError, match="freq is None"):
        mountctl.dynamic_stiffness(mount, None)
    with pytest.raises(ValueError, match="rpm"):
        mountctl.engine_response(mount, engine, [[300.0, 400.0]])
    with pytest.raises(ValueError, match="amplitude=None"):
        mountctl.dynamic_stiffness(mount, [10.0], 0.0)
    from mountctl.nonlinear.harmonic_balance import HBOptions

    with pytest.raises(ValueError, match="300 rpm"):
        mountctl.engine_response(
            mount, engine, [300.0], harmonics=3, options=HBOptions(max_iter=1, tol=1e-15)
        )
    res = mountctl.dynamic_stiffness(mount, [1.0, 2.0])
    import matplotlib.pyplot as plt

    _, ax = plt.subplots()
    with pytest.raises(ValueError, match="single Axes"):
        mountctl.dynamic_stiffness_plot(res, ax)
    with pytest.raises(ValueError, match="TransmissibilityResult"):
        mountctl.transmissibility_plot(res)


def test_toml_errors_name_the_file(tmp_path):
    p = tmp_path / "e.toml"
    p.write_text(
        "[engine]\nmass = 75.0\nreciprocating_mass = 1.67\ncrank_radius = 0.0445\n"
        "rod_length = 0.155\ncylinders = 6\n"
    )
    with pytest.raises(ValueError, match=r"e.toml \[engine\].*cylinders"):
        mountctl.load_toml(p)
    p.write_text("[engine\nmass = 1")
    with pytest.raises(ValueError, match=r"e\.toml: not valid TOML"):
        mountctl.load_toml(p)


def test_cli_version_module_and_no_dir_on_bad_only(tmp_path):
    r = subprocess.run(
        [sys.executable, "-m", "mountctl", "--version"], capture_output=True, text=True
    )
    assert r.returncode == 0 and r.stdout.startswith("mountctl ")
    out = tmp_path / "never"
    assert mountctl.cli.main(["reproduce", "--out", str(out), "--only", "bogus"]) == 1
    assert not out.exists()


def test_result_method_labels(mount, rubber):
    dec = dataclasses.replace(mount, decoupler=mountctl.presets.assumed_decoupler())
    assert mountctl.dynamic_stiffness(mount, [10.0], 1e-3).method == "equivalent damping"
    assert mountctl.dynamic_stiffness(dec, [10.0], 1e-3).method == "harmonic balance"
    assert mountctl.dynamic_stiffness(rubber, [10.0], 1e-3).method == "linear"
    assert mountctl.dynamic_stiffness(mount, [10.0], 1e-3, 3).force_harmonics.shape == (1, 1, 4)


def test_inputs_of_fe_comfort_and_powertrain():
    from mountctl import fe, powertrain
    from mountctl.vehicle import comfort

    assert comfort.weighting("wk") is not None
    with pytest.raises(ValueError, match="metres"):
        fe.solve(
            fe.MainRubber(), mountctl.presets.yim2002_rubber_material(), "vertical", mesh_size=1.0
        )
    with pytest.raises(ValueError, match="hundreds of thousands"):
        fe.MainRubber().mesh(1e-6)
    rubber_pt = mountctl.presets.yim2002_powertrain(mount="rubber")
    assert powertrain.modes(rubber_pt).frequencies.size == 6
    ct_ = mountctl.presets.yim2002_crank_train()
    with pytest.raises(ValueError, match="cylinders"):
        dataclasses.replace(ct_, cylinders=4.0)
    ex = powertrain.engine_excitation(mountctl.presets.yim2002_powertrain(), orders=2)
    assert ex is not None
