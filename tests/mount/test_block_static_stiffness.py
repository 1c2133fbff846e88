"""The blocks' static stiffness from a given rubber static stiffness (e.g. a sag test)."""

import control as ct
import numpy as np
import pytest

from mountctl.mount.blocks import hydraulic_mount, rubber_mount
from mountctl.presets import yim2002_mount

M = yim2002_mount()
K_STATIC = 360e3  # N/m, from a sag test: below K_m, as every passive ladder's


def _sag(block, mass=75.0, g=9.81):
    """Static sag (m, into the mount) of a mass on the block, base fixed: the DC gain of
    the mass's displacement per unit load, times m g."""
    body = ct.ss([[0, 1], [0, 0]], [[0, 0], [1 / mass, 1 / mass]], np.eye(2), 0,
                 inputs=["f_top", "load"], outputs=["x_top", "v_top"], name="body")  # fmt: skip
    sys = ct.interconnect([block, body], inputs=["load"], outputs=["x_top"])
    return float(ct.dcgain(sys)) * mass * g  # the weight m g pushes x_top down into the mount


@pytest.mark.parametrize("build", [rubber_mount, hydraulic_mount])
def test_dc_gain_is_the_given_static_stiffness_and_the_sag_is_m_g_over_it(build):
    block = build(M, rubber="prony", base="fixed", static_stiffness=K_STATIC)
    k0 = ct.dcgain(block[["f_base"], ["x_top"]])
    assert float(k0) == pytest.approx(K_STATIC, rel=1e-9)
    assert _sag(block[["f_top"], ["x_top", "v_top"]]) == pytest.approx(
        75.0 * 9.81 / K_STATIC, rel=1e-9
    )


def test_default_is_the_ladders_own_and_the_reference_point_holds():
    plain = hydraulic_mount(M, rubber="prony", base="fixed")
    assert float(ct.dcgain(plain[["f_base"], ["x_top"]])) == pytest.approx(
        0.82 * M.k_rubber, rel=5e-3
    )
    given = rubber_mount(M, rubber="prony", base="fixed", static_stiffness=K_STATIC)
    k10 = complex(given[["f_base"], ["x_top"]](2j * np.pi * 10.0))
    assert k10 == pytest.approx(M.k_rubber * (1 + 1j * M.eta_rubber), rel=1e-6)


def test_a_static_stiffness_for_another_model_is_an_error():
    with pytest.raises(ValueError, match="static_stiffness is a parameter of the 'prony'"):
        hydraulic_mount(M, rubber="viscous", static_stiffness=K_STATIC)
