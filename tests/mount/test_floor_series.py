"""The floored chamber pressure's waveform from the floor law: never below the vapour pressure,
its minimum the result's, where the truncated series of the floored pressure rings below."""

import dataclasses

import numpy as np

from mountctl import presets
from mountctl.mount.cavitation import floor_pressure_series, min_floor_pressure, solve_chamber
from mountctl.mount.channels import mount_plant


def test_floor_series_stays_on_the_floor():
    m = dataclasses.replace(presets.yim2002_mount(), cavitation="model")
    f, a = np.array([8.0, 11.0]), np.array([2e-3])
    w = np.zeros((1, 2, 2), complex)
    w[..., 1] = -1j * a[:, None]
    sol = solve_chamber(mount_plant, m, f, w, 11, pressure=1)
    assert sol.floor.all()
    series = floor_pressure_series(m, sol.p_linear, 4096)
    assert series.min() >= m.vapour_pressure - 1e-9
    assert np.allclose(series.min(-1), min_floor_pressure(m, sol.p_linear), rtol=0, atol=1.0)
    # the truncated series of the floored pressure (harmonics 0..H of p_chamber) undershoots
    k = np.arange(sol.z.shape[2])
    theta = 2 * np.pi * np.arange(4096) / 4096
    truncated = m.static_pressure + np.real(sol.z[..., 1] @ np.exp(1j * np.outer(k, theta)))
    assert truncated.min() < m.vapour_pressure - 100.0
