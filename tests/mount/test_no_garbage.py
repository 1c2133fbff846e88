"""Every dynamic stiffness is finite, resolved and dissipative, or a ConvergenceError naming the
point; at absurd but valid inputs the answer is either the physical limit or that error."""

import dataclasses

import numpy as np
import pytest

import mountctl
from mountctl import ConvergenceError, presets
from mountctl.mount.results import check_stiffness


@pytest.mark.parametrize("amplitude", [None, 1e-3])
def test_bulge_beyond_double_precision_raises_naming_the_point(amplitude):
    with pytest.warns(UserWarning, match="outside the plausible range"):
        m = dataclasses.replace(presets.yim2002_mount(), k_bulge=1e22)
    with pytest.raises(ConvergenceError, match=r"at 10 Hz.*not resolved"):
        mountctl.dynamic_stiffness(m, [10.0], amplitude, 7)


@pytest.mark.parametrize("amplitude", [None, 1e-3])
def test_blocked_fluid_limit_at_very_high_frequency(amplitude):
    """At 1e20 Hz the fluid cannot move: K* = K_m (1 + i eta_m) + K_b (1 + i eta_b)."""
    m = presets.yim2002_mount()
    k = mountctl.dynamic_stiffness(m, [1e20], amplitude, 7).stiffness[0, 0]
    ref = m.k_rubber * (1 + 1j * m.eta_rubber) + m.k_bulge * (1 + 1j * m.eta_bulge)
    assert k == pytest.approx(ref, rel=1e-9)


def test_non_dissipative_and_non_finite_results_are_refused():
    res = mountctl.dynamic_stiffness(presets.yim2002_mount(), [5.0, 10.0], 1e-3, 3)
    k = res.stiffness.copy()
    k[0, 1] = k[0, 1].real - 1j * abs(k[0, 1])
    with pytest.raises(ConvergenceError, match=r"10 Hz, X = 1 mm: Im K\* < 0"):
        check_stiffness(dataclasses.replace(res, stiffness=k))
    k[0, 1] = np.nan
    with pytest.raises(ConvergenceError, match=r"10 Hz, X = 1 mm: K\* is not finite"):
        check_stiffness(dataclasses.replace(res, stiffness=k))
    assert check_stiffness(res) is res
