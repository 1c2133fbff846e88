"""The powertrain plots name what they draw: zero-to-peak amplitudes, in the unit shown."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest

from mountctl.powertrain import order_response, order_response_plot, yim2002_powertrain


@pytest.fixture(scope="module")
def response():
    res = order_response(yim2002_powertrain("rubber"), np.linspace(300.0, 3000.0, 5))
    yield res
    plt.close("all")


@pytest.mark.parametrize(
    ("kw", "label", "scale", "data"),
    [
        ({}, "force on base along mount axis w (kN, 0-pk)", 1e-3, "mount_force"),
        ({"quantity": "displacement", "coordinate": "z"}, "|z| (mm, 0-pk)", 1e3, "z"),
        ({"quantity": "displacement", "coordinate": "ry"}, "|ry| (mrad, 0-pk)", 1e3, "ry"),
        ({"quantity": "acceleration", "coordinate": "x"}, "|x| (m/s^2, 0-pk)", 1.0, "x"),
    ],
)
def test_the_y_label_says_unit_and_zero_to_peak(response, kw, label, scale, data):
    ax = order_response_plot(response, **kw)
    assert ax.get_ylabel() == label
    # the line drawn is the modulus of the phasor (its zero-to-peak amplitude) times the scale
    if data == "mount_force":
        expected = np.abs(response.mount_force[0, :, 0, 2])
    else:
        j = ("x", "y", "z", "rx", "ry", "rz").index(data)
        source = response.acceleration if "acceleration" in kw.values() else response.displacement
        expected = np.abs(source[0, :, j])
    np.testing.assert_allclose(ax.lines[0].get_ydata(), scale * expected, rtol=1e-12)
