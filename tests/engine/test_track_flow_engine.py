"""The engine on an unsteady-track mount: the exact Womersley impedance at every harmonic.

With laminar friction and no minor loss, the unsteady track's loss law (the friction minus its
laminar part) vanishes: the engine on the mount is linear, and its response is the one-degree-
of-freedom closed form X = F / (K*(omega) - m omega^2) with the mount's exact K* (eq. 9 and the
Womersley impedance), not the blocks' four-state fit of it.
"""

import dataclasses

import numpy as np
import pytest

from mountctl.engine.on_mount import engine_mass, engine_response
from mountctl.mount.linear import linear_dynamic_stiffness
from mountctl.mount.stiffness import dynamic_stiffness
from mountctl.presets import yim2002_engine, yim2002_mount


@pytest.mark.parametrize("track_flow", ["quasi_steady", "unsteady"])
def test_linear_engine_response_is_the_closed_form(track_flow):
    mount = dataclasses.replace(
        yim2002_mount(), track_flow=track_flow, friction="laminar", minor_loss=0.0
    )
    engine = yim2002_engine()
    rpm = np.array([200.0, 330.0, 600.0, 1500.0])  # below the cavitating band
    res = engine_response(mount, engine, rpm, 1)
    f = res.frequency
    k = np.asarray(linear_dynamic_stiffness(mount, f).stiffness).ravel()
    x = res.excitation[:, 1] / (k - engine_mass(engine) * (2 * np.pi * f) ** 2)
    np.testing.assert_allclose(res.displacement_harmonics[:, 1], x, rtol=1e-9)


def test_dynamic_stiffness_flags_the_stokes_layer_beyond_laminar():
    mount = dataclasses.replace(yim2002_mount(), track_flow="unsteady")
    freq = np.linspace(5.0, 15.0, 11)
    res = dynamic_stiffness(mount, freq, [1e-4, 2e-3], 1)
    # U delta / nu with the track velocity amplitude U = (A_c / A_t) omega |X_c|
    omega = 2 * np.pi * freq
    u = mount.chamber_area / mount.track_area * omega * np.abs(res.chamber_gain)
    u = u * res.amplitude[:, None]
    re = u * np.sqrt(2 * mount.viscosity / omega) / mount.viscosity
    np.testing.assert_array_equal(res.laminar_breakdown, re > 500.0)
    assert res.laminar_breakdown[1].any() and not res.laminar_breakdown[0].any()
    quasi = dynamic_stiffness(yim2002_mount(), freq, [2e-3], 1)
    assert not quasi.laminar_breakdown.any()  # a quasi-steady track assumes no laminar layer
