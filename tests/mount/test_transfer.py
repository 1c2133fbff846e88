"""K*(s) and T(s) as python-control systems against the frequency-domain routes."""

import dataclasses
import math
import warnings

import control as ct
import numpy as np
import pytest

from mountctl.mount import (
    dynamic_stiffness,
    hydraulic_mount,
    presets,
    rubber_mount,
    stiffness_tf,
    transmissibility,
    transmissibility_tf,
)

FREQ = np.logspace(-1, math.log10(300.0), 150)
MOUNTS = {
    "rubber": presets.yim2002_rubber_mount(),
    "hydraulic": presets.yim2002_mount(),
    "decoupler": dataclasses.replace(
        presets.yim2002_mount(), decoupler=presets.assumed_decoupler()
    ),
}
RTOL = 1e-6


def _fresp(sys, freq):
    return np.asarray(ct.frequency_response(sys, 2 * math.pi * np.asarray(freq)).complex).ravel()


@pytest.mark.parametrize("rubber", ["prony", "viscous", "elastic"])
@pytest.mark.parametrize("which", list(MOUNTS))
def test_stiffness_tf_equals_dynamic_stiffness(which, rubber):
    m = MOUNTS[which]
    k = stiffness_tf(m, rubber=rubber)
    assert (k.input_labels, k.output_labels) == (["x_top"], ["f_base"])
    want = dynamic_stiffness(m, FREQ, rubber=rubber).complex[0]
    np.testing.assert_allclose(_fresp(k, FREQ), want, rtol=RTOL)


@pytest.mark.parametrize("rubber", ["prony", "viscous", "elastic"])
@pytest.mark.parametrize("which", list(MOUNTS))
def test_transmissibility_tf_equals_transmissibility(which, rubber):
    m = MOUNTS[which]
    t = transmissibility_tf(m, 75.0, rubber=rubber)
    assert (t.input_labels, t.output_labels) == (["x_base"], ["x_top"])
    want = transmissibility(m, 75.0, FREQ, rubber=rubber).complex
    np.testing.assert_allclose(_fresp(t, FREQ), want, rtol=RTOL)


@pytest.mark.parametrize("rubber", ["prony", "viscous"])
@pytest.mark.parametrize("amplitude", [1e-4, 1e-3, 2e-3])
@pytest.mark.parametrize("freq", [5.0, 10.0, 20.0])
def test_amplitude_dependent_block_at_its_own_frequency(rubber, amplitude, freq):
    m = MOUNTS["hydraulic"]
    k = stiffness_tf(m, rubber=rubber, amplitude=amplitude, frequency=freq)
    want = dynamic_stiffness(m, [freq], amplitude=amplitude).complex[0, 0]
    assert complex(k(2j * math.pi * freq)) == pytest.approx(want, rel=RTOL)


def test_naive_tf_of_the_block_is_not_the_stiffness():
    # the trap: f_base / x_top alone drops the velocity path
    m = MOUNTS["hydraulic"]
    blk = hydraulic_mount(m, rubber="viscous", base="fixed")
    naive = complex(ct.ss2tf(blk[1, 0])(2j * math.pi * 50.0))
    right = complex(stiffness_tf(m, rubber="viscous")(2j * math.pi * 50.0))
    assert abs(naive / right - 1) > 0.05


@pytest.mark.parametrize("which", list(MOUNTS))
def test_base_fixed_blocks_have_no_unused_signals(which):
    m = MOUNTS[which]
    blk = hydraulic_mount(m, base="fixed") if which != "rubber" else rubber_mount(m, base="fixed")
    assert blk.input_labels == ["x_top", "v_top"]
    mass = ct.ss(
        [[0, 1], [0, 0]],
        [[0], [1 / 75.0]],
        np.eye(2),
        0,
        name="mass",
        inputs=["f"],
        outputs=["z", "v"],
    )
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sys = ct.interconnect(
            [mass, blk],
            connections=[
                ["mount.x_top", "mass.z"],
                ["mount.v_top", "mass.v"],
                ["mass.f", "mount.f_top"],
            ],
            inplist=["mass.f"],
            outlist=["mount.f_base"],
            inputs=["f_engine"],
            outputs=["f_base"],
        )
    assert sys.noutputs == 1
    # the base is no input: nothing unused on the input side (unused outputs are the
    # block's other measurements, p_chamber and x_chamber)
    assert not [w for w in caught if "input" in str(w.message)]


def test_base_option_is_checked():
    with pytest.raises(ValueError, match="'free' or 'fixed'"):
        rubber_mount(MOUNTS["rubber"], base="ground")


def test_stiffness_tf_errors():
    with pytest.raises(ValueError, match="frequency"):
        stiffness_tf(MOUNTS["hydraulic"], amplitude=1e-3)
    with pytest.raises(ValueError, match="closed track"):
        stiffness_tf(MOUNTS["hydraulic"], track="open")
    with pytest.raises(ValueError, match="RubberMount or HydraulicMount"):
        stiffness_tf("mount")
    with pytest.raises(ValueError, match="hysteretic rubber"):
        dynamic_stiffness(MOUNTS["hydraulic"], [10.0], amplitude=1e-3, rubber="prony")
