"""engine_response(harmonics="auto"): each speed at its own H, equal to the fixed-H response at
that H, with the change from H - 2 below the tolerance and the one before not."""

import dataclasses
import warnings

import numpy as np
import pytest

from mountctl.engine.on_mount import engine_response
from mountctl.engine.presets import yim2002_engine
from mountctl.mount.presets import yim2002_mount
from mountctl.nonlinear import HBOptions
from mountctl.warnings import CavitationWarning

RPM = np.array([800.0, 1500.0, 3000.0, 6000.0])


def _response(mount, h, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CavitationWarning)
        return engine_response(mount, yim2002_engine(), RPM, h, **kw)


def test_auto_equals_fixed_h_at_each_speeds_h():
    m, opts = yim2002_mount(), HBOptions(harmonic_tolerance=1e-6)
    auto = _response(m, "auto", options=opts)
    hs = auto.point_harmonics
    assert np.unique(hs).size >= 2 and auto.harmonics == hs.max()
    fixed = {h: _response(m, h, options=opts) for h in range(1, hs.max() + 1, 2)}
    x1 = {h: r.displacement_harmonics[:, 1] for h, r in fixed.items()}
    for j, h in enumerate(hs):
        change = abs(x1[h][j] - x1[h - 2][j]) / abs(x1[h][j])
        assert auto.truncation[j] == pytest.approx(change, rel=1e-9) and change < 1e-6
        if h > 3:
            assert abs(x1[h - 2][j] - x1[h - 4][j]) / abs(x1[h - 2][j]) >= 1e-6
        np.testing.assert_allclose(auto.force_harmonics[j, : h + 1],
                                   fixed[h].force_harmonics[j], rtol=1e-12)  # fmt: skip
        assert auto.harmonic_tail[j] == pytest.approx(fixed[h].harmonic_tail[j], rel=1e-12)
        np.testing.assert_allclose(auto.floquet_multipliers[j], fixed[h].floquet_multipliers[j],
                                   rtol=1e-10, atol=1e-12)  # fmt: skip
    assert auto.excitation.shape == auto.force_harmonics.shape
    assert fixed[3].point_harmonics.tolist() == [3] * RPM.size and fixed[3].truncation is None


def test_auto_with_the_vapour_floor_is_refused():
    m = dataclasses.replace(yim2002_mount(), cavitation="model")
    with pytest.raises(ValueError, match="cavitation='model'"):
        _response(m, "auto")
