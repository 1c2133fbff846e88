"""The Lur'e partition: slices of A, B, C, D by signal name, shared by the frequency-domain
plant and the time simulation; checked against a closed-form oscillator."""

import math

import control as ct
import numpy as np
import pytest

from mountctl.mount.blocks import hydraulic_mount
from mountctl.mount.channels import block_channels, mount_plant
from mountctl.nonlinear.lure import Channel, LurePlant, lure_partition

M, K, C = 2.0, 800.0, 3.0  # kg, N/m, N s/m


def _oscillator():
    """A mass on a spring, its damper force left open: x' = v, M v' = -K x + f + u."""
    return ct.ss(
        [[0.0, 1.0], [-K / M, 0.0]],
        [[0.0, 0.0], [1.0 / M, 1.0 / M]],
        [[1.0, 0.0], [0.0, 1.0], [-K, 0.0]],
        [[0.0, 0.0], [0.0, 0.0], [1.0, 1.0]],
        inputs=["f", "f_damper"],
        outputs=["x", "v", "m_a"],
        name="oscillator",
    )


DAMPER = Channel("f_damper", "v", lambda v: -C * v, -C, odd=True)


def test_partition_slices_the_system_by_name():
    sys = _oscillator()
    part = lure_partition(sys, excitation=["f"], channels=[DAMPER], outputs=["m_a", "x"])
    a, b, c, d = (np.asarray(m) for m in (sys.A, sys.B, sys.C, sys.D))
    assert part.excitation_index == (0,) and part.channel_input_index == (1,)
    assert part.channel_output_index == (1,) and part.output_index == (2, 0)
    assert np.array_equal(part.a, a)
    assert np.array_equal(part.b_w, b[:, [0]]) and np.array_equal(part.b_u, b[:, [1]])
    assert np.array_equal(part.c_y, c[[1]]) and np.array_equal(part.c_z, c[[2, 0]])
    assert np.array_equal(part.d_zw, d[[2, 0]][:, [0]])
    assert np.array_equal(part.d_zu, d[[2, 0]][:, [1]])
    assert part.d_yw.shape == part.d_yu.shape == (1, 1) and not part.algebraic_loop
    assert part.laws == [DAMPER.law]


def test_closing_a_linear_law_gives_the_damped_oscillator():
    # phi(v) = -C v closed around the partition: x' = (A + B_u (-C) C_y) x, whose poles are
    # the roots of M s^2 + C s + K (closed form)
    part = lure_partition(_oscillator(), excitation=["f"], channels=[DAMPER])
    a_cl = part.a + part.b_u * DAMPER.small_signal_gain @ part.c_y
    wn, zeta = math.sqrt(K / M), C / (2 * math.sqrt(K * M))
    expected = -zeta * wn + 1j * wn * math.sqrt(1 - zeta**2)
    poles = np.linalg.eigvals(a_cl)
    assert poles[np.argmax(poles.imag)] == pytest.approx(expected, rel=1e-12)


def test_plant_gains_are_the_partition_blocks():
    sys = _oscillator()
    plant = LurePlant(sys, excitation={"f": 0}, channels=[DAMPER], outputs=["x", "m_a"])
    part = plant.partition
    w = np.array([0.0, 7.0, 31.0])
    g_yw, g_yu, g_zw, g_zu = plant.gains(w)
    for n, wk in enumerate(w):
        res = np.linalg.inv(1j * wk * np.eye(2) - part.a)
        assert g_yw[n] == pytest.approx((part.c_y @ res @ part.b_w + part.d_yw)[:, 0])
        assert g_yu[n] == pytest.approx(part.c_y @ res @ part.b_u + part.d_yu)
        assert g_zw[n] == pytest.approx((part.c_z @ res @ part.b_w + part.d_zw)[:, 0])
        assert g_zu[n] == pytest.approx(part.c_z @ res @ part.b_u + part.d_zu)
    assert g_zw[0, 0] == pytest.approx(1.0 / K)  # static compliance


def test_algebraic_loop_is_detected():
    sys = _oscillator()
    loop = Channel("f_damper", "m_a", lambda y: 0.1 * y, 0.1)
    assert lure_partition(sys, channels=[loop]).algebraic_loop


def test_partition_validates_signal_names():
    sys = _oscillator()
    with pytest.raises(ValueError, match="input 'g' not in the system's inputs"):
        lure_partition(sys, excitation=["g"])
    with pytest.raises(ValueError, match="output 'a' not in the system's outputs"):
        lure_partition(sys, outputs=["a"])
    with pytest.raises(ValueError, match="input 'f_track' not in"):
        lure_partition(sys, channels=[Channel("f_track", "v", abs, 0.0)])


def test_renamed_channel_keeps_its_law(mount):
    (track,) = block_channels(mount, "front")
    (base,) = mount_plant(mount).channels
    assert (track.input, track.output) == ("f_track_front", "v_chamber_front")
    assert (track.small_signal_gain, track.odd) == (base.small_signal_gain, base.odd)
    v = np.linspace(-0.5, 0.5, 11)  # chamber velocity, m/s
    assert np.array_equal(track.law(v), base.law(v))
    assert base.renamed("front").input == track.input


def test_mount_block_partition_names_its_signals(mount):
    part = lure_partition(
        hydraulic_mount(mount, track="open", base="fixed"),
        excitation=["x_top", "v_top"],
        channels=mount_plant(mount).channels,
        outputs=mount_plant(mount).outputs,
    )
    assert part.excitation == ("x_top", "v_top")
    assert [c.input for c in part.channels] == ["f_track"]
    assert part.outputs == ("f_base", "p_chamber", "x_chamber")
