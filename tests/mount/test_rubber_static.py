"""The causal ladder with a given static stiffness: k_0 as given, K (1 + i eta) at f_ref,
passive (positive branches), and its default unchanged."""

import math

import numpy as np
import pytest

from mountctl.mount.rubber import causal_rubber, rubber_stiffness

K, ETA = 393e3, 0.077


@pytest.mark.parametrize("ratio", [0.7, 0.82, 0.9])
def test_given_static_stiffness(ratio):
    el = causal_rubber(K, ETA, static_stiffness=ratio * K, reference_frequency=12.0)
    # the ladder's own sum at 0 Hz and at f_ref (Maxwell branches k s tau / (1 + s tau))
    assert complex(el.complex_stiffness(0.0)) == pytest.approx(ratio * K, rel=1e-10)
    k_ref = complex(el.complex_stiffness(2 * math.pi * 12.0))
    assert k_ref == pytest.approx(K * (1 + 1j * ETA), rel=1e-9)
    assert min(el.k_branch) > 0 and min(el.tau_branch) > 0
    # storage rises monotonically from k_0 (a passive ladder)
    w = np.logspace(-2, 4, 200)
    assert np.all(np.diff(el.complex_stiffness(w).real) >= 0)


def test_default_unchanged_and_bad_values_refused():
    assert causal_rubber(K, ETA).static_stiffness == pytest.approx(0.8225 * K, rel=1e-3)
    w = np.array([1.0, 60.0])
    assert np.array_equal(
        rubber_stiffness(K, ETA, w, "prony"), causal_rubber(K, ETA).complex_stiffness(w)
    )
    with pytest.raises(ValueError, match="below K"):
        causal_rubber(K, ETA, static_stiffness=K)
    with pytest.raises(ValueError, match="'prony' ladder"):
        causal_rubber(K, ETA, "viscous", static_stiffness=0.9 * K)
    with pytest.raises(ValueError, match="no passive"):
        causal_rubber(K, ETA, static_stiffness=0.97 * K)
