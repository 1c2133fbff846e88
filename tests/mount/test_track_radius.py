"""The unsteady track's duct radius (track_radius) against Womersley's closed form."""

import dataclasses
import math

import control as ct
import numpy as np
import pytest
from scipy.special import jv

from mountctl.mount.blocks import hydraulic_mount
from mountctl.mount.rubber import rubber_stiffness
from mountctl.mount.track_flow import fit_impedance, track_impedance, womersley_number
from mountctl.mount.two_port import MountNumbers, two_port
from mountctl.presets import yim2002_mount

M = dataclasses.replace(yim2002_mount(), track_flow="unsteady")
W = 2 * math.pi * np.array([0.5, 5.0, 11.0, 50.0, 200.0])


def _womersley(a, area, m, w):
    """Womersley's impedance of a round duct of radius a and area ``area``, Pa s/m^3."""
    ka = np.sqrt(-1j * w / m.viscosity) * a
    return 1j * w * m.density * m.track_length / (area * (1 - 2 * jv(1, ka) / (ka * jv(0, ka))))


def test_a_round_duct_whose_area_and_diameter_agree():
    d = 3e-3
    m = dataclasses.replace(M, track_diameter=d, track_area=math.pi * d * d / 4)
    given = dataclasses.replace(m, track_radius=d / 2)
    z = _womersley(d / 2, m.track_area, m, W)
    assert track_impedance(m, W) == pytest.approx(z, rel=1e-10)
    assert track_impedance(given, W) == pytest.approx(z, rel=1e-10)
    steady = 128 * m.density * m.viscosity * m.track_length / (math.pi * d**4)  # Poiseuille
    assert float(track_impedance(m, 0.0).real) == pytest.approx(steady, rel=1e-12)


def test_the_radius_of_a_round_track_of_the_papers_area():
    a = math.sqrt(M.track_area / math.pi)  # 1.693 mm against D_h / 2 = 1.5 mm
    m = dataclasses.replace(M, track_radius=a)
    assert track_impedance(m, W) == pytest.approx(_womersley(a, M.track_area, M, W), rel=1e-10)
    assert float(womersley_number(m, 10.0)) == pytest.approx(
        a * math.sqrt(2 * math.pi * 10.0 / M.viscosity), rel=1e-12
    )
    steady = 8 * M.density * M.viscosity * M.track_length / (M.track_area * a * a)
    assert float(track_impedance(m, 0.0).real) == pytest.approx(steady, rel=1e-12)
    # the blocks' fit follows the radius too (its dimensionless form holds for every duct)
    assert np.abs(fit_impedance(m, W) / track_impedance(m, W) - 1).max() < 0.01


def test_default_is_the_hydraulic_radius_and_the_field_is_checked():
    z = _womersley(M.track_diameter / 2, M.track_area, M, W)
    assert track_impedance(M, W) == pytest.approx(z, rel=1e-10)
    assert M.track_radius is None and M.womersley_radius == M.track_diameter / 2
    with pytest.raises(ValueError, match="track_radius"):
        dataclasses.replace(M, track_radius=-1e-3)


def test_the_blocks_error_from_the_fit_is_the_stated_one():
    """The block's K* (the fit) against the same two-port with Womersley's exact impedance
    from scipy's J_n: 2.66 % in |K*| near 9.7 Hz, 1.08 deg in the loss angle (the docstring)."""
    f = np.linspace(5.0, 15.0, 1001)
    w = 2 * math.pi * f
    blk = hydraulic_mount(M, base="fixed")  # Prony rubber: no v_top feed-through
    k_fit = ct.frequency_response(blk[["f_base"], ["x_top"]], w).complex.ravel()
    z = 1j * w * M.chamber_area**2 * _womersley(M.track_diameter / 2, M.track_area, M, w)
    k_exact = two_port(
        MountNumbers.of(M), w, fluid=z, rubber=lambda k, e, om: rubber_stiffness(k, e, om, "prony")
    ).f_base["x_top"]
    mag = np.abs(k_fit) / np.abs(k_exact) - 1
    ang = np.degrees(np.angle(k_fit) - np.angle(k_exact))
    assert np.abs(mag).max() == pytest.approx(0.0266, abs=5e-4)
    assert f[np.abs(mag).argmax()] == pytest.approx(9.72, abs=0.05)
    assert np.abs(ang).max() == pytest.approx(1.08, abs=0.01)
