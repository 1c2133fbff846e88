"""The library's stiffness and engine plots cross out the cavitating points, once per point,
with one legend entry, in the unit asked for."""

import matplotlib.pyplot as plt
import numpy as np
import pytest

import mountctl
from mountctl.presets import yim2002_engine, yim2002_mount
from mountctl.warnings import limits_expected


def _crosses(ax):
    """(x, y) of every point drawn with an "x" marker on ``ax`` (legend proxies excluded)."""
    pts = [np.column_stack(ln.get_data()) for ln in ax.get_lines() if ln.get_marker() == "x"]
    return np.concatenate([p for p in pts if p.size] or [np.empty((0, 2))])


@pytest.fixture(scope="module")
def stiffness():
    with limits_expected():
        return mountctl.dynamic_stiffness(yim2002_mount(), np.linspace(2, 40, 20), [1e-4, 2e-3])


def test_stiffness_crosses_are_the_cavitating_points_in_the_unit_asked(stiffness):
    res = stiffness
    assert res.cavitation.any() and not res.cavitation.all()
    for unit, scale in (("mm", 1e-3), ("m", 1.0)):
        axs = mountctl.dynamic_stiffness_plot(res, cavitation=True, unit=unit)
        i, j = np.nonzero(res.cavitation)
        want = np.column_stack([res.freq[j], res.magnitude[i, j] * scale])
        got = _crosses(axs[0])
        np.testing.assert_allclose(got[np.lexsort(got.T)], want[np.lexsort(want.T)])
        assert len(_crosses(axs[1])) == res.cavitation.sum()
        labels = axs[0].get_legend_handles_labels()[1]
        assert labels.count("chamber cavitates (p_min < p_vapour)") == 1
        assert axs[0].get_ylabel() == f"|K*| (N/{unit})"
        assert f"X = {2e-3 / (1e-3 if unit == 'mm' else 1.0):g} {unit}" in labels
        plt.close(axs[0].figure)


def test_stiffness_crosses_follow_a_mask_and_are_off_by_default(stiffness):
    axs = mountctl.dynamic_stiffness_plot(stiffness)
    assert len(_crosses(axs[0])) == 0
    mask = np.zeros(stiffness.stiffness.shape, bool)
    mask[0, 3] = True
    mountctl.dynamic_stiffness_plot(stiffness, axs, cavitation=mask, colors=["C5", "C6"])
    np.testing.assert_allclose(
        _crosses(axs[0]), [[stiffness.freq[3], stiffness.magnitude[0, 3] / 1e3]]
    )
    with pytest.raises(ValueError, match="boolean array of shape"):
        mountctl.dynamic_stiffness_plot(stiffness, cavitation=mask[0])
    with pytest.raises(ValueError, match="colors has 1 entries"):
        mountctl.dynamic_stiffness_plot(stiffness, colors=["k"])
    with pytest.raises(ValueError, match="unit must be one of"):
        mountctl.dynamic_stiffness_plot(stiffness, unit="cm")
    plt.close("all")


def test_engine_crosses_and_span_mark_the_cavitating_speeds():
    with limits_expected():
        res = mountctl.engine_response(
            yim2002_mount(), yim2002_engine(), np.linspace(300, 600, 16)
        )
    assert res.cavitation.any()
    axs = mountctl.engine_response_plot(res, cavitation="span", unit="m")
    np.testing.assert_allclose(
        _crosses(axs[0]), np.column_stack([res.rpm, res.displacement])[res.cavitation]
    )
    (span,) = axs[1].patches
    lo, hi = span.get_x(), span.get_x() + span.get_width()
    assert lo == res.rpm[res.cavitation].min() and hi == res.rpm[res.cavitation].max()
    assert axs[0].get_ylabel() == "engine displacement (m, 0-pk)"
    assert "chamber cavitates (p_min < p_vapour)" in axs[0].get_legend_handles_labels()[1]
    with pytest.raises(ValueError, match="'span'"):
        mountctl.engine_response_plot(res, cavitation="band")
    plt.close("all")
