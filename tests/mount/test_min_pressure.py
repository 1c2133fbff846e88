"""The minimum chamber pressure over a cycle: the first-harmonic shortcut is the sampled minimum.

With the mean and the first harmonic only, the sampled minimum of P0 + Re(P1 e^{i theta_n})
lies at one of the two samples beside theta = pi - arg P1; the shortcut must give exactly the
minimum over all N samples (written out here), and the general path must agree with it.
"""

import math

import numpy as np

from mountctl.mount.stiffness import min_pressure
from mountctl.presets import yim2002_mount


def test_first_harmonic_minimum_is_the_sampled_minimum():
    mount = yim2002_mount()
    rng = np.random.default_rng(1)
    p = 1e5 * (rng.normal(size=(3000, 2)) + 1j * rng.normal(size=(3000, 2)))
    p[:, 0] = p[:, 0].real
    p[:5, 1] = [1e5, -1e5, 1e5j, -1e5j, 0.0]  # minima exactly on a sample, and no harmonic
    for n in (512, 7):
        theta = 2 * math.pi * np.arange(n) / n
        wave = p[:, :1].real + p[:, 1:].real * np.cos(theta) - p[:, 1:].imag * np.sin(theta)
        want = mount.static_pressure + wave.min(axis=1)
        np.testing.assert_allclose(min_pressure(mount, p, samples=n), want, rtol=1e-15, atol=1e-9)
    # the general path (a zero second harmonic appended) takes the full grid
    p3 = np.concatenate([p, np.zeros((p.shape[0], 1))], axis=1)
    np.testing.assert_allclose(min_pressure(mount, p3), min_pressure(mount, p), atol=1e-9)
