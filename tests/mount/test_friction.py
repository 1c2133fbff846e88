import math

import casadi as ca
import numpy as np
import pytest
from scipy.optimize import brentq

from mountctl.mount.friction import check_friction, friction_factor, friction_loss

D, NU = 3e-3, 1.8e-6


def _u(re):
    return re * NU / D


def test_churchill_laminar_limit():
    for re in (1.0, 10.0, 300.0, 1000.0):
        assert friction_factor("churchill", _u(re), D, NU) == pytest.approx(64 / re, rel=2e-3)


def _colebrook_smooth(re):
    # 1/sqrt(f) = -2 log10(2.51 / (Re sqrt(f))), solved independently
    g = lambda s: s + 2 * math.log10(2.51 * s / re)  # noqa: E731  (s = 1/sqrt(f))
    s = brentq(g, 1.0, 50.0)
    return 1 / s**2


@pytest.mark.parametrize("re", [1e4, 1e5, 1e6])
def test_churchill_turbulent_matches_colebrook(re):
    assert friction_factor("churchill", _u(re), D, NU) == pytest.approx(
        _colebrook_smooth(re), rel=0.03
    )


def test_blasius_and_constant():
    assert friction_factor("blasius", _u(2e4), D, NU) == pytest.approx(0.3164 * 2e4**-0.25)
    assert friction_factor(0.03, _u(2e4), D, NU) == pytest.approx(0.03)
    assert friction_factor("laminar", _u(500), D, NU) == pytest.approx(64 / 500)


@pytest.mark.parametrize("model", ["laminar", "blasius", "churchill", 0.03])
def test_loss_value_and_derivative_finite_at_zero(model):
    u = ca.SX.sym("u")
    phi = friction_loss(model, u, D, NU)
    fun = ca.Function("f", [u], [phi, ca.jacobian(phi, u)])
    for x in (0.0, 1e-14, -1e-9, 1e-3, -5.0, 30.0):
        val, der = (float(v) for v in fun(x))
        assert math.isfinite(val) and math.isfinite(der)
    # odd in u and equal to the NumPy path
    for x in (0.01, 0.3, 4.0, 25.0):
        assert float(fun(x)[0]) == pytest.approx(-float(fun(-x)[0]), rel=1e-12)
        assert float(fun(x)[0]) == pytest.approx(float(friction_loss(model, np.float64(x), D, NU)))


def test_churchill_slope_at_zero_is_poiseuille():
    u = ca.SX.sym("u")
    der = ca.Function("d", [u], [ca.jacobian(friction_loss("churchill", u, D, NU), u)])
    assert float(der(0.0)) == pytest.approx(64 * NU / D, rel=1e-9)


def test_check_friction_rejects():
    with pytest.raises(ValueError, match="friction"):
        check_friction("friction", "moody")
    with pytest.raises(ValueError, match="friction"):
        check_friction("friction", float("nan"))
    with pytest.raises(ValueError, match="friction"):
        check_friction("friction", True)
