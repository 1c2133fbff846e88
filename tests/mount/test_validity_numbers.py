"""ValidityNumbers: a mount's validity numbers from its chamber velocity, as the stiffness's."""

import math

import numpy as np
import pytest

from mountctl.mount.results import ValidityNumbers
from mountctl.mount.stiffness import dynamic_stiffness
from mountctl.presets import yim2002_mount, yim2002_rubber_mount
from mountctl.warnings import limits_expected


def test_numbers_from_the_chamber_velocity_are_the_stiffness_numbers():
    m = yim2002_mount()
    freq = np.array([4.0, 9.0, 12.0, 30.0])
    with limits_expected():
        res = dynamic_stiffness(m, freq, [0.5e-3, 2e-3])
    x = res.amplitude[:, None] * np.ones(freq.size)
    v_c = 2j * math.pi * freq * res.chamber_gain * x  # the first harmonic at x_top = X
    num = ValidityNumbers(m, freq, v_c, x, res.stiffness * x, res.min_pressure)
    for name in ("reynolds", "stroke_ratio", "stokes_reynolds", "quasi_steady_error"):
        np.testing.assert_allclose(getattr(num, name), getattr(res, name), rtol=1e-12)
    for kind, mask in res.validity.items():
        np.testing.assert_array_equal(num.validity[kind], mask)
    assert num.validity["stroke"].any() and num.validity["womersley"].any()


def test_no_motion_at_the_mean_and_only_a_hydraulic_mount():
    num = ValidityNumbers(yim2002_mount(), np.array([0.0, 10.0]), np.array([0.0, 0.01j]),
                          np.array([1e-3, 1e-3]), np.array([0.0, 400.0]))  # fmt: skip
    assert num.stokes_reynolds[0] == 0 and num.stroke_ratio[0] == 0
    assert num.quasi_steady_error[0] == 0 and num.quasi_steady_error[1] > 0
    assert not num.cavitation.any()
    with pytest.raises(ValueError, match="HydraulicMount"):
        ValidityNumbers(yim2002_rubber_mount(), 10.0, np.zeros(1), np.ones(1), np.ones(1))
