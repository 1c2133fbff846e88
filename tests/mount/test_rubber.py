import math

import numpy as np
import pytest

from mountctl.mount.rubber import causal_rubber, storage_rise_per_decade


@pytest.mark.parametrize("eta", [0.05, 0.077, 0.08, 0.2])
def test_prony_loss_factor_band_and_reference(eta):
    k, f_ref = 393e3, 10.0
    el = causal_rubber(k, eta, "prony", f_ref)
    f = np.logspace(0, math.log10(200), 300)
    kk = el.complex_stiffness(2 * math.pi * f)
    assert np.all(np.abs(kk.imag / kk.real / eta - 1) < 0.10)
    assert el.complex_stiffness(2 * math.pi * f_ref).real == pytest.approx(k, rel=1e-12)


def test_storage_rise_kramers_kronig():
    # a constant loss factor eta forces storage ~ omega^a, a = (2/pi) atan(eta): 12.4 %/decade
    eta = 0.08
    assert storage_rise_per_decade(eta) == pytest.approx(0.124, abs=1e-3)
    el = causal_rubber(1.0, eta, "prony", 10.0)
    rise = (
        el.complex_stiffness(2 * math.pi * 100).real / el.complex_stiffness(2 * math.pi * 10).real
        - 1
    )
    assert rise == pytest.approx(10 ** (2 / math.pi * math.atan(eta)) - 1, rel=0.05)
    assert el.static_stiffness < 1.0


def test_viscous_and_elastic():
    el = causal_rubber(100.0, 0.1, "viscous", 5.0)
    assert el.complex_stiffness(2 * math.pi * 5.0) == pytest.approx(100 * (1 + 0.1j))
    assert causal_rubber(100.0, 0.1, "elastic").c == 0.0
    assert causal_rubber(100.0, 0.0, "prony").n_states == 0
