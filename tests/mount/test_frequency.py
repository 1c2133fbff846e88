import numpy as np
import pytest

import mountctl


def test_limits_of_exact_stiffness(mount, rubber):
    res = mountctl.dynamic_stiffness(mount, [0.0, 2e4])
    eta = 0.077
    assert res.stiffness[0, 0] == pytest.approx(393e3 * (1 + 1j * eta), rel=1e-12)
    assert res.stiffness[0, 1] == pytest.approx(503e3 * (1 + 1j * eta), rel=1e-5)
    r = mountctl.dynamic_stiffness(rubber, np.linspace(0, 100, 5))
    assert np.allclose(r.stiffness, 393e3 * (1 + 1j * eta))
    assert res.stiffness.shape == (1, 2) and res.amplitude.tolist() == [0.0]


def test_loss_angle_positive_and_peak_near_fluid_resonance(mount):
    f = np.linspace(1, 40, 2000)
    res = mountctl.linear_dynamic_stiffness(mount, f, track="paper")
    assert np.all(res.loss_angle > 0)
    assert np.all(res.loss_factor > 0)
    lam = mountctl.dynamic_stiffness(mount, f)
    # lightly damped (laminar): the loss peak lies between the stiffness notch
    # f_n sqrt(K_m/(K_m+K_b)) (zero of K*) and the fluid resonance f_n (pole of K*)
    f_peak = f[np.argmax(lam.loss_angle[0])]
    f_n = mount.fluid_resonance_hz
    assert f_n * np.sqrt(393 / 503) < f_peak < f_n


def test_transmissibility_limits(rubber):
    res = mountctl.transmissibility(rubber, 75.0, [0.0, 200.0])
    assert abs(res.transmissibility[0]) == pytest.approx(1.0)
    assert res.magnitude[1] < 0.1


def test_bad_grids(mount):
    for bad in ([], [np.nan], [-1.0], [[1.0, 2.0]]):
        with pytest.raises(ValueError, match="freq"):
            mountctl.dynamic_stiffness(mount, bad)
    with pytest.raises(ValueError, match="mass"):
        mountctl.transmissibility(mount, 0.0, [1.0])
    with pytest.raises(ValueError, match="mount"):
        mountctl.dynamic_stiffness("mount", [1.0])


def test_plot_returns_axes(mount):
    res = mountctl.dynamic_stiffness(mount, np.linspace(1, 50, 20))
    axs = mountctl.dynamic_stiffness_plot(res)
    assert len(axs) == 2 and axs[0].get_ylabel() == "|K*| (N/mm)"
    ax = mountctl.transmissibility_plot(mountctl.transmissibility(mount, 75, [1, 2, 3]))
    assert ax.get_xlabel() == "frequency (Hz)"
